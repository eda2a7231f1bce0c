r"""Labelled drawings for a first reading: the example manipulator, a branch's side view, a jam.

* :func:`plot_labelled_manipulator`: the 3-D manipulator of :func:`plot_manipulator` with the
  joints 1-6 of each branch, the base and platform corners, O, P and a backup location named;
* :func:`plot_branch_side_view`: one branch drawn in a coordinate plane (the plane ``y = 0`` of
  branch 1 at the example pose) with its dimensions ``b``, ``L0``, ``L1``, the forearm and ``e``
  measured on the drawing, optional wrench lines and extra named points;
* :func:`plot_jam_cartoon`: the column space of a jammed branch drawn as a plane in a 3-D
  picture of twist space, the lost column leaving it and ``N`` normal to it.
"""

from __future__ import annotations

import numpy as np

from ..checks import TOL, check_array, check_index, check_matrix, check_vector
from ..model import platform_rotation
from ._axes import PLANES, axes2d, axes3d, equal_aspect_3d, plane_segment
from .manipulator import BRANCH_COLORS, plot_manipulator, wrench_line

__all__ = ["plot_labelled_manipulator", "plot_branch_side_view", "plot_jam_cartoon"]


def _corners(model, pose):
    """Base corners (3, 3) and platform corners (3, 3) of the example manipulator at ``pose``."""
    g = model.geometry
    base = np.asarray(model.base_points, dtype=float)
    R = platform_rotation(*pose[:3])
    platform = pose[3:] + (R @ (base / g.b * g.e).T).T
    return base, platform


def plot_labelled_manipulator(model, pose, ax=None, backup=None, fontsize=11):
    """The manipulator in 3-D with every joint, corner and point named.

    Parameters
    ----------
    model : manipulator
        The example manipulator (:func:`~ftjam.model.example_manipulator`).
    pose : array_like, shape (6,)
    ax : Axes3D, optional
    backup : BackupLocation, optional
        Drawn and named on branch 1.
    fontsize : float, optional

    Returns
    -------
    Axes
        The 3-D axes; texts name ``O``, ``P``, ``B1``-``B3`` (base corners), ``C1``-``C3``
        (platform corners), and branch 1's joint 1, joints 2, 3 (they meet) and the spherical
        centre of joints 4-6.

    Raises
    ------
    ValueError
        As :func:`~ftjam.plotting.manipulator.plot_manipulator`.
    """
    pose = check_array(pose, "pose", shape=(6,))
    ax = axes3d(ax, figsize=(12.5, 11.5))
    ax = plot_manipulator(model, pose, ax=ax, backup=backup, labels=False, axis_length=0.05)
    axes, points = model.joint_axes_points(pose)
    centres = model.spherical_centres(pose)
    base, platform = _corners(model, pose)
    P = pose[3:]
    fs = fontsize
    ax.text(*(P + [0.0, 0.0, 0.03]), "P", fontsize=fs + 1, fontweight="bold")
    ax.text(0.0, 0.0, -0.05, "O", fontsize=fs + 1, fontweight="bold")
    for i in range(len(base)):
        out = base[i] / np.linalg.norm(base[i])
        ax.text(*(base[i] + 0.05 * out - [0, 0, 0.04]), f"B{i + 1}", fontsize=fs)
        ax.text(*(platform[i] + 0.07 * out + [0, 0, 0.03]), f"C{i + 1}", fontsize=fs)
    col = BRANCH_COLORS[0]
    ax.text(*(points[0, 0] + [-0.02, 0.0, 0.03]), "joint 1", fontsize=fs, color=col)
    ax.text(*(points[0, 1] + [-0.05, 0.0, 0.04]), "joints 2, 3", fontsize=fs, color=col)
    ax.text(*(centres[0] + [-0.02, 0.0, -0.06]), "S: joints 4-6", fontsize=fs, color=col)
    if backup is not None:
        A = backup.position(model, pose, 0)
        ax.text(*(A + [0.02, 0.02, -0.06]), f"backup {backup.name}", fontsize=fs, fontweight="bold")
    ax.view_init(elev=18, azim=-72)
    from matplotlib.ticker import MultipleLocator

    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MultipleLocator(0.2))
    ax.tick_params(labelsize=10)
    return ax


