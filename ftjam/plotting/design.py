"""The score of a backup location search over its region, with the optimum marked."""

from __future__ import annotations

import numpy as np

from ._axes import axes2d, check_resolution

__all__ = ["plot_location_search"]


def plot_location_search(search, *, resolution=81, ax=None):
    """The objective of a location search over its region, the optimum marked with a star.

    The score is drawn **per case**, divided by the ``K`` failure cases: ``Phi / K``, the mean
    ``log f`` at the best axis (the product objective), or ``log w_opt / K`` at ``s_opt`` (the
    paper's objective), as the chapters quote it. A segment is drawn as that score against the
    distance from its first end; a polygon as a map over its plane (coordinates ``u, v`` along
    the region's two in-plane directions, from its centre, not the world frame); a box as a map
    over the slice through the optimum spanned by its two longest sides, in the link's frame.
    Points where some case is lost (score ``-inf``) are left blank.

    Parameters
    ----------
    search : ftjam.design.LocationSearch
        From :func:`ftjam.design.search_location` or :func:`ftjam.design.search_region`.
    resolution : int, optional
        Grid points per side of a map (at least 2).
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.axes.Axes

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from ftjam.design import search_location
    >>> from ftjam.model import EXAMPLE_POSE, example_manipulator
    >>> r = search_location(example_manipulator(), [EXAMPLE_POSE], 0, "base", candidates=False)
    >>> ax = plot_location_search(r, resolution=11)
    >>> [ln.get_gid() for ln in ax.lines]
    ['region', 'optimum']
    """
    from ..design import LocationSearch

    if not isinstance(search, LocationSearch):
        raise ValueError(f"search must be a LocationSearch, got {type(search).__name__}")
    resolution = check_resolution(resolution, minimum=2)
    ax = axes2d(ax, figsize=(8.0, 5.5))
    region = search.region
    K = search.cases.K
    label = (
        "Phi / K: mean log f per case (best axis)"
        if search.objective == "product"
        else "log w_opt / K at s_opt"
    )
    if region.kind == "segment":
        a, b = region.vertices
        length = float(np.linalg.norm(b - a))
        ts = np.linspace(0.0, 1.0, max(resolution, 2))
        values = search.score_at(region.point(ts[:, None])) / K
        ax.plot(ts * length, np.where(np.isfinite(values), values, np.nan), color="C0")
        t_best = float((search.point - a) @ (b - a) / length**2)
        ax.plot([t_best * length], [search.score / K], "*", color="C3", ms=16, gid="optimum")
        ax.set_xlabel("distance along the segment from its first end [m]")
        ax.set_ylabel(label)
        return ax
    if region.kind == "polygon":
        origin, E1, E2 = region.origin, region.E[:, 0], region.E[:, 1]
        Q = (region.vertices - origin) @ region.E
        lo, hi = Q.min(axis=0), Q.max(axis=0)
        outline = np.vstack([Q, Q[:1]])
        best = (search.point - origin) @ region.E
        names = ("u, in the region's plane from its centre [m]", "v [m]")
    else:
        sides = np.linalg.norm(region.E, axis=0)
        i, j = np.sort(np.argsort(-sides, kind="stable")[:2])
        origin = search.point.copy()  # the slice through the optimum, in link coordinates
        origin[[i, j]] = 0.0
        E1, E2 = np.eye(3)[i], np.eye(3)[j]
        low, high = region.vertices.min(axis=0), region.vertices.max(axis=0)
        lo, hi = low[[i, j]], high[[i, j]]
        outline = np.array([lo, [hi[0], lo[1]], hi, [lo[0], hi[1]], lo])
        best = search.point[[i, j]]
        names = (f"{'xyz'[i]}, link frame [m]", f"{'xyz'[j]}, link frame [m]")
    us = np.linspace(lo[0], hi[0], resolution)
    vs = np.linspace(lo[1], hi[1], resolution)
    U, V = np.meshgrid(us, vs)
    pts = origin + U[..., None] * E1 + V[..., None] * E2
    values = search.score_at(pts) / K
    if region.kind == "polygon":
        inside = region.contains(np.stack([U, V], axis=-1))
        values = np.where(inside, values, -np.inf)
    shown = np.where(np.isfinite(values), values, np.nan)
    mesh = ax.pcolormesh(U, V, shown, shading="auto", cmap="viridis")
    ax.figure.colorbar(mesh, ax=ax, label=label)
    ax.plot(outline[:, 0], outline[:, 1], color="k", lw=1, gid="region")
    ax.plot([best[0]], [best[1]], "*", color="C3", ms=18, mec="w", gid="optimum")
    ax.set_xlabel(names[0])
    ax.set_ylabel(names[1])
    ax.set_aspect("equal")
    return ax
