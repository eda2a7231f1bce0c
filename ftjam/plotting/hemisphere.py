r"""Backup axes as a flat map: the upper hemisphere in Lambert's equal-area projection.

A backup axis is a line: ``s`` and ``-s`` are the same revolute joint. Every axis therefore has
exactly one representative on the closed upper hemisphere (``s_z >= 0``; on the equator the one
with the first non-zero component positive), and the hemisphere can be drawn flat. Lambert's
azimuthal equal-area projection about the pole ``+z``,

.. math::

    (X, Y) = \frac{1}{\sqrt{1 + s_z}}\,(s_x, s_y), \qquad X^2 + Y^2 = 1 - s_z ,

maps the hemisphere onto the unit disk (the pole to the centre, the equator to the rim) and
keeps areas: equal areas of the disk are equal solid angles of directions, so a cluster of axes
looks as large as it is. Azimuth is the polar angle of the map; the rim is horizontal.

* :func:`~ftjam.directions.lambert_project` and :func:`~ftjam.directions.lambert_unproject` are
  the projection and its inverse, and :func:`~ftjam.directions.fold_to_upper` the upper
  representative of a line (:mod:`ftjam.directions`, the one convention of the package;
  importable from here as before);
* :func:`log_weight_field` evaluates ``log w(s) = sum_g log f_g(s)``, ``f_g(s) = |B_g s|/d_g``
  (eqs. 12, 16), on unit directions;
* :func:`plot_hemisphere_frame` draws the disk, circles of equal elevation and the azimuths of
  ``x`` and ``y``;
* :func:`plot_hemisphere_field` draws a field of the failure cases behind the axes: the log
  weight ``log10 w(s)`` or the product ``w(s) = prod_g f_g(s)``;
* :func:`plot_hemisphere_axes` marks axes (candidates, ``u1``, ``s_opt``, other methods);
* :func:`plot_axis_hemisphere` draws a whole :class:`~ftjam.combination.CombineResult`: the
  field, the candidates sized and coloured by weight, ``u1`` and ``s_opt``.
"""

from __future__ import annotations

import numpy as np

from ..checks import check_cases
from ..combination import CombineResult
from ..directions import fold_to_upper, lambert_project, lambert_unproject
from ..failure import log_weight
from ._axes import axes2d

__all__ = [
    "fold_to_upper",
    "lambert_project",
    "lambert_unproject",
    "log_weight_field",
    "plot_hemisphere_frame",
    "plot_hemisphere_field",
    "plot_hemisphere_axes",
    "plot_axis_hemisphere",
    "other_markers",
    "OTHER_MARKERS",
    "SPARE_MARKERS",
    "MANY_CANDIDATES",
]

#: Elevations (degrees above the horizontal plane) of the drawn circles.
ELEVATIONS = (30.0, 60.0)


def _check_cases(B, d):
    return check_cases(B, d, allow_zero_rows=True)


def log_weight_field(B, d, s):
    r"""``log w(s)`` of the failure cases ``(B_g, d_g)`` at unit directions ``s`` (eqs. 12, 16).

    .. math::

        \log w(\mathbf{s}) = \sum_g \log f_g(\mathbf{s}), \qquad
        f_g(\mathbf{s}) = \frac{|B_g\,\mathbf{s}|}{d_g}

    Parameters
    ----------
    B : array_like, shape (K, 3)
    d : array_like, shape (K,)
    s : array_like, shape (..., 3)
        Unit directions.

    Returns
    -------
    numpy.ndarray, shape s.shape[:-1]
        Natural logarithms; ``-inf`` where some ``f_g`` is zero, by the zero rule of
        :func:`ftjam.failure.log_weight` (this is that function).

    Raises
    ------
    ValueError
        If the shapes do not match or a ``d_g`` is not positive.

    Examples
    --------
    >>> w = np.exp(log_weight_field([[2.0, 0, 0], [0, 3.0, 0]], [1.0, 1.0], [0.6, 0.8, 0.0]))
    >>> round(float(w), 6)  # (2 * 0.6) * (3 * 0.8)
    2.88
    """
    return log_weight(B, d, s)


def _disk_grid(resolution):
    """A square grid over the map: ``X``, ``Y``, the mask of the disk and the directions there.

    ``resolution`` points along each side of ``[-1, 1]^2``; outside the disk the direction is
    the pole's (the centre's), to be masked by the caller.
    """
    g = np.linspace(-1.0, 1.0, int(resolution))
    X, Y = np.meshgrid(g, g)
    inside = X**2 + Y**2 <= 1.0
    return X, Y, inside, lambert_unproject(np.where(inside, X, 0.0), np.where(inside, Y, 0.0))


