"""Plots of the planar method: the ratio over backup locations, force lines, a planar 3-RRR."""

from __future__ import annotations

import numpy as np

from ..checks import check_array, check_polygon, check_vector
from ..planar import Planar3RRR, check_planar_cases, log_ratio_product
from ._axes import axes2d, check_resolution

__all__ = ["plot_planar_ratio_map", "plot_planar_robot"]


def _check_extent(extent):
    ext = check_array(extent, "extent", shape=(4,))
    if not (ext[0] < ext[1] and ext[2] < ext[3]):
        raise ValueError(
            f"extent must be (x_min, x_max, y_min, y_max) with x_min < x_max and y_min < y_max, "
            f"got {tuple(float(x) for x in ext)}"
        )
    return ext


def plot_planar_ratio_map(
    W, b, d, extent, *, resolution=401, log=None, region=None, mark=None, lines=True, ax=None
):
    r"""Heat map over backup locations ``A_r`` of the planar ratio, or of the log of the product.

    For one case (``K = 1``) it draws ``f(A_r) = |w . A_r + b| / d``, the ratio of the
    distances of ``A_r`` and of the jammed joint from the force line; for several cases, the
    log of the product of the ratios, ``sum_k log f_k(A_r)`` (``log`` chooses explicitly). The
    force lines ``w_k . A + b_k = 0`` are drawn dashed (where ``f_k = 0``).

    Parameters
    ----------
    W : array_like, shape (K, 2)
    b, d : array_like, shape (K,)
        Cases ``(w_k, b_k, d_k)`` of :func:`ftjam.planar.planar_failure_case`.
    extent : tuple (x_min, x_max, y_min, y_max)
        ``(x_min, x_max, y_min, y_max)`` of the map, metres.
    resolution : int, optional
        Grid points per side (at least 2).
    log : bool, optional
        Draw ``sum_k log f_k`` (default: only when ``K > 1``).
    region : array_like, shape (V, 2), optional
        A convex polygon drawn as an outline (the allowed backup locations).
    mark : array_like, shape (2,), optional
        A location marked with a star (e.g. the optimum).
    lines : bool, optional
        Draw the force lines.
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.axes.Axes

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> ax = plot_planar_ratio_map([[0, 0.4]], [-0.16], [0.16], (-0.5, 1.5, -0.5, 1.5))
    >>> ax.images[0].get_array().shape, [ln.get_gid() for ln in ax.lines]
    ((401, 401), ['force line 0'])
    """
    W, b, d = check_planar_cases(W, b, d)
    ext = _check_extent(extent)
    resolution = check_resolution(resolution, minimum=2)
    log = W.shape[0] > 1 if log is None else bool(log)
    ax = axes2d(ax, figsize=(10.0, 6.5))
    xs = np.linspace(ext[0], ext[1], resolution)
    ys = np.linspace(ext[2], ext[3], resolution)
    grid = np.stack(np.meshgrid(xs, ys), axis=-1)
    if log:
        values = log_ratio_product(W, b, d, grid)
        finite = values[np.isfinite(values)]
        vmin = float(np.percentile(finite, 2)) if finite.size else -1.0
        values = np.maximum(values, vmin)
        label = "log of the product of the ratios"
        cmap = "magma"
    else:
        values = np.abs(grid @ W[0] + b[0]) / d[0]
        label = r"$f(A_r) = \mathrm{dist}(A_r, \ell)\,/\,\mathrm{dist}(A_j, \ell)$"
        cmap = "viridis"
    im = ax.imshow(values, origin="lower", extent=tuple(ext), cmap=cmap, aspect="equal")
    cbar = ax.figure.colorbar(im, ax=ax, shrink=0.9)
    cbar.set_label(label, fontsize=12)
    if not log:
        levels = np.arange(0.5, float(values.max()), 0.5)
        if levels.size:
            cs = ax.contour(xs, ys, values, levels=levels, colors="white", linewidths=0.6)
            ax.clabel(cs, fmt="%.1f", fontsize=9)
    if lines:
        for k, (w, bk) in enumerate(zip(W, b, strict=True)):
            _draw_line(ax, w, bk, ext, gid=f"force line {k}")
    if region is not None:
        V = check_polygon(region)
        closed = np.vstack([V, V[:1]])
        (ln,) = ax.plot(closed[:, 0], closed[:, 1], "-", color="cyan", lw=2, label="region")
        ln.set_gid("region")
    if mark is not None:
        m = check_vector(mark, "mark", 2)
        (ln,) = ax.plot(*m, marker="*", ms=20, color="gold", mec="black", ls="none")
        ln.set_gid("mark")
        ln.set_label("best location")
    ax.set_xlim(ext[0], ext[1])
    ax.set_ylim(ext[2], ext[3])
    ax.set_xlabel("backup location x [m]", fontsize=12)
    ax.set_ylabel("backup location y [m]", fontsize=12)
    ax.tick_params(labelsize=10)
    return ax


