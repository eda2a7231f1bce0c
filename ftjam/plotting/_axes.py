"""The Axes that every ``plot_*`` helper draws on: created when none is given, checked if given.

matplotlib is imported only when a figure has to be made. :func:`check_resolution` checks the
number of grid points of a map drawn on them; :data:`PLANES` and :func:`plane_segment` draw 3-D
points on a 2-D Axes in a coordinate plane.
"""

from __future__ import annotations

import numpy as np

from ..checks import TOL

#: The coordinate planes a 3-D drawing can be projected on: name -> the two coordinates kept.
PLANES = {"xy": (0, 1), "xz": (0, 2), "yz": (1, 2)}


def axes3d(ax, figsize=(12.0, 10.5)):
    """Return ``ax``, or a new 3-D Axes of a new figure; raise ``ValueError`` for a 2-D one."""
    if ax is None:
        import matplotlib.pyplot as plt

        fig = plt.figure(figsize=figsize)
        return fig.add_subplot(projection="3d")
    if getattr(ax, "name", None) != "3d":
        raise ValueError(
            "ax must be a 3-D Axes (fig.add_subplot(projection='3d')), got "
            f"{type(ax).__name__} with projection {getattr(ax, 'name', None)!r}"
        )
    return ax


def axes2d(ax, figsize=(11.0, 6.0)):
    """Return ``ax``, or a new 2-D Axes of a new figure; raise ``ValueError`` for a 3-D one."""
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=figsize)
        return ax
    if getattr(ax, "name", None) != "rectilinear":
        raise ValueError(
            f"ax must be a 2-D Axes, got {type(ax).__name__} with projection "
            f"{getattr(ax, 'name', None)!r}"
        )
    return ax


def check_resolution(resolution, name="resolution", minimum=4):
    """Return ``resolution`` as ``int``: grid points of a sampled map, an integer >= ``minimum``."""
    if isinstance(resolution, bool) or not isinstance(resolution, int | np.integer):
        raise ValueError(f"{name} must be an integer, got {resolution!r}")
    if resolution < minimum:
        raise ValueError(f"{name} must be at least {minimum}, got {resolution}")
    return int(resolution)


def plane_segment(ax, p, q, ij, gid, **style):
    """Draw the segment from ``p`` to ``q`` (3-D points) in the plane ``ij``; return its line.

    ``ij`` is a pair of :data:`PLANES`; ``style`` goes to ``ax.plot``.
    """
    (line,) = ax.plot([p[ij[0]], q[ij[0]]], [p[ij[1]], q[ij[1]]], **style)
    line.set_gid(gid)
    return line


def equal_aspect_3d(ax, points, margin=0.1, unit="m"):
    """Give a 3-D Axes one scale on all three axes, a cube around ``points`` (shape (..., 3))."""
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    centre = (lo + hi) / 2
    half = max(float(np.max(hi - lo)) / 2, TOL) * (1 + margin)
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel(f"x [{unit}]")
    ax.set_ylabel(f"y [{unit}]")
    ax.set_zlabel(f"z [{unit}]")