def _disk(ax, figsize=(11.5, 10.5)):
    ax = axes2d(ax, figsize=figsize)
    ax.set_aspect("equal")
    ax.set_xlim(-1.22, 1.22)
    ax.set_ylim(-1.22, 1.22)
    ax.set_xticks([])
    ax.set_yticks([])
    for side in ax.spines.values():
        side.set_visible(False)
    return ax


def plot_hemisphere_frame(ax=None, fontsize=11):
    """The frame of the Lambert map: the rim, circles of equal elevation and the x, y azimuths.

    Parameters
    ----------
    ax : Axes, optional
        2-D axes; created if omitted.
    fontsize : float, optional

    Returns
    -------
    Axes

    Raises
    ------
    ValueError
        If ``ax`` is not 2-D.
    """
    ax = _disk(ax)
    t = np.linspace(0.0, 2.0 * np.pi, 361)
    (rim,) = ax.plot(np.cos(t), np.sin(t), color="k", linewidth=1.2)
    rim.set_gid("rim")
    for elev in ELEVATIONS:
        rho = np.sqrt(1.0 - np.sin(np.radians(elev)))
        (c,) = ax.plot(rho * np.cos(t), rho * np.sin(t), color="0.5", linewidth=0.6, ls=":")
        c.set_gid("elevation")
        ax.text(
            rho * np.cos(np.radians(-62)),
            rho * np.sin(np.radians(-62)),
            f"{elev:.0f}°",
            fontsize=fontsize - 2,
            color="0.35",
            ha="center",
            va="center",
        )
    for label, (x, y) in (("+x", (1, 0)), ("-x", (-1, 0)), ("+y", (0, 1)), ("-y", (0, -1))):
        (spoke,) = ax.plot([0, x], [0, y], color="0.6", linewidth=0.5, ls=":")
        spoke.set_gid("azimuth")
        ax.text(1.1 * x, 1.1 * y, label, fontsize=fontsize, ha="center", va="center")
    ax.text(0.0, 0.0, "+z", fontsize=fontsize - 1, ha="left", va="bottom", color="0.35")
    return ax


def plot_hemisphere_field(
    B, d, ax=None, quantity="log_w", resolution=201, cmap="viridis", floor=-6.0, colorbar=True
):
    r"""A contour map of the failure cases' ``log10 w(s)`` or ``w(s)`` over the hemisphere.

    ``w(s) = prod_g f_g(s)`` with ``f_g(s) = |B_g s| / d_g`` (eqs. 12, 16) for every axis ``s``;
    drawn on the Lambert map (:func:`lambert_project`).

    Parameters
    ----------
    B : array_like, shape (K, 3)
    d : array_like, shape (K,)
    ax : Axes, optional
    quantity : {"log_w", "product"}, optional
        ``"log_w"`` draws ``log10 w(s)`` (clipped below at ``floor``); ``"product"`` draws
        ``w(s)`` itself.
    resolution : int, optional
        Grid points along each side of the disk (at least 21).
    cmap : str, optional
    floor : float, optional
        Lowest ``log10 w`` drawn (zero weights are shown at the floor).
    colorbar : bool, optional

    Returns
    -------
    Axes
        The axes; the filled contours carry ``gid="field"``.

    Raises
    ------
    ValueError
        For malformed ``B``, ``d``, an unknown ``quantity``, a too small ``resolution`` or a 3-D
        ``ax``.
    """
    B, d = _check_cases(B, d)
    if quantity not in ("log_w", "product"):
        raise ValueError(f'quantity must be "log_w" or "product", got {quantity!r}')
    if not isinstance(resolution, (int, np.integer)) or resolution < 21:
        raise ValueError(f"resolution must be an integer >= 21, got {resolution!r}")
    if not np.isfinite(floor):
        raise ValueError(f"floor must be finite, got {floor!r}")
    ax = _disk(ax)
    X, Y, inside, s = _disk_grid(resolution)
    logw = log_weight_field(B, d, s)
    if quantity == "log_w":
        Z = np.maximum(logw / np.log(10.0), floor)
        label = r"$\log_{10} w(\mathbf{s})$"
    else:
        Z = np.exp(logw)
        label = r"$w(\mathbf{s}) = \prod_g f_g(\mathbf{s})$"
    Z = np.ma.masked_where(~inside, Z)
    cs = ax.contourf(X, Y, Z, levels=14, cmap=cmap)
    cs.set_gid("field")
    lines = ax.contour(X, Y, Z, levels=cs.levels[::2], colors="k", linewidths=0.3, alpha=0.5)
    lines.set_gid("field_lines")
    if colorbar:
        cb = ax.figure.colorbar(cs, ax=ax, shrink=0.78, pad=0.02)
        cb.set_label(label, fontsize=11)
        cb.ax.tick_params(labelsize=10)
    return ax


