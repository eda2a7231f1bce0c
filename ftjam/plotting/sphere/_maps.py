"""The ratio of eq. (12), ``f(a) = |B a| / d``, as a heat map over every axis direction.

:func:`plot_ratio_on_sphere` colours the unit sphere; :func:`plot_ratio_map` unrolls it over
longitude and latitude (:func:`ftjam.directions.direction_angles`).
"""

from __future__ import annotations

import numpy as np

from ...checks import TOL, check_case
from ...directions import direction_angles, sphere_directions
from .._axes import axes2d as _axes2d
from .._axes import axes3d as _axes3d
from .._axes import check_resolution
from ._unit import _lon_lat_edges, _sphere_frame, _sphere_grid

__all__ = ["plot_ratio_on_sphere", "plot_ratio_map"]


def _check_map(B, d, resolution):
    """The inputs of both ratio maps: ``B``, ``d``, ``|B|`` and the number of latitude bands."""
    B, d = check_case(B, d, allow_zero=False)
    return B, d, float(np.linalg.norm(B)), check_resolution(resolution)


# --------------------------------------------------------------------------------------------
# The ratio of eq. (12) over all directions
# --------------------------------------------------------------------------------------------


def plot_ratio_on_sphere(
    B,
    d,
    ax=None,
    resolution=36,
    cmap="viridis",
    colorbar=True,
    mark_optimum=True,
):
    r"""The ratio of eq. (12) as a heat map on the unit sphere of backup-axis directions.

    For one failure case ``(B, d)`` (eq. 10) the ratio for a unit axis ``a`` is

    .. math::

        f(\mathbf{a}) = \frac{|B\,\mathbf{a}|}{d} = \frac{\|B\|}{d}\,|\cos\angle(B, \mathbf{a})|

    so it is largest, ``|B| / d``, on the two antipodal points ``+-B/|B|`` (eq. 11), and zero on
    the great circle perpendicular to ``B``. Each face of the sphere is coloured by ``f`` at its
    centre; the optimum is marked on both senses and drawn as a line through the sphere.

    Parameters
    ----------
    B : array_like, shape (3,)
        The backup row of eq. (10); nonzero.
    d : float
        ``|N^T c_j|`` of the jammed joint; positive.
    ax : Axes3D, optional
        3-D axes to draw on; created if omitted.
    resolution : int, optional
        Number of latitude bands (at least 4); twice as many longitude sectors.
    cmap : str or Colormap, optional
    colorbar : bool, optional
        Add a colour bar for ``f``.
    mark_optimum : bool, optional
        Mark ``+-B/|B|`` (``gid="optimum"``) and the optimal axis line (``gid="optimum_axis"``).

    Returns
    -------
    Axes
        The 3-D axes. The faces are one ``Poly3DCollection`` with ``gid="ratio"`` whose array
        holds ``f`` at the face centres and whose colour scale runs from 0 to ``|B| / d``. The
        axes' ``computed_zorder`` is switched off, so that the markers stay drawn on top of the
        faces.

    Raises
    ------
    ValueError
        If ``B`` is zero or malformed, ``d`` is not positive and finite, ``resolution`` is not an
        integer of at least 4, or ``ax`` is not 3-D.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> ax = plot_ratio_on_sphere([0.0, -0.428, 0.0], 0.331, resolution=8, colorbar=False)
    >>> faces = [c for c in ax.collections if c.get_gid() == "ratio"][0]
    >>> bool(faces.get_array().max() <= 0.428 / 0.331)
    True
    """
    from matplotlib.colors import Normalize
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    B, d, normB, n = _check_map(B, d, resolution)
    ax = _axes3d(ax)
    X = _sphere_grid(n)  # (n + 1, 2n + 1, 3)
    verts = np.stack([X[:-1, :-1], X[:-1, 1:], X[1:, 1:], X[1:, :-1]], axis=2).reshape(-1, 4, 3)
    centres = verts.mean(axis=1)
    centres /= np.linalg.norm(centres, axis=1)[:, None]
    f = np.abs(centres @ B) / d
    faces = Poly3DCollection(
        verts, cmap=cmap, norm=Normalize(0.0, normB / d), edgecolors="none", linewidths=0.0
    )
    faces.set_array(f)
    faces.set_gid("ratio")
    ax.computed_zorder = False
    faces.set_zorder(1)
    ax.add_collection3d(faces)
    if mark_optimum:
        a_star = B / normB
        (line,) = ax.plot(*np.column_stack([-1.35 * a_star, 1.35 * a_star]), color="k", lw=1.5)
        line.set_gid("optimum_axis")
        line.set_zorder(3)
        line.set_label("optimal axis ±B/|B| (eq. 11)")
        pts = ax.scatter(
            *np.column_stack([a_star, -a_star]),
            color="red",
            edgecolors="k",
            s=60,
            marker="*",
            depthshade=False,
            zorder=4,
        )
        pts.set_gid("optimum")
    if colorbar:
        ax.figure.colorbar(faces, ax=ax, shrink=0.65, pad=0.12, label="f(a) = |B a| / d")
    _sphere_frame(ax, 1.0)
    return ax


