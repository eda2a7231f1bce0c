r"""Any manipulator drawn in 3-D: platforms, links, joint axes, backups and wrenches.

:func:`plot_manipulator` draws a :class:`~ftjam.kinematics.ParallelManipulator` (the paper's
example or any description) at a pose: the base and platform polygons through the branches'
base and platform points, every branch's links (from its base point through its joints' points
to the platform), short segments along the joint axes (not those of spherical joints unless
asked), a backup location with an optional backup axis, and constraint wrenches ``N`` of eq. (7)
drawn as the lines of their forces (:func:`wrench_line`). The unit-sphere pictures of the axes
live in :mod:`ftjam.plotting.sphere`.

Every drawn group of artists carries a ``gid`` (``"base"``, ``"platform"``, ``"links"``,
``"joint_axes"``, ``"centres"``, ``"backup"``, ``"backup_axis"``, ``"wrench_<k>"``) so that a
figure can be inspected programmatically.
"""

from __future__ import annotations

import numpy as np

from ..checks import TOL, check_array, check_index, check_vector
from ._axes import axes3d, equal_aspect_3d

__all__ = ["wrench_line", "plot_manipulator"]

#: Colours of the branches (cycled).
BRANCH_COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown")


def wrench_line(N, P=None, tol=TOL):
    r"""The line of action of a wrench ``N = [m; F]``: its unit direction and nearest point.

    With the package's convention a force ``F`` through ``X`` is ``N = [(X - P) x F; F]``; the
    point of its line nearest to the platform point ``P`` is

    .. math::

        X_0 = P + \frac{\mathbf{F}\times\mathbf{m}}{\|\mathbf{F}\|^2}

    For a wrench with a couple along ``F`` (nonzero pitch) this is its central axis.

    Parameters
    ----------
    N : array_like, shape (6,)
    P : array_like, shape (3,), optional
        The platform point (origin if omitted).
    tol : float, optional

    Returns
    -------
    direction : numpy.ndarray, shape (3,)
    X0 : numpy.ndarray, shape (3,)

    Raises
    ------
    ValueError
        If the force part is zero (a pure couple has no line).

    Examples
    --------
    >>> F = np.array([0.0, 1.0, 0.0])
    >>> N = np.concatenate([np.cross([-0.2, 0.0, 0.0], F), F])  # force along y through (-0.2, 0, 0)
    >>> wrench_line(N)
    (array([0., 1., 0.]), array([-0.2,  0. ,  0. ]))
    """
    N = check_vector(N, "N", 6)
    P = np.zeros(3) if P is None else check_vector(P, "P")
    m, F = N[:3], N[3:]
    F2 = float(F @ F)
    if np.sqrt(F2) <= tol * max(1.0, float(np.linalg.norm(m))):
        raise ValueError("N has a zero force part: a pure couple has no line of action")
    return F / np.sqrt(F2), P + np.cross(F, m) / F2 + 0.0