def plot_hemisphere_axes(
    s, ax=None, marker="o", color="k", size=60, label=None, gid="axes", names=None, **kwargs
):
    """Mark axis lines ``+-s`` on the Lambert map.

    Parameters
    ----------
    s : array_like, shape (3,) or (M, 3)
        Axis directions (either sense).
    ax : Axes, optional
    marker, color, label : optional
        Passed to ``ax.scatter``; ``color`` may be one colour or one value per axis (with
        ``cmap`` and ``vmin``/``vmax`` in ``kwargs``).
    size : float or array_like, optional
        Marker area in points squared, one value or one per axis.
    gid : str, optional
        The ``gid`` of the drawn collection.
    names : sequence of str, optional
        A text written next to each marker.
    **kwargs
        Further arguments of ``ax.scatter``.

    Returns
    -------
    Axes

    Raises
    ------
    ValueError
        If a direction is zero or malformed, or ``names`` has the wrong length.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> ax = plot_hemisphere_axes([[0.0, 0.0, -1.0]])
    >>> (ax.collections[0].get_offsets() + 0.0).tolist()
    [[0.0, 0.0]]
    """
    xy = lambert_project(s)
    if names is not None and len(names) != len(xy):
        raise ValueError(f"names must give one text per axis: {len(names)} for {len(xy)}")
    ax = _disk(ax) if ax is None else axes2d(ax)
    sc = ax.scatter(
        xy[:, 0], xy[:, 1], marker=marker, c=color, s=size, label=label, zorder=5, **kwargs
    )
    sc.set_gid(gid)
    if names is not None:
        for (x, y), name in zip(xy, names, strict=True):
            ax.annotate(
                name,
                (x, y),
                xytext=(6, 6),
                textcoords="offset points",
                fontsize=11,
                zorder=6,
                bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.75},
            )
    return ax


#: Above this many candidates the map draws them as small thin-edged circles.
MANY_CANDIDATES = 40

#: The one legend of the hemisphere maps: each named axis has its own marker and colour in every
#: figure (a square is always the max-min axis, a plus the global maximum of ``w``).
OTHER_MARKERS = {
    "max-min axis": ("s", "C2"),
    "global max of w": ("P", "C3"),
    "mirror axis": ("X", "0.55"),
}

#: Markers for names outside :data:`OTHER_MARKERS`, in order; never one of its markers.
SPARE_MARKERS = (("v", "C4"), ("h", "C5"), ("p", "C6"), ("<", "C8"))


def other_markers(others):
    """The marker and colour of each named axis of :func:`plot_axis_hemisphere`'s ``others``.

    A name of :data:`OTHER_MARKERS` always gets its own marker, whatever else is drawn; other
    names get the :data:`SPARE_MARKERS` in order, none of which means anything else.

    Parameters
    ----------
    others : dict of str to array_like shape (3,)

    Returns
    -------
    dict of str to (str, str)
        ``name -> (marker, colour)``, in the order of ``others``.

    Raises
    ------
    ValueError
        If there are more unknown names than :data:`SPARE_MARKERS`.

    Examples
    --------
    >>> other_markers({"mirror axis": [0, 0, 1], "max-min axis": [1, 0, 0]})
    {'mirror axis': ('X', '0.55'), 'max-min axis': ('s', 'C2')}
    """
    unknown = [name for name in others if name not in OTHER_MARKERS]
    if len(unknown) > len(SPARE_MARKERS):
        raise ValueError(
            f"others names {len(unknown)} axes outside OTHER_MARKERS; at most "
            f"{len(SPARE_MARKERS)} can be drawn with markers of their own"
        )
    spare = dict(zip(unknown, SPARE_MARKERS, strict=False))
    return {name: OTHER_MARKERS.get(name, spare.get(name)) for name in others}