def _dimension(ax, p, q, text, ij, offset, fontsize, gid):
    """A dimension arrow from ``p`` to ``q`` (3-D points) in the plane ``ij``, with its text."""
    a, b = p[list(ij)], q[list(ij)]
    ann = ax.annotate(
        "", xy=b, xytext=a, arrowprops={"arrowstyle": "<->", "color": "0.25", "linewidth": 1.0}
    )
    ann.set_gid(gid)
    mid = (a + b) / 2
    ax.annotate(
        text,
        mid,
        xytext=offset,
        textcoords="offset points",
        fontsize=fontsize,
        ha="center",
        va="center",
        color="0.15",
        bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.85},
    )


def plot_branch_side_view(
    model,
    pose,
    branch=0,
    ax=None,
    plane="xz",
    wrenches=None,
    wrench_labels=None,
    extra_points=None,
    dimensions=True,
    fontsize=11,
):
    r"""One branch drawn in a coordinate plane, with its joints and dimensions.

    The base corner, joint 1, joint 2/3 (they meet), the spherical centre and the platform corner
    of branch ``branch`` are joined by links (``gid="links"``); O, P and the platforms' radii are
    drawn; with ``dimensions`` the lengths ``b`` (O to the base corner), ``L0`` (base corner to
    joint 1), ``L1`` (joint 1 to joint 2), the forearm (joint 2/3 to the centre) and ``e`` (P to
    the platform corner) are measured on the model's points and written on arrows.

    Parameters
    ----------
    model : manipulator
    pose : array_like, shape (6,)
    branch : int, optional
    ax : Axes, optional
    plane : {"xz", "xy", "yz"}, optional
    wrenches : sequence of array_like, shape (6,), optional
        Wrenches ``[m; F]`` about P drawn as their lines (``gid="wrench_<k>"``).
    wrench_labels : sequence of str, optional
    extra_points : dict of str to array_like shape (3,), optional
        Further points to mark and name (``gid="extra"``).
    dimensions : bool, optional
    fontsize : float, optional

    Returns
    -------
    Axes

    Raises
    ------
    ValueError
        For an unreachable pose, ``branch`` out of range, an unknown ``plane``, a wrench with no
        force, a wrong number of labels or a 3-D ``ax``.
    """
    pose = check_array(pose, "pose", shape=(6,))
    if plane not in PLANES:
        raise ValueError(f'plane must be one of "xz", "xy", "yz", got {plane!r}')
    wrenches = [] if wrenches is None else [check_vector(N, "wrench", 6) for N in wrenches]
    if wrench_labels is not None and len(wrench_labels) != len(wrenches):
        raise ValueError(
            f"wrench_labels must give one label per wrench: {len(wrench_labels)} for "
            f"{len(wrenches)}"
        )
    extra = {k: check_vector(v, f"extra_points[{k!r}]") for k, v in (extra_points or {}).items()}
    axes, points = model.joint_axes_points(pose)
    branch = check_index(branch, len(points), "branch")
    centres = model.spherical_centres(pose)
    base, platform = _corners(model, pose)
    ij = PLANES[plane]
    P, O = pose[3:], np.zeros(3)
    J1, J2, S = points[branch, 0], points[branch, 1], centres[branch]
    Bc, Cc = base[branch], platform[branch]
    chain = np.array([Bc, J1, J2, S, Cc])
    ax = axes2d(ax, figsize=(14.0, 9.5))
    ax.set_aspect("equal")
    col = BRANCH_COLORS[branch % len(BRANCH_COLORS)]
    (ln,) = ax.plot(
        chain[:, ij[0]],
        chain[:, ij[1]],
        "-o",
        color=col,
        linewidth=3.0,
        markersize=6,
        label=f"branch {branch} (the paper's branch {branch + 1})",
    )
    ln.set_gid("links")
    plane_segment(ax, O, Bc, ij, "base", color="0.4", linewidth=2.0)
    plane_segment(ax, P, Cc, ij, "platform", color="k", linewidth=2.0)
    named = {
        "O": O,
        "P": P,
        f"B{branch + 1}": Bc,
        "joint 1": J1,
        "joints 2, 3": J2,
        "S (joints 4-6)": S,
        f"C{branch + 1}": Cc,
    }
    offsets = {
        "O": (6, -14),
        "P": (6, 6),
        f"B{branch + 1}": (-10, -16),
        "joint 1": (-52, 4),
        "joints 2, 3": (8, 8),
        "S (joints 4-6)": (8, 10),
        f"C{branch + 1}": (4, -16),
    }
    for name, X in named.items():
        ax.annotate(
            name, X[list(ij)], xytext=offsets[name], textcoords="offset points", fontsize=fontsize
        )
    drawn = [O, P, *chain]
    if dimensions:
        fs = fontsize - 1
        _dimension(ax, O, Bc, f"b = {np.linalg.norm(Bc - O):.3f}", ij, (0, -12), fs, "dim_b")
        _dimension(ax, Bc, J1, f"L0 = {np.linalg.norm(J1 - Bc):.3f}", ij, (-42, 0), fs, "dim_L0")
        _dimension(ax, J1, J2, f"L1 = {np.linalg.norm(J2 - J1):.3f}", ij, (40, -6), fs, "dim_L1")
        _dimension(
            ax, J2, S, f"forearm = {np.linalg.norm(S - J2):.3f}", ij, (0, 14), fs, "dim_forearm"
        )
        _dimension(ax, P, Cc, f"e = {np.linalg.norm(Cc - P):.3f}", ij, (0, -12), fs, "dim_e")
    for k, N in enumerate(wrenches):
        u, X0 = wrench_line(N, P)
        if np.linalg.norm(u[list(ij)]) > 1e-6:
            t = np.linspace(-0.45, 0.45, 2) / np.linalg.norm(u[list(ij)])
            seg = X0[None, :] + t[:, None] * u[None, :]
            (w,) = ax.plot(
                seg[:, ij[0]],
                seg[:, ij[1]],
                "-.",
                color=f"C{k + 3}",
                linewidth=1.8,
                label=None if wrench_labels is None else wrench_labels[k],
            )
        else:
            w = ax.scatter(
                *X0[list(ij)],
                marker="x",
                s=120,
                color=f"C{k + 3}",
                zorder=5,
                label=None if wrench_labels is None else wrench_labels[k] + " (normal to the page)",
            )
        w.set_gid(f"wrench_{k}")
    if extra:
        X = np.array(list(extra.values()))
        sc = ax.scatter(X[:, ij[0]], X[:, ij[1]], marker="s", s=50, color="tab:red", zorder=5)
        sc.set_gid("extra")
        for name, p in extra.items():
            ax.annotate(
                name,
                p[list(ij)],
                xytext=(8, -14),
                textcoords="offset points",
                fontsize=fontsize,
                color="tab:red",
            )
        drawn += list(X)
    pts = np.array(drawn)[:, list(ij)]
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = 0.1 * float(np.max(hi - lo))
    ax.set_xlim(lo[0] - pad, hi[0] + 1.5 * pad)
    ax.set_ylim(lo[1] - 1.5 * pad, hi[1] + 1.5 * pad)
    ax.set_xlabel(f"{'xyz'[ij[0]]} [m]", fontsize=fontsize)
    ax.set_ylabel(f"{'xyz'[ij[1]]} [m]", fontsize=fontsize)
    ax.tick_params(labelsize=10)
    from matplotlib.ticker import MaxNLocator

    ax.xaxis.set_major_locator(MaxNLocator(6))
    ax.yaxis.set_major_locator(MaxNLocator(7))
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=fontsize - 1, frameon=False)
    return ax


