r"""The geometry of the measure: a constraint force, its moment arms and the optimal axis.

For a constraint wrench ``N = [m; F]`` (moment about ``P`` first, eq. 7) and a backup point
``A_r`` with ``p_r = P - A_r``, the row of eq. (10) is the moment of ``N`` about ``A_r``:

.. math::

    B^T = \mathbf{m} + \mathbf{p}_r \times \mathbf{F} = (X - A_r) \times \mathbf{F}
    \quad\text{for a pure force } \mathbf{F} \text{ through } X .

So ``|B| = |F| dist(A_r, force line)``, the optimal axis of eq. (11) is normal to the plane of
``A_r`` and the force line, and the jammed joint's ``d = |N^T c_j| = |F| r_j sin(phi_j)``, with
``r_j`` the distance between the jammed axis and the force line and ``phi_j`` their angle.
:func:`force_line_arms` computes these numbers; :func:`plot_moment_arm` draws them in a plane.
"""

from __future__ import annotations

import numpy as np

from ..checks import TOL, check_vector
from ._axes import PLANES, axes2d, plane_segment
from .manipulator import wrench_line

__all__ = ["force_line_arms", "plot_moment_arm"]


def _unit(v, name):
    v = check_vector(v, name)
    n = float(np.linalg.norm(v))
    if n <= TOL:
        raise ValueError(f"{name} must be a nonzero direction")
    return v / n


def force_line_arms(N, P, A_r, jammed_point=None, jammed_axis=None):
    r"""Moment arms of a constraint wrench: about the backup point and about the jammed axis.

    With the force line ``X0 + t u`` of ``N`` (:func:`~ftjam.plotting.manipulator.wrench_line`),

    .. math::

        B^T = \mathbf{m} + (P - A_r)\times\mathbf{F}, \qquad
        r_A = \operatorname{dist}(A_r, \text{line}), \qquad
        d = |\mathbf{F}|\, r_j \sin\varphi_j ,

    where ``r_j`` is the distance between the jammed axis and the force line and ``phi_j`` the
    angle between them. For a pure force ``|B| = |F| r_A`` and the ratio of eq. (12) at the
    optimum is ``f = r_A / (r_j sin phi_j)``.

    Parameters
    ----------
    N : array_like, shape (6,)
        A wrench ``[m; F]``, moment about ``P`` first.
    P : array_like, shape (3,)
        The platform point.
    A_r : array_like, shape (3,)
        The backup point.
    jammed_point, jammed_axis : array_like, shape (3,), optional
        A point on the jammed joint's axis and its direction (both or neither).

    Returns
    -------
    dict
        ``u`` and ``X0`` (the line), ``pitch`` (``m . F / |F|^2``), ``B`` (shape (3,)),
        ``foot`` (the point of the line nearest ``A_r``), ``r_A``; with a jammed axis also
        ``r_j``, ``sin_phi``, ``foot_j`` and ``foot_line`` (the ends of the common
        perpendicular) and ``f = r_A / (r_j sin_phi)``.

    Raises
    ------
    ValueError
        For malformed input, a wrench with no force, or only one of the jammed arguments.

    Examples
    --------
    >>> N = np.array([0.0, 0.0, 0.0, 0.0, 1.0, 0.0])  # a unit force along y through P
    >>> out = force_line_arms(N, [0, 0, 1.0], [0.5, 0, 1.0], [0, 0, 0], [1.0, 0, 0])
    >>> round(out["r_A"], 6), round(out["r_j"], 6), round(out["f"], 6)
    (0.5, 1.0, 0.5)
    """
    N = check_vector(N, "N", 6)
    P = check_vector(P, "P")
    A_r = check_vector(A_r, "A_r")
    if (jammed_point is None) != (jammed_axis is None):
        raise ValueError("jammed_point and jammed_axis must be given together")
    u, X0 = wrench_line(N, P)
    m, F = N[:3], N[3:]
    out = {
        "u": u,
        "X0": X0,
        "pitch": float(m @ F / (F @ F)),
        "B": m + np.cross(P - A_r, F),
    }
    foot = X0 + float((A_r - X0) @ u) * u
    out["foot"] = foot
    out["r_A"] = float(np.linalg.norm(A_r - foot))
    if jammed_point is not None:
        Q = check_vector(jammed_point, "jammed_point")
        a = _unit(jammed_axis, "jammed_axis")
        n = np.cross(a, u)
        sin_phi = float(np.linalg.norm(n))
        if sin_phi > TOL:
            # common perpendicular of two skew (or crossing) lines
            w = X0 - Q
            M = np.array([[a @ a, -(a @ u)], [a @ u, -(u @ u)]])
            t, s = np.linalg.solve(M, [w @ a, w @ u])
            foot_j, foot_line = Q + t * a, X0 + s * u
        else:
            foot_j = Q
            foot_line = X0 + float((Q - X0) @ u) * u
        out.update(
            r_j=float(np.linalg.norm(foot_j - foot_line)),
            sin_phi=sin_phi,
            foot_j=foot_j,
            foot_line=foot_line,
        )
        arm = out["r_j"] * sin_phi
        out["f"] = float(out["r_A"] / arm) if arm > TOL else float("inf")
    return out


def _draw_line_or_point(ax, X0, u, ij, half, label, color, style, gid, symbol="x"):
    """A 3-D line in the plane ``ij``: a segment, or a marker when it is normal to the plane."""
    inplane = np.linalg.norm(u[list(ij)])
    if inplane > 1e-6:
        seg = np.column_stack([X0 - half * u / inplane, X0 + half * u / inplane])
        (ln,) = ax.plot(seg[ij[0]], seg[ij[1]], style, color=color, linewidth=2.2, label=label)
        ln.set_gid(gid)
    else:
        sc = ax.scatter(
            *X0[list(ij)],
            marker=symbol,
            s=140,
            color=color,
            linewidths=2.2,
            label=label + " (normal to the page)",
            zorder=4,
        )
        sc.set_gid(gid)


