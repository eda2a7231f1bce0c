"""Revolute twist columns (eqs. 1, 5) drawn as the lines they are, in space.

:func:`plot_twist_axis` draws one column's axis line, recovered by :func:`ftjam.screws.twist_axis`;
:func:`plot_branch_axes` every joint axis of a branch Jacobian.
"""

from __future__ import annotations

import numpy as np

from ...checks import check_array, check_index, check_matrix, check_vector
from ...screws import twist_axis
from .._axes import axes3d as _axes3d
from .._axes import equal_aspect_3d
from ._unit import CASE_COLORS, _check_labels

__all__ = ["plot_twist_axis", "plot_branch_axes"]

# --------------------------------------------------------------------------------------------
# Twist columns as lines in space
# --------------------------------------------------------------------------------------------


def plot_twist_axis(
    column,
    ax=None,
    P=None,
    length=0.3,
    color="tab:blue",
    linestyle="-",
    label=None,
    mark_point=True,
    gid="twist_axis",
    centre=None,
):
    r"""Draw a revolute twist column (eqs. 1, 5) as its axis line in space.

    The direction is the angular part ``omega``; the point ``A0`` of the line nearest to the
    platform point ``P`` is recovered from the moment part by :func:`twist_axis`,
    ``A0 = P + omega x v / |omega|^2``. The line is drawn over ``A0 +- length * a`` with an arrow
    along ``+a`` (the sense of a positive joint rate, right-hand rule).

    Parameters
    ----------
    column : array_like, shape (6,)
        Twist ``[omega; v]`` with ``omega . v = 0``.
    ax : Axes3D, optional
        3-D axes to draw on; created if omitted. The axis limits are set to a cube around
        everything drawn so far on these axes.
    P : array_like, shape (3,), optional
        The platform reference point in world coordinates (origin if omitted).
    length : float, optional
        Half-length of the drawn line (positive).
    color, linestyle : optional
    label : str, optional
        Text written at the arrow's end and used as the legend label.
    mark_point : bool, optional
        Mark ``A0`` with a dot (``gid + "_point"``).
    gid : str, optional
        ``gid`` of the line; the arrow gets ``gid + "_arrow"``.
    centre : array_like, shape (3,), optional
        Centre the drawn segment on the point of the line nearest to ``centre`` (a known point
        of the joint, such as a spherical group's centre) instead of ``A0``.

    Returns
    -------
    Axes
        The 3-D axes.

    Raises
    ------
    ValueError
        If the column is not a revolute twist (see :func:`twist_axis`), ``length`` is not
        positive, or ``ax`` is not 3-D.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from ftjam import revolute_column
    >>> ax = plot_twist_axis(revolute_column([0, 1, 0], [0.3, 0.0, 0.416]), P=[0, 0, 0.416])
    >>> line = [ln for ln in ax.lines if ln.get_gid() == "twist_axis"][0]
    >>> np.round(np.array(line.get_data_3d()).mean(axis=1), 6)
    array([-0.3,  0. ,  0. ])
    """
    a, A0 = twist_axis(column, P)
    if centre is not None:
        X = check_vector(centre, "centre")
        A0 = A0 + float((X - A0) @ a) * a
    try:
        length = float(length)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"length must be a positive number, got {length!r}") from exc
    if not np.isfinite(length) or length <= 0:
        raise ValueError(f"length must be positive and finite, got {length!r}")
    ax = _axes3d(ax)
    ends = np.column_stack([A0 - length * a, A0 + length * a])
    (line,) = ax.plot(*ends, color=color, linestyle=linestyle, linewidth=2.0, label=label)
    line.set_gid(gid)
    arrow = ax.quiver(
        *(A0 + 0.5 * length * a), *(0.5 * length * a), color=color, arrow_length_ratio=0.35
    )
    arrow.set_gid(gid + "_arrow")
    if mark_point:
        dot = ax.scatter(*A0, color=color, s=18, depthshade=False)
        dot.set_gid(gid + "_point")
    if label is not None:
        ax.text(*(A0 + 1.08 * length * a), label, color=color, fontsize=11)
    drawn = [np.array(ln.get_data_3d()).T for ln in ax.lines]
    equal_aspect_3d(ax, np.vstack(drawn))
    return ax


def plot_branch_axes(J, P=None, ax=None, jammed=None, labels=None, length=0.15, points=None):
    r"""Draw every column of a branch Jacobian (eq. 1) as its joint axis, and the point ``P``.

    Joint ``k`` (0-based; labelled ``k + 1`` as in the paper) is drawn by
    :func:`plot_twist_axis`. A ``jammed`` joint is drawn grey and dashed: its column is the one
    the reduced Jacobian of eq. (2) drops.

    Parameters
    ----------
    J : array_like, shape (6, n)
        Branch Jacobian whose columns are revolute twists of the platform point ``P``.
    P : array_like, shape (3,), optional
        The platform point in world coordinates (origin if omitted).
    ax : Axes3D, optional
    jammed : int, optional
        0-based index of a jammed joint.
    labels : sequence of str, optional
        One label per joint (``"1"``, ``"2"``, ... if omitted).
    length : float, optional
        Half-length of each drawn axis.
    points : array_like, shape (n, 3), optional
        A known point of each joint (its ``A_k``); each segment is centred on the point of its
        line nearest to it. Without them, on the point nearest to ``P``.

    Returns
    -------
    Axes
        The 3-D axes: one line per joint (``gid="joint_<k>"``, ``k`` 0-based) and a black dot
        at ``P`` (``gid="P"``).

    Raises
    ------
    ValueError
        If ``J`` is not ``6 x n``, a column is not a revolute twist, ``jammed`` is out of range,
        or ``labels`` has the wrong length.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from ftjam import branch_jacobian
    >>> J = branch_jacobian([[0, 1, 0], [0, 1, 0], [1, 0, 0]], [[-0.3, 0, 0.1], [-0.4, 0, 0.5],
    ...                     [-0.4, 0, 0.5]], [0, 0, 0.416])
    >>> ax = plot_branch_axes(J, P=[0, 0, 0.416], jammed=0)
    >>> [ln.get_gid() for ln in ax.lines]
    ['joint_0', 'joint_1', 'joint_2']
    """
    J = check_matrix(J, "J", rows=6)
    n = J.shape[1]
    if n == 0:
        raise ValueError("J must have at least one column")
    if jammed is not None:
        jammed = check_index(jammed, n, "jammed")
    labels = _check_labels(labels, n) or [str(k + 1) for k in range(n)]
    P = np.zeros(3) if P is None else check_vector(P, "P")
    if points is not None:
        points = check_array(points, "points", shape=(n, 3))
    for k in range(n):
        try:
            twist_axis(J[:, k], P)
        except ValueError as exc:
            raise ValueError(f"column {k} of J: {exc}") from exc
    ax = _axes3d(ax)
    for k in range(n):
        is_jammed = k == jammed
        plot_twist_axis(
            J[:, k],
            ax,
            P=P,
            length=length,
            color="0.5" if is_jammed else CASE_COLORS[k % len(CASE_COLORS)],
            linestyle="--" if is_jammed else "-",
            label=labels[k] + (" (jammed)" if is_jammed else ""),
            gid=f"joint_{k}",
            centre=None if points is None else points[k],
        )
    dot = ax.scatter(*P, color="k", s=30, depthshade=False)
    dot.set_gid("P")
    ax.text(*(P + 0.02), "P", color="k", fontsize=10)
    drawn = [np.array(ln.get_data_3d()).T for ln in ax.lines] + [P[None, :]]
    equal_aspect_3d(ax, np.vstack(drawn))
    return ax