def plot_jam_cartoon(healthy=None, jammed=None, ax=None, fontsize=12):
    r"""A jam: the healthy columns span a plane, the lost column leaves it, N is its normal.

    Twist space has six dimensions; the cartoon shows three. The healthy columns
    ``c_k`` of the reduced Jacobian (eq. 2) span a plane, their column space; the jammed
    joint's column ``c_j`` points out of it; ``N``, the basis of the null space of the reduced
    Jacobian's transpose (eq. 7), is the unit normal, and ``N . c_j`` the lost component.

    Parameters
    ----------
    healthy : array_like, shape (K, 3), optional
        At least two healthy columns spanning a plane (a default pair if omitted).
    jammed : array_like, shape (3,), optional
        The jammed column (a default if omitted); must leave the plane.
    ax : Axes3D, optional
    fontsize : float, optional

    Returns
    -------
    Axes
        3-D axes with ``gid`` ``"plane"``, ``"healthy"``, ``"jammed"``, ``"projection"``
        (the lost component ``N . c_j``) and ``"N"``.

    Raises
    ------
    ValueError
        If the healthy columns do not span a plane, the jammed column lies in it, or ``ax``
        is not 3-D.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> ax = plot_jam_cartoon()
    >>> sorted({ln.get_gid() for ln in ax.lines})
    ['N', 'healthy', 'jammed', 'projection']
    """
    H = np.array([[1.0, 0.1, 0.0], [0.3, 1.0, 0.0]]) if healthy is None else healthy
    H = check_matrix(H, "healthy", cols=3)
    cj = np.array([0.5, 0.4, 0.8]) if jammed is None else check_vector(jammed, "jammed")
    if len(H) < 2 or np.linalg.matrix_rank(H, tol=TOL) != 2:
        raise ValueError("healthy must hold at least two columns spanning a plane (rank 2)")
    U, _, _ = np.linalg.svd(H.T)
    N = U[:, 2]
    if N @ cj < 0:
        N = -N
    if abs(N @ cj) <= TOL * max(1.0, np.linalg.norm(cj)):
        raise ValueError("jammed must leave the plane of the healthy columns")
    ax = axes3d(ax, figsize=(13.0, 11.0))
    e1, e2 = U[:, 0], U[:, 1]
    s = 1.3
    corners = np.array([s * (a * e1 + b * e2) for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1))])
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    poly = Poly3DCollection([corners], alpha=0.25, facecolor="tab:blue", edgecolor="tab:blue")
    poly.set_gid("plane")
    ax.add_collection3d(poly)
    o = np.zeros(3)
    for k, c in enumerate(H):
        (ln,) = ax.plot(*np.column_stack([o, c]), color="tab:blue", linewidth=2.5)
        ln.set_gid("healthy")
        ax.text(*(1.08 * c), f"$c_{k + 1}$", fontsize=fontsize, color="tab:blue")
    (ln,) = ax.plot(*np.column_stack([o, cj]), color="tab:orange", linewidth=2.5, ls="--")
    ln.set_gid("jammed")
    ax.text(*(1.08 * cj), "$c_j$ (jammed, lost)", fontsize=fontsize, color="tab:orange")
    foot = cj - (N @ cj) * N
    (ln,) = ax.plot(*np.column_stack([foot, cj]), color="0.4", linewidth=1.0, ls=":")
    ln.set_gid("projection")
    (ln,) = ax.plot(*np.column_stack([o, N]), color="tab:red", linewidth=3.0)
    ln.set_gid("N")
    ax.text(
        *(1.12 * N), "$N$ (normal: $N^T c_k = 0$)", fontsize=fontsize, color="tab:red", ha="right"
    )
    ax.text(*(corners[1] * 0.9), r"$csp({}_{-j}J)$", fontsize=fontsize, color="tab:blue")
    equal_aspect_3d(ax, np.vstack([corners, cj, N, o]), margin=0.05, unit="")
    ax.set_xlabel("")
    ax.set_ylabel("")
    ax.set_zlabel("")
    ax.set_axis_off()
    ax.view_init(elev=18, azim=-60)
    return ax