def plot_moment_arm(
    N, P, A_r, jammed_point=None, jammed_axis=None, ax=None, plane="xz", names=None, length=0.35
):
    r"""Draw a constraint force, the backup point, its moment arm and the optimal axis in a plane.

    Drawn (projected on ``plane``): the line of the force of ``N`` (``gid="force"``; a cross if
    normal to the page), the backup point ``A_r`` (``gid="A_r"``), the moment arm ``r_A`` from
    ``A_r`` to the line (``gid="arm_A"``), the jammed axis and its common perpendicular ``r_j``
    with the force line (``gid="jammed"``, ``"arm_j"``), and the optimal axis of eq. (11),
    along ``B`` (the moment about ``A_r``) through ``A_r`` (``gid="optimum"``; a dot in a circle
    when normal to the page). The lengths are computed by :func:`force_line_arms`.

    Parameters
    ----------
    N : array_like, shape (6,)
    P, A_r : array_like, shape (3,)
    jammed_point, jammed_axis : array_like, shape (3,), optional
    ax : Axes, optional
        2-D axes; created if omitted.
    plane : {"xz", "xy", "yz"}, optional
    names : dict, optional
        Texts for ``"A_r"``, ``"force"``, ``"jammed"`` (defaults ``A_r``, ``force line of N``,
        ``jammed axis``).
    length : float, optional
        Half-length of drawn lines, metres.

    Returns
    -------
    Axes

    Raises
    ------
    ValueError
        For malformed input, an unknown ``plane``, a non-positive ``length`` or a 3-D ``ax``.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> N = np.array([0.0, 0.0, 0.0, 1.0, 0.0, 0.0])
    >>> ax = plot_moment_arm(N, [0, 0, 0.4], [0, 0, 0])
    >>> [ln.get_gid() for ln in ax.lines][:2]
    ['force', 'arm_A']
    """
    if plane not in PLANES:
        raise ValueError(f'plane must be one of "xz", "xy", "yz", got {plane!r}')
    if not np.isfinite(length) or length <= 0:
        raise ValueError(f"length must be positive and finite, got {length!r}")
    geo = force_line_arms(N, P, A_r, jammed_point, jammed_axis)
    A_r = check_vector(A_r, "A_r")
    ij = PLANES[plane]
    txt = {"A_r": "$A_r$", "force": "force line of $N$", "jammed": "jammed axis"}
    txt.update(names or {})
    ax = axes2d(ax, figsize=(9.0, 7.5))
    ax.set_aspect("equal")
    _draw_line_or_point(ax, geo["X0"], geo["u"], ij, length, txt["force"], "tab:blue", "-", "force")
    foot = geo["foot"]
    label = f"moment arm $r_A$ = {geo['r_A']:.4f} m"
    plane_segment(ax, A_r, foot, ij, "arm_A", color="tab:red", lw=2.0, ls="--", label=label)
    sc = ax.scatter(*A_r[list(ij)], marker="D", s=70, color="k", zorder=5)
    sc.set_gid("A_r")
    ax.annotate(
        txt["A_r"], A_r[list(ij)], xytext=(-14, -16), textcoords="offset points", fontsize=12
    )
    drawn = [A_r, foot, geo["X0"]]
    if jammed_point is not None:
        a = _unit(jammed_axis, "jammed_axis")
        Q = check_vector(jammed_point, "jammed_point")
        _draw_line_or_point(
            ax, Q, a, ij, 0.6 * length, txt["jammed"], "tab:green", "-.", "jammed", symbol="o"
        )
        fj, fl = geo["foot_j"], geo["foot_line"]
        label = f"arm $r_j$ = {geo['r_j']:.4f} m to the jammed axis"
        plane_segment(ax, fj, fl, ij, "arm_j", color="tab:green", lw=2.0, ls=":", label=label)
        drawn += [Q, fj, fl]
    B = geo["B"]
    nB = float(np.linalg.norm(B))
    if nB > TOL:
        b = B / nB
        inplane = float(np.linalg.norm(b[list(ij)]))
        if inplane > 1e-6:
            tip = A_r + 0.5 * length * b
            label = r"optimal axis $\pm B/\|B\|$ (eq. 11)"
            plane_segment(ax, A_r, tip, ij, "optimum", color="tab:purple", lw=3.0, label=label)
            drawn.append(tip)
        else:
            opt = ax.scatter(
                *A_r[list(ij)],
                marker="o",
                s=420,
                facecolors="none",
                edgecolors="tab:purple",
                linewidths=2.5,
                zorder=4,
                label=r"optimal axis $\pm B/\|B\|$, normal to the page",
            )
            opt.set_gid("optimum")
    pts = np.array(drawn)[:, list(ij)]
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = 0.12 * max(float(np.max(hi - lo)), 0.1)
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    names_xyz = "xyz"
    ax.set_xlabel(f"{names_xyz[ij[0]]} [m]", fontsize=12)
    ax.set_ylabel(f"{names_xyz[ij[1]]} [m]", fontsize=12)
    ax.tick_params(labelsize=10)
    from matplotlib.ticker import MaxNLocator

    ax.xaxis.set_major_locator(MaxNLocator(5))
    ax.yaxis.set_major_locator(MaxNLocator(6))
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), fontsize=10, frameon=False)
    return ax
