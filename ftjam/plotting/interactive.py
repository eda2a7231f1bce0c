r"""The hemisphere map of the interactive notebook: the ratio over every backup axis direction.

An axis and its opposite are the same revolute joint and have the same ratio
:math:`f(\mathbf a) = |B\mathbf a|/d` (eq. (12)), so the upper hemisphere (:math:`a_z \ge 0`)
shows every axis once. It is drawn in the Lambert azimuthal equal-area projection about
:math:`+z`, scaled to the unit disk: the direction :math:`(a_x, a_y, a_z)` goes to
:math:`(a_x, a_y)/\sqrt{1 + a_z}`, so the pole :math:`z` is the centre, the horizon
:math:`a_z = 0` the unit circle, and equal areas of directions get equal areas on the map.
"""

from __future__ import annotations

import numpy as np

from ..checks import check_case
from ..directions import lambert_project, lambert_unproject
from ..interactive import InteractiveState
from ._axes import axes2d as _axes2d

__all__ = [
    "hemisphere_point",
    "hemisphere_direction",
    "plot_hemisphere_ratio",
    "plot_interactive_state",
]


def hemisphere_point(a):
    r"""Map an axis to the unit disk (Lambert equal-area about :math:`+z`, upper sense).

    Parameters
    ----------
    a : array_like, shape (3,) or (M, 3)
        Axis directions (normalized here; the sense with :math:`a_z > 0` is used, on the horizon
        the sense rule's, :func:`ftjam.directions.fold_to_upper`).

    Returns
    -------
    numpy.ndarray, shape (2,) or (M, 2)
        :math:`(a_x, a_y)/\sqrt{1 + a_z}`, inside the unit disk.

    Raises
    ------
    ValueError
        If a direction is zero or not finite.

    Examples
    --------
    >>> hemisphere_point([0.0, 0.0, 1.0]).tolist(), hemisphere_point([0.0, -2.0, 0.0]).tolist()
    ([0.0, 0.0], [0.0, 1.0])
    >>> bool(np.allclose(hemisphere_point([0.0, -2.0, -2.0]), hemisphere_point([0.0, 1.0, 1.0])))
    True
    """
    xy = lambert_project(a, name="a")
    return xy[0] if np.ndim(a) == 1 else xy


def hemisphere_direction(xy):
    """The inverse of :func:`hemisphere_point`: points of the unit disk to unit directions.

    Parameters
    ----------
    xy : array_like, shape (..., 2)
        Points with norm at most 1.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        Unit directions with :math:`a_z \\ge 0`.

    Examples
    --------
    >>> hemisphere_direction([0.0, 1.0]).round(6).tolist()
    [0.0, 1.0, 0.0]
    """
    xy = np.asarray(xy, dtype=float)
    if xy.ndim == 0 or xy.shape[-1] != 2:
        raise ValueError(f"xy must be points of the unit disk, shape (..., 2), got {xy.shape}")
    return lambert_unproject(xy[..., 0], xy[..., 1], name="xy")