def _draw_line(ax, w, b, ext, gid):
    """Draw the line ``w . x + b = 0`` across the extent (nothing for ``w = 0``)."""
    if abs(w[1]) >= abs(w[0]):
        if w[1] == 0:
            return
        x = np.array([ext[0], ext[1]])
        y = -(b + w[0] * x) / w[1]
    else:
        y = np.array([ext[2], ext[3]])
        x = -(b + w[1] * y) / w[0]
    (ln,) = ax.plot(x, y, "--", color="white", lw=1.2, alpha=0.9)
    ln.set_gid(gid)


def plot_planar_robot(robot, pose, *, backup=None, labels=True, ax=None):
    """Draw a :class:`~ftjam.planar.Planar3RRR` at ``pose``: base, branches, platform, joints.

    Parameters
    ----------
    robot : Planar3RRR
    pose : array_like, shape (3,)
        ``(x, y, phi)``: metres, metres, degrees.
    backup : array_like, shape (2,), optional
        A backup location drawn as an open circle.
    labels : bool, optional
        Name the joints ``A_i``, ``E_i``, ``C_i`` and the point P.
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.axes.Axes

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> ax = plot_planar_robot(Planar3RRR(), [0.7, 0.6, 60.0])
    >>> [ln.get_gid() for ln in ax.lines][:3]
    ['base', 'branch 0', 'active joint 0']
    """
    if not isinstance(robot, Planar3RRR):
        raise ValueError(f"robot must be a Planar3RRR, got {type(robot).__name__}")
    pts = robot.joint_points(pose)
    P = check_vector(pose, "pose", 3)[:2]
    ax = axes2d(ax, figsize=(7.0, 6.0))
    A = robot.base_points()
    tri = np.vstack([A, A[:1]])
    (ln,) = ax.plot(tri[:, 0], tri[:, 1], ":", color="0.4", lw=1)
    ln.set_gid("base")
    C = pts[:, 2]
    plat = np.vstack([C, C[:1]])
    (patch,) = ax.fill(plat[:, 0], plat[:, 1], color="0.75", alpha=0.8, ec="black")
    patch.set_gid("platform")
    for i, branch in enumerate(pts):
        (ln,) = ax.plot(branch[:, 0], branch[:, 1], "-o", color=f"C{i}", lw=3, ms=7, mec="black")
        ln.set_gid(f"branch {i}")
        (ln,) = ax.plot(*branch[0], marker="s", ms=10, color=f"C{i}", mec="black")
        ln.set_gid(f"active joint {i}")
        if labels:
            for name, X in zip("AEC", branch, strict=True):
                ax.annotate(
                    f"${name}_{i + 1}$", X, textcoords="offset points", xytext=(6, 6), fontsize=11
                )
    (ln,) = ax.plot(*P, marker="+", ms=12, mew=2, color="black")
    ln.set_gid("P")
    if labels:
        ax.annotate("$P$", P, textcoords="offset points", xytext=(6, -14), fontsize=11)
    if backup is not None:
        Ar = check_vector(backup, "backup", 2)
        (ln,) = ax.plot(*Ar, marker="o", ms=11, mfc="none", mec="red", mew=2, ls="none")
        ln.set_gid("backup")
        if labels:
            ax.annotate("$A_r$", Ar, textcoords="offset points", xytext=(8, -14), fontsize=11)
    ax.set_aspect("equal")
    if not ax.get_xlabel():
        ax.set_xlabel("x [m]", fontsize=12)
    if not ax.get_ylabel():
        ax.set_ylabel("y [m]", fontsize=12)
    return ax
