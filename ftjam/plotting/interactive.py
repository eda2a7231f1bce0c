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
from ._axes import check_resolution
from .hemisphere import _disk_grid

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
    resolution = check_resolution(resolution, minimum=11)
    ax = _axes2d(ax, figsize=(5.0, 4.2))
    _, _, inside, dirs = _disk_grid(resolution)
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


#: The axes marked by :func:`plot_interactive_state`: gid -> style of ``ax.scatter``.
#: The static hemisphere figures' legend (:func:`~ftjam.plotting.plot_axis_hemisphere`): the
#: single-case optima are circles and ``s_opt`` is the red star; ``a_r``, the jammed joint's
#: own optimum and one of the circles of ``S``, is a red ring around its circle.
_MARKS = {
    "a_r": {"marker": "o", "s": 260, "fc": "none", "ec": "tab:red", "lw": 2.5, "zorder": 4},
    "S": {"marker": "o", "s": 60, "fc": "none", "ec": "white", "lw": 1.5, "zorder": 3},
    "s_opt": {"marker": "*", "s": 320, "color": "red", "ec": "black", "lw": 0.6, "zorder": 5},
}
_MARK_LABELS = {
    "a_r": "a_r (eq. 11), ring",
    "S": "S: joints 0, 2, the paper's 1, 3 (eq. 13)",
    "s_opt": "s_opt (eq. 18), star",
}


def _mark(ax, a, gid):
    """Mark the axes ``a`` (shape (3,) or (M, 3)) at their points of the disk, styled by ``gid``."""
    pts = np.reshape(hemisphere_point(a), (-1, 2))
    ax.scatter(pts[:, 0], pts[:, 1], label=_MARK_LABELS[gid], gid=gid, **_MARKS[gid])


def plot_interactive_state(state, ax=None, resolution=121):
    r"""Draw an :class:`~ftjam.interactive.InteractiveState`: the ratio map and the axis set.

    The map of :func:`plot_hemisphere_ratio` for the jammed joint's case, its optimal axis
    :math:`\mathbf a_r` (eq. (11), a red ring, ``gid="a_r"``), the axis set :math:`S` of both
    active joints of branch 0 at that pose (eq. (13), circles, ``gid="S"``) and their resultant
    :math:`\mathbf s_{opt}` (eq. (18), the red star of the static figures, ``gid="s_opt"``).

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
        _mark(ax, state.a_r, "a_r")
    r = state.result
    if r is not None:
        _mark(ax, r.S.T, "S")
        _mark(ax, r.s_opt, "s_opt")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(  # grey, so that the open white circles of S show in the key
            loc="lower left",
            fontsize=7,
            bbox_to_anchor=(-0.05, -0.12),
            framealpha=0.9,
            facecolor="0.75",
        )
    ax.set_title(
        f"joint {state.joint} (the paper's joint {state.joint + 1}) jams, backup at "
        f"{state.location}: f = {state.f:.3f}",
        fontsize=10,
    )
    return ax