def plot_axis_hemisphere(
    result, ax=None, others=None, field="log_w", labels=None, legend=True, floor=-6.0
):
    r"""The weighted axis sets of eqs. (13)-(18) on the Lambert map of the hemisphere.

    Behind: the field of :func:`plot_hemisphere_field` of the result's cases (``log10 w(s)`` or
    ``w(s)``). On it: the candidates ``s_k`` (eq. 13) as circles whose size and colour show
    ``log10 w_k`` (eq. 16; a zero weight is an open grey circle), ``u1(S_w)`` as a black
    triangle (omitted when undefined), ``s_opt`` (eq. 18) as a red star, and any other axes given
    in ``others`` with the one legend of :func:`other_markers` (the max-min axis a green square,
    the global maximum of ``w`` a red plus, a mirror axis a grey cross).

    Parameters
    ----------
    result : CombineResult
        From :func:`ftjam.combine`.
    ax : Axes, optional
    others : dict of str to array_like shape (3,), optional
        Further axes to mark, e.g. other methods' choices.
    field : {"log_w", "product"} or None, optional
        The background; ``None`` for none.
    labels : sequence of str, optional
        One name per candidate, written beside it.
    legend : bool, optional
        A legend below the map.
    floor : float, optional
        Lowest ``log10 w`` of the background and of the candidates' colour scale.

    Returns
    -------
    Axes

    Raises
    ------
    ValueError
        If ``result`` is not a ``CombineResult``, ``field`` is unknown, ``labels`` has the wrong
        length or an axis of ``others`` is zero.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from ftjam import combine
    >>> r = combine([[1.0, 0.2, 0.1], [0.8, -0.5, 0.3], [-0.9, 0.1, 0.4]], [1.0, 1.0, 1.0])
    >>> ax = plot_axis_hemisphere(r, legend=False)
    >>> sorted(c.get_gid() for c in ax.collections if c.get_gid() in ("S", "s_opt", "u1"))
    ['S', 's_opt', 'u1']
    """
    if not isinstance(result, CombineResult):
        raise ValueError(f"result must be a CombineResult, got {type(result).__name__}")
    if field not in ("log_w", "product", None):
        raise ValueError(f'field must be "log_w", "product" or None, got {field!r}')
    if labels is not None and len(labels) != result.K:
        raise ValueError(f"labels must give one name per case: {len(labels)} for {result.K}")
    others = {} if others is None else dict(others)
    ax = _disk(ax)
    if field is not None:
        plot_hemisphere_field(result.B, result.d, ax=ax, quantity=field, floor=floor)
    plot_hemisphere_frame(ax)
    lw = result.log_w / np.log(10.0)
    zero = ~np.isfinite(lw)
    many = result.K > MANY_CANDIDATES  # small, thin-edged circles that do not bury the map
    big, edge = (24.0, 0.25) if many else (200.0, 0.8)
    S = result.S.T
    if np.any(~zero):
        vals = lw[~zero]
        span = max(float(vals.max() - vals.min()), 1e-12)
        sizes = 0.2 * big + 0.8 * big * (vals - vals.min()) / span
        plot_hemisphere_axes(
            S[~zero],
            ax,
            color=vals,
            size=sizes,
            cmap="plasma",
            vmin=max(vals.min(), floor),
            vmax=max(vals.max(), floor + 1e-9),
            edgecolors="k",
            linewidths=edge,
            gid="S",
            label=r"candidates $\mathbf{s}_k$ (size, colour: $\log_{10} w_k$)",
        )
        cb = ax.figure.colorbar(ax.collections[-1], ax=ax, location="left", shrink=0.6, pad=0.02)
        cb.set_label(r"candidates: $\log_{10} w_k$", fontsize=11)
        cb.ax.tick_params(labelsize=10)
    if np.any(zero):
        plot_hemisphere_axes(
            S[zero],
            ax,
            color="none",
            edgecolors="0.25",
            linewidths=0.6 if many else 1.5,
            size=30 if many else 90,
            gid="S" if np.all(zero) else "S_zero",
            label=r"candidates with $w_k = 0$",
        )
    if labels is not None:
        for (x, y), name in zip(lambert_project(S), labels, strict=True):
            ax.annotate(name, (x, y), xytext=(7, -12), textcoords="offset points", fontsize=11)
    if np.any(result.u1):
        plot_hemisphere_axes(
            result.u1, ax, marker="^", color="k", size=110, gid="u1", label=r"$\mathbf{u}_1(S_w)$"
        )
    plot_hemisphere_axes(
        result.s_opt,
        ax,
        marker="*",
        color="red",
        size=320,
        gid="s_opt",
        edgecolors="k",
        linewidths=0.6,
        label=r"$\mathbf{s}_{opt}$ (eq. 18)",
    )
    for k, (name, (marker, color)) in enumerate(other_markers(others).items()):
        plot_hemisphere_axes(
            others[name],
            ax,
            marker=marker,
            color=color,
            size=110,
            edgecolors="k",
            linewidths=0.6,
            gid=f"other_{k}",
            label=name,
        )
    if legend:
        ax.legend(
            loc="upper center", bbox_to_anchor=(0.5, -0.04), ncol=2, fontsize=10, frameon=False
        )
    return ax