def plot_ratio_map(
    B,
    d,
    ax=None,
    resolution=90,
    cmap="viridis",
    colorbar=True,
    mark_optimum=True,
):
    r"""The ratio ``f(a) = |B a| / d`` of eq. (12) as a flat map over longitude and latitude.

    The same field as :func:`plot_ratio_on_sphere`, unrolled (equirectangular: azimuth about z
    on the horizontal axis, elevation on the vertical) so that the whole sphere is seen at once.
    The two senses ``+-B/|B|`` of the optimum of eq. (11) are marked with stars (a star on the
    seam at longitude 180 degrees is drawn on both edges).

    Parameters
    ----------
    B : array_like, shape (3,)
    d : float
    ax : Axes, optional
        2-D axes to draw on; created if omitted.
    resolution : int, optional
        Number of latitude rows (at least 4); twice as many longitude columns.
    cmap : str or Colormap, optional
    colorbar : bool, optional
    mark_optimum : bool, optional
        Mark ``+-B/|B|`` (a scatter with ``gid="optimum"``).

    Returns
    -------
    Axes
        The 2-D axes; the map is a ``QuadMesh`` with ``gid="ratio"``.

    Raises
    ------
    ValueError
        As :func:`plot_ratio_on_sphere`, or if ``ax`` is a 3-D axes.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> ax = plot_ratio_map([0.409, 0.0, -0.098], 0.2443, resolution=12, colorbar=False)
    >>> mesh = [c for c in ax.collections if c.get_gid() == "ratio"][0]
    >>> mesh.get_array().shape
    (12, 24)
    """
    B, d, normB, n = _check_map(B, d, resolution)
    ax = _axes2d(ax)
    lon_e, lat_e = _lon_lat_edges(n)
    lon_c = (lon_e[:-1] + lon_e[1:]) / 2
    lat_c = (lat_e[:-1] + lat_e[1:]) / 2
    A = sphere_directions(*np.meshgrid(lon_c, lat_c))
    f = np.abs(A @ B) / d
    mesh = ax.pcolormesh(lon_e, lat_e, f, cmap=cmap, vmin=0.0, vmax=normB / d, shading="flat")
    mesh.set_gid("ratio")
    if mark_optimum:
        lon, lat = direction_angles(np.vstack([B, -B]))
        pts = ax.scatter(lon, lat, marker="*", s=120, color="red", edgecolors="k", zorder=3)
        pts.set_gid("optimum")
        pts.set_label("±B/|B| (eq. 11)")
        edge = np.abs(np.abs(lon) - 180.0) <= 1e3 * TOL  # on the seam: show it on both sides
        if edge.any():
            wrap = ax.scatter(-lon[edge], lat[edge], marker="*", s=120, color="red",
                              edgecolors="k", zorder=3)  # fmt: skip
            wrap.set_gid("optimum_wrap")
    if colorbar:
        ax.figure.colorbar(mesh, ax=ax, label="f(a) = |B a| / d")
    ax.set_xlim(-180, 180)
    ax.set_ylim(-90, 90)
    ax.set_xticks(np.arange(-180, 181, 60))
    ax.set_yticks(np.arange(-90, 91, 30))
    ax.set_xlabel("longitude of a (azimuth about z) [deg]")
    ax.set_ylabel("latitude of a [deg]")
    return ax