def plot_hemisphere_ratio(B, d, ax=None, resolution=121, cmap="viridis", colorbar=True):
    r"""The ratio :math:`f(\mathbf a) = |B\mathbf a|/d` of eq. (12) on the upper hemisphere.

    Parameters
    ----------
    B : array_like, shape (3,)
        Row of the failure case, eq. (10) (may be zero: the map is then zero everywhere).
    d : float
        Positive denominator :math:`|N^T\mathbf c_j|`.
    ax : Axes, optional
        2-D axes to draw on; created if omitted.
    resolution : int, optional
        Grid points across the disk (at least 11).
    cmap : str or Colormap, optional
    colorbar : bool, optional

    Returns
    -------
    Axes
        The map is an image with ``gid="ratio"``; the horizon circle has ``gid="horizon"``.

    Raises
    ------
    ValueError
        If ``B`` is not a finite 3-vector, ``d`` is not positive, or ``resolution`` is too small.
    """
    B, d = check_case(B, d)
    if isinstance(resolution, bool) or not isinstance(resolution, int | np.integer):
        raise ValueError(f"resolution must be an integer, got {resolution!r}")
    if resolution < 11:
        raise ValueError(f"resolution must be at least 11, got {resolution}")
    ax = _axes2d(ax, figsize=(5.0, 4.2))
    u = np.linspace(-1.0, 1.0, int(resolution))
    X, Y = np.meshgrid(u, u)
    inside = X**2 + Y**2 <= 1.0
    dirs = hemisphere_direction(np.stack([np.where(inside, X, 0.0), np.where(inside, Y, 0.0)], -1))
    f = np.abs(dirs @ B) / d
    f = np.where(inside, f, np.nan)
    image = ax.imshow(f, origin="lower", extent=(-1, 1, -1, 1), cmap=cmap, vmin=0.0)
    image.set_gid("ratio")
    t = np.linspace(0.0, 2.0 * np.pi, 241)
    (horizon,) = ax.plot(np.cos(t), np.sin(t), color="0.3", lw=1.0)
    horizon.set_gid("horizon")
    for x, y, label in ((1.0, 0.0, "+x"), (0.0, 1.0, "+y"), (-1.0, 0.0, "-x"), (0.0, -1.0, "-y")):
        ax.annotate(label, (x, y), xytext=(1.08 * x, 1.08 * y), ha="center", va="center", size=8)
    ax.annotate("z", (0.0, 0.0), xytext=(0.04, 0.04), size=8, color="white")
    ax.set_xlim(-1.2, 1.2)
    ax.set_ylim(-1.2, 1.2)
    ax.set_aspect("equal")
    ax.set_axis_off()
    if colorbar:
        ax.figure.colorbar(image, ax=ax, shrink=0.8, label="ratio f(a) = |B a| / d")
    return ax


def plot_interactive_state(state, ax=None, resolution=121):
    r"""Draw an :class:`~ftjam.interactive.InteractiveState`: the ratio map and the axis set.

    The map of :func:`plot_hemisphere_ratio` for the jammed joint's case, its optimal axis
    :math:`\mathbf a_r` (eq. (11), a star, ``gid="a_r"``), the axis set :math:`S` of both
    active joints of branch 1 at that pose (eq. (13), circles, ``gid="S"``) and their resultant
    :math:`\mathbf s_{opt}` (eq. (18), a diamond, ``gid="s_opt"``).

    Parameters
    ----------
    state : InteractiveState
    ax : Axes, optional
        2-D axes to draw on; created if omitted.
    resolution : int, optional
        Grid points across the disk.

    Returns
    -------
    Axes

    Raises
    ------
    ValueError
        If ``state`` is not an ``InteractiveState``.
    """
    if not isinstance(state, InteractiveState):
        raise ValueError(f"state must be an InteractiveState, got {type(state).__name__}")
    ax = plot_hemisphere_ratio(state.B, state.d, ax=ax, resolution=resolution)
    if state.a_r is not None:
        x, y = hemisphere_point(state.a_r)
        ax.scatter(
            [x],
            [y],
            marker="*",
            s=220,
            color="tab:red",
            edgecolor="white",
            label="a_r (eq. 11)",
            gid="a_r",
            zorder=4,
        )
    r = state.result
    if r is not None:
        pts = hemisphere_point(r.S.T)
        ax.scatter(
            pts[:, 0],
            pts[:, 1],
            marker="o",
            s=60,
            facecolor="none",
            edgecolor="white",
            linewidth=1.5,
            label="S: joints 1, 3 (eq. 13)",
            gid="S",
            zorder=3,
        )
        x, y = hemisphere_point(r.s_opt)
        ax.scatter(
            [x],
            [y],
            marker="D",
            s=60,
            color="tab:orange",
            edgecolor="black",
            label="s_opt (eq. 18)",
            gid="s_opt",
            zorder=4,
        )
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="lower left", fontsize=7, bbox_to_anchor=(-0.05, -0.12), framealpha=0.9)
    ax.set_title(
        f"joint {state.joint + 1} jams, backup at {state.location}: f = {state.f:.3f}", fontsize=10
    )
    return ax