def plot_manipulator(
    model,
    pose,
    ax=None,
    backup=None,
    wrenches=None,
    branch=0,
    backup_axis=None,
    wrench_labels=None,
    axis_length=0.06,
    wrench_length=0.35,
    spherical_axes=False,
    labels=True,
):
    r"""Draw the manipulator at a pose: platforms, links, joint axes, a backup and wrenches.

    Parameters
    ----------
    model : ParallelManipulator
    pose : array_like, shape (6,)
        ``[theta_x, theta_y, theta_z, p_x, p_y, p_z]`` (degrees, metres).
    ax : Axes3D, optional
        3-D axes to draw on; created if omitted.
    backup : BackupLocation, optional
        A backup location, drawn as a black diamond on branch ``branch`` (``gid="backup"``).
    wrenches : sequence of array_like, each shape (6,), optional
        Wrenches ``[m; F]`` of the platform point (e.g. constraint wrenches of eq. 7), each drawn
        as its line of action over ``X0 +- wrench_length * F/|F|`` (``gid="wrench_<k>"``).
    branch : int, optional
        The branch carrying the backup (0-based).
    backup_axis : array_like, shape (3,), optional
        A backup axis direction (world frame, at this pose) drawn through the backup point
        (``gid="backup_axis"``).
    wrench_labels : sequence of str, optional
        One legend label per wrench.
    axis_length : float, optional
        Half-length of the drawn joint-axis segments.
    wrench_length : float, optional
        Half-length of the drawn wrench lines.
    spherical_axes : bool, optional
        Also draw the axes of the spherical joints (joints 4-6 of the example).
    labels : bool, optional
        Write O, P, the joint numbers (1-based) of branch ``branch`` and the backup's name.

    Returns
    -------
    Axes
        The 3-D axes.

    Raises
    ------
    ValueError
        If the pose is not one reachable, non-singular pose, ``branch`` is out of range, a
        wrench has no force part, the number of labels is wrong, or ``ax`` is not 3-D.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from ftjam.model import EXAMPLE_POSE, LOCATION_A, example_manipulator
    >>> ax = plot_manipulator(example_manipulator(), EXAMPLE_POSE, backup=LOCATION_A)
    >>> sorted({ln.get_gid() for ln in ax.lines})
    ['base', 'joint_axes', 'links', 'platform']
    """
    pose = check_array(pose, "pose", shape=(6,))
    branch = check_index(branch, model.n_branches, "branch")
    wrenches = [] if wrenches is None else [check_vector(N, "wrench", 6) for N in wrenches]
    if wrench_labels is not None and len(wrench_labels) != len(wrenches):
        raise ValueError(
            f"wrench_labels must give one label per wrench: {len(wrench_labels)} for "
            f"{len(wrenches)}"
        )
    for length, name in ((axis_length, "axis_length"), (wrench_length, "wrench_length")):
        if not np.isfinite(length) or length <= 0:
            raise ValueError(f"{name} must be positive and finite, got {length!r}")
    lines = [wrench_line(N, pose[3:]) for N in wrenches]
    axes, points = model.joint_axes_points(pose)
    centres = model.spherical_centres(pose)
    base = model.base_points
    corners = model.platform_points(pose)
    P = pose[3:]
    ax = axes3d(ax, figsize=(12.0, 11.0))
    drawn = [base, corners, points.reshape(-1, 3)]

    loop = np.vstack([base, base[:1]]).T
    (ln,) = ax.plot(*loop, color="0.3", linewidth=2.0, label="base")
    ln.set_gid("base")
    loop = np.vstack([corners, corners[:1]]).T
    (ln,) = ax.plot(*loop, color="k", linewidth=2.0, label="platform")
    ln.set_gid("platform")
    for i in range(model.n_branches):
        color = BRANCH_COLORS[i % len(BRANCH_COLORS)]
        path = [base[i]]
        for X in (*points[i], corners[i]):
            if np.linalg.norm(X - path[-1]) > TOL:
                path.append(X)
        (ln,) = ax.plot(*np.array(path).T, color=color, linewidth=3.0, alpha=0.85)
        ln.set_gid("links")
        spherical = {k for t, k0 in model.description.branches[i].groups if t == "S"
                     for k in range(k0, k0 + 3)}  # fmt: skip
        for k in range(model.n_joints):
            if k in spherical and not spherical_axes:
                continue
            seg = np.column_stack(
                [points[i, k] - axis_length * axes[i, k], points[i, k] + axis_length * axes[i, k]]
            )
            (ln,) = ax.plot(*seg, color=color, linewidth=1.2, linestyle="--")
            ln.set_gid("joint_axes")
            if labels and i == branch and k not in spherical:
                ax.text(*(seg[:, 1] + 0.01), str(k + 1), color=color, fontsize=10)
    dots = ax.scatter(*centres.T, color="k", s=14, depthshade=False)
    dots.set_gid("centres")
    ax.scatter(*P, color="k", marker="x", s=30, depthshade=False).set_gid("P")
    ax.scatter(0, 0, 0, color="0.3", marker="x", s=30, depthshade=False).set_gid("O")
    if labels:
        ax.text(*(P + [0.0, 0.0, 0.02]), "P", fontsize=10)
        ax.text(0.0, 0.0, -0.04, "O", fontsize=10)
    if backup is not None:
        A = backup.position(model, pose, branch)
        ax.scatter(*A, color="k", marker="D", s=50, depthshade=False).set_gid("backup")
        drawn.append(A[None, :])
        if labels:
            ax.text(*(A + [-0.03, 0.0, -0.04]), backup.name, fontsize=10, fontweight="bold")
        if backup_axis is not None:
            a = check_vector(backup_axis, "backup_axis")
            norm = float(np.linalg.norm(a))
            if norm <= TOL:
                raise ValueError("backup_axis must be a nonzero direction")
            a = a / norm
            seg = np.column_stack([A - 2 * axis_length * a, A + 2 * axis_length * a])
            (ln,) = ax.plot(*seg, color="red", linewidth=2.5, label="backup axis")
            ln.set_gid("backup_axis")
    for k, (u, X0) in enumerate(lines):
        seg = np.column_stack([X0 - wrench_length * u, X0 + wrench_length * u])
        label = None if wrench_labels is None else wrench_labels[k]
        (ln,) = ax.plot(*seg, color=f"C{k + 3}", linewidth=1.8, linestyle="-.", label=label)
        ln.set_gid(f"wrench_{k}")
    equal_aspect_3d(ax, np.vstack(drawn), margin=0.08)
    return ax
