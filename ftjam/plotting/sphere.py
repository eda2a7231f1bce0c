r"""Axes, twists and ratios drawn in 3-D: the unit sphere of backup-axis directions.

A backup axis is a unit vector ``a`` and stands for both senses ``+-a``; every direction is a
point of the unit sphere. These helpers draw what the book's notebooks discuss:

* :func:`plot_twist_axis` and :func:`plot_branch_axes`: revolute twist columns (eqs. 1, 5) drawn
  as the lines they are, with the point on each line recovered from the moment part by
  :func:`twist_axis`;
* :func:`plot_ratio_on_sphere` and :func:`plot_ratio_map`: the ratio of eq. (12),
  ``f(a) = |B a| / d``, as a heat map over all unit directions, with its maximum at the axis of
  eq. (11), ``a* = +-B / |B|``;
* :func:`plot_axes_on_sphere` and :func:`plot_axis_sets`: the axis sets of eqs. (13)-(18) (``S``,
  the weighted ``S_w``, ``u1(S_w)``, the realigned vectors and ``s_opt``) for a
  :class:`~ftjam.combination.CombineResult`; :func:`plot_case_ratios` the ratios before and after
  the combination (eqs. 14 and 19).

Every ``plot_*`` takes ``ax=None``: it creates its figure and axes when none is given (a 3-D axes
via ``fig.add_subplot(projection="3d")`` where it draws in space), reuses the one given
otherwise, and returns the Axes it drew on. Matplotlib is imported inside the functions, and no
helper calls ``plt.show()``. Each drawn group of artists carries a ``gid`` (``"unit_sphere"``,
``"ratio"``, ``"optimum"``, ``"S"``, ``"S_w"``, ``"u1"``, ``"S_aligned"``, ``"s_opt"``, ...) so
that a figure can be inspected programmatically.
"""

from __future__ import annotations

import numpy as np

from ..checks import TOL, check_array, check_case, check_index, check_matrix, check_vector
from ..combination import CombineResult
from ._axes import axes2d as _axes2d
from ._axes import axes3d as _axes3d
from ._axes import equal_aspect_3d

__all__ = [
    "twist_axis",
    "direction_angles",
    "sphere_directions",
    "plot_unit_sphere",
    "plot_axes_on_sphere",
    "plot_ratio_on_sphere",
    "plot_ratio_map",
    "plot_axis_sets",
    "plot_case_ratios",
    "plot_twist_axis",
    "plot_branch_axes",
]

#: Colours of the failure cases (matplotlib's ``tab10`` cycle, repeated for more cases).
CASE_COLORS = (
    "tab:blue",
    "tab:orange",
    "tab:green",
    "tab:purple",
    "tab:brown",
    "tab:pink",
    "tab:olive",
    "tab:cyan",
    "tab:gray",
    "tab:red",
)


# --------------------------------------------------------------------------------------------
# Geometry (no matplotlib)
# --------------------------------------------------------------------------------------------


def twist_axis(column, P=None, tol=TOL):
    r"""The line of a revolute (zero-pitch) twist column: its unit direction and nearest point.

    A revolute joint with unit axis ``a`` through ``A`` has the column ``c = [a; a x (P - A)]``
    (eq. 5): the angular part is the direction and the moment part ``v`` is the velocity of the
    platform point ``P``. Of all points on the axis, the one nearest to ``P`` is

    .. math::

        A_0 = P + \frac{\boldsymbol{\omega}\times\mathbf{v}}{\|\boldsymbol{\omega}\|^2},
        \qquad \mathbf{c} = \begin{bmatrix}\boldsymbol{\omega}\\ \mathbf{v}\end{bmatrix}

    because ``v = omega x (P - A) = (A - P) x omega`` and, for ``A - P`` perpendicular to
    ``omega``, ``omega x v = |omega|^2 (A - P)``.

    Parameters
    ----------
    column : array_like, shape (6,)
        Twist ``[omega; v]``, ``v`` the velocity of ``P``.
    P : array_like, shape (3,), optional
        The platform reference point in world coordinates (the origin if omitted).
    tol : float, optional
        Relative tolerance on the pitch test ``omega . v = 0``.

    Returns
    -------
    a : numpy.ndarray, shape (3,)
        Unit direction ``omega / |omega|``.
    A0 : numpy.ndarray, shape (3,)
        The point of the axis nearest to ``P``.

    Raises
    ------
    ValueError
        If ``omega = 0`` (a prismatic or zero twist has no axis line), or ``omega . v != 0``
        (a screw of nonzero pitch, not a revolute column).

    Examples
    --------
    >>> from ftjam import revolute_column
    >>> a, A0 = twist_axis(revolute_column([0, 0, 2], [1.0, 0, 0]), P=[1.0, 0, 0])
    >>> a, A0
    (array([0., 0., 1.]), array([0., 0., 0.]))
    """
    c = check_vector(column, "column", 6)
    P = np.zeros(3) if P is None else check_vector(P, "P")
    omega, v = c[:3], c[3:]
    w2 = float(omega @ omega)
    if np.sqrt(w2) <= tol * max(1.0, float(np.linalg.norm(v))):
        raise ValueError(
            "column has a zero angular part: a prismatic or zero twist has no axis line"
        )
    pitch_scale = max(1.0, np.sqrt(w2) * float(np.linalg.norm(v)))
    if abs(float(omega @ v)) > 1e3 * tol * pitch_scale:
        raise ValueError(
            f"column is not a revolute twist: omega . v = {float(omega @ v):.3g} != 0 (nonzero "
            "pitch)"
        )
    return omega / np.sqrt(w2), P + np.cross(omega, v) / w2 + 0.0


def direction_angles(a):
    """Longitude and latitude, in degrees, of unit directions (azimuth about z, elevation).

    Parameters
    ----------
    a : array_like, shape (3,) or (n, 3)

    Returns
    -------
    lon, lat : float or numpy.ndarray
        ``lon`` in ``(-180, 180]``, ``lat`` in ``[-90, 90]``.

    Examples
    --------
    >>> [round(float(x), 6) for x in direction_angles([0.0, 1.0, 1.0])]
    [90.0, 45.0]
    """
    a = np.asarray(a, dtype=float)
    single = a.ndim == 1
    a = check_array(np.atleast_2d(a), "a", shape=(None, 3))
    norms = np.linalg.norm(a, axis=1)
    if np.any(norms <= TOL):
        raise ValueError("a must hold nonzero directions")
    a = a / norms[:, None]
    lon = np.degrees(np.arctan2(a[:, 1], a[:, 0]))
    # arctan2, not arcsin: arcsin loses half the digits near the poles
    lat = np.degrees(np.arctan2(a[:, 2], np.hypot(a[:, 0], a[:, 1])))
    return (lon[0], lat[0]) if single else (lon, lat)


def sphere_directions(lon, lat):
    """Unit directions from longitude and latitude in degrees (the inverse of
    :func:`direction_angles`), broadcast over the inputs; last axis of the result has length 3.

    Parameters
    ----------
    lon : float or array_like
        Longitude in degrees, measured from ``+x`` towards ``+y``.
    lat : float or array_like
        Latitude in degrees, from ``-90`` (``-z``) to ``90`` (``+z``).

    Examples
    --------
    >>> np.round(sphere_directions(90.0, 0.0), 12)
    array([0., 1., 0.])
    """
    lon, lat = np.radians(np.asarray(lon, float)), np.radians(np.asarray(lat, float))
    return np.stack(
        [np.cos(lat) * np.cos(lon), np.cos(lat) * np.sin(lon), np.sin(lat) + 0.0 * lon], axis=-1
    )


def _check_resolution(resolution, name="resolution", minimum=4):
    if isinstance(resolution, bool) or not isinstance(resolution, int | np.integer):
        raise ValueError(f"{name} must be an integer, got {resolution!r}")
    if resolution < minimum:
        raise ValueError(f"{name} must be at least {minimum}, got {resolution}")
    return int(resolution)


def _check_case(B, d):
    B, d = check_case(B, d, allow_zero=False)
    return B, d, float(np.linalg.norm(B))


def _check_axes_columns(S, name="S"):
    S = check_array(S, name)
    if S.shape == (3,):
        S = S.reshape(3, 1)
    S = check_array(S, name, shape=(3, None))
    if S.shape[1] == 0:
        raise ValueError(f"{name} must hold at least one axis")
    norms = np.linalg.norm(S, axis=0)
    if np.any(norms <= TOL):
        raise ValueError(f"{name}[:, {int(np.argmin(norms))}] is a zero axis")
    return S / norms


def _check_labels(labels, K, name="labels"):
    if labels is None:
        return None
    labels = [str(s) for s in labels]
    if len(labels) != K:
        raise ValueError(f"{name} must give one label per axis: {len(labels)} for {K} axes")
    return labels


# --------------------------------------------------------------------------------------------
# Axes handling
# --------------------------------------------------------------------------------------------


def _has_gid(ax, gid):
    return any(c.get_gid() == gid for c in ax.collections)


def _sphere_frame(ax, radius):
    lim = 1.15 * radius
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_zlim(-lim, lim)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")


def plot_unit_sphere(ax=None, resolution=24, color="0.55", alpha=0.35, linewidth=0.4):
    """Draw the unit sphere as a light wireframe, with equal axis scales.

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D, optional
        A 3-D axes to draw on; a new figure and 3-D axes are created if omitted.
    resolution : int, optional
        Number of latitude bands (at least 4); there are twice as many longitude sectors.
    color, alpha, linewidth : optional
        Style of the wireframe.

    Returns
    -------
    Axes
        The 3-D axes. The wireframe has ``gid="unit_sphere"``.

    Raises
    ------
    ValueError
        If ``ax`` is not a 3-D axes or ``resolution`` is not an integer of at least 4.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> ax = plot_unit_sphere()
    >>> ax.name, [c.get_gid() for c in ax.collections]
    ('3d', ['unit_sphere'])
    """
    n = _check_resolution(resolution)
    ax = _axes3d(ax)
    lon = np.linspace(-180.0, 180.0, 2 * n + 1)
    lat = np.linspace(-90.0, 90.0, n + 1)
    X = sphere_directions(*np.meshgrid(lon, lat))
    wire = ax.plot_wireframe(
        X[..., 0], X[..., 1], X[..., 2], color=color, alpha=alpha, linewidth=linewidth
    )
    wire.set_gid("unit_sphere")
    _sphere_frame(ax, 1.0)
    return ax


def plot_axes_on_sphere(
    S,
    ax=None,
    labels=None,
    weights=None,
    both_senses=False,
    colors=None,
    linewidth=2.0,
    linestyle="-",
    marker="o",
    sphere=True,
    gid="axes",
    label=None,
):
    r"""Draw unit axes ``s_k`` (columns of ``S``) as arrows from the centre of the unit sphere.

    With ``weights`` each arrow has length ``w_k / max(w)``: the columns of the weighted axis
    set ``S_w`` of eq. (17). With ``both_senses`` the opposite sense ``-s_k`` is drawn too,
    dotted: a backup axis is a line, and eq. (11) fixes it only up to sign.

    Parameters
    ----------
    S : array_like, shape (3, K) or (3,)
        Nonzero axes as columns (normalized here).
    ax : Axes3D, optional
        3-D axes to draw on; created if omitted.
    labels : sequence of str, optional
        One label per axis, written beyond the tip.
    weights : array_like, shape (K,), optional
        Non-negative weights, at least one positive; they scale the arrow lengths.
    both_senses : bool, optional
        Also draw ``-s_k`` (dotted).
    colors : str or sequence of K colors, optional
        One colour name for all arrows, or one colour per arrow; the case colours
        :data:`CASE_COLORS` if omitted.
    linewidth, linestyle, marker : optional
        Style of the arrows and of their tips.
    sphere : bool, optional
        Draw the unit sphere first (unless the axes already hold one).
    gid : str, optional
        ``gid`` of the drawn lines; the tips get ``gid + "_tips"``.
    label : str, optional
        Legend label, given to the first arrow only.

    Returns
    -------
    Axes
        The 3-D axes: ``K`` lines (``2K`` with ``both_senses``), one scatter of the ``K`` tips
        and ``K`` texts if labelled.

    Raises
    ------
    ValueError
        On a malformed or zero axis, a wrong number of labels or weights, negative or non-finite
        weights, all weights zero, or a 2-D ``ax``.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> ax = plot_axes_on_sphere([[1, 0], [0, 1], [0, 0]], both_senses=True, labels=["x", "y"])
    >>> len(ax.lines), len(ax.texts)
    (4, 2)
    """
    S = _check_axes_columns(S)
    K = S.shape[1]
    labels = _check_labels(labels, K)
    if weights is None:
        lengths = np.ones(K)
    else:
        w = check_array(weights, "weights", shape=(K,))
        if np.any(w < 0):
            raise ValueError("weights must be non-negative")
        if not np.any(w > 0):
            raise ValueError("weights must have at least one positive entry")
        lengths = w / w.max()
    if colors is None:
        colors = [CASE_COLORS[k % len(CASE_COLORS)] for k in range(K)]
    elif isinstance(colors, str):
        colors = [colors] * K
    else:
        colors = list(colors)
        if len(colors) != K:
            raise ValueError(f"colors must give one colour per axis: {len(colors)} for {K}")
    ax = _axes3d(ax)
    if sphere and not _has_gid(ax, "unit_sphere"):
        plot_unit_sphere(ax)
    tips = S * lengths
    for k in range(K):
        x, y, z = tips[:, k]
        (line,) = ax.plot(
            [0, x], [0, y], [0, z], color=colors[k], linewidth=linewidth, linestyle=linestyle
        )
        line.set_gid(gid)
        if label is not None and k == 0:
            line.set_label(label)
        if both_senses:
            (back,) = ax.plot(
                [0, -x], [0, -y], [0, -z], color=colors[k], linewidth=0.8 * linewidth, ls=":"
            )
            back.set_gid(gid + "_opposite")
        if labels is not None:
            ax.text(*(tips[:, k] * 1.12 + 0.03), labels[k], color=colors[k], fontsize=11)
    dots = ax.scatter(*tips, color=colors, marker=marker, s=22, depthshade=False)
    dots.set_gid(gid + "_tips")
    return ax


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

    B, d, normB = _check_case(B, d)
    n = _check_resolution(resolution)
    ax = _axes3d(ax)
    lon = np.linspace(-180.0, 180.0, 2 * n + 1)
    lat = np.linspace(-90.0, 90.0, n + 1)
    X = sphere_directions(*np.meshgrid(lon, lat))  # (n + 1, 2n + 1, 3)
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
    B, d, normB = _check_case(B, d)
    n = _check_resolution(resolution)
    ax = _axes2d(ax)
    lon_e = np.linspace(-180.0, 180.0, 2 * n + 1)
    lat_e = np.linspace(-90.0, 90.0, n + 1)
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


# --------------------------------------------------------------------------------------------
# The axis sets of eqs. (13)-(18)
# --------------------------------------------------------------------------------------------


def _check_result(result):
    if not isinstance(result, CombineResult):
        raise ValueError(
            f"result must be a CombineResult from ftjam.combine, got {type(result).__name__}"
        )
    return result


def plot_axis_sets(result, ax=None, labels=None, legend=True, view="auto"):
    r"""The axis sets of eqs. (13)-(18) for one branch and backup location, on the unit sphere.

    Drawn from a :class:`~ftjam.combination.CombineResult`:

    * ``S`` (eq. 13), the single-case optima in the senses they were given: thin dotted lines
      (``gid="S"``);
    * ``S_w`` (eq. 17): dots at ``(w_k / max w) s_k`` (``gid="S_w"``), none if every weight is
      zero;
    * ``u1(S_w)``: a dashed black line through the sphere with a triangle at its positive end
      (``gid="u1"``), omitted when it is undefined;
    * the realigned vectors, ``s_k`` in the sense with ``u1 . s_k >= 0``: solid lines
      (``gid="S_aligned"``);
    * ``s_opt`` (eq. 18): a thick red arrow (``gid="s_opt"``).

    Parameters
    ----------
    result : CombineResult
        From :func:`ftjam.combine`.
    ax : Axes3D, optional
        3-D axes to draw on; created if omitted.
    labels : sequence of str, optional
        One label per failure case, written at the realigned tips.
    legend : bool, optional
    view : "auto", None or (elev, azim), optional
        Camera direction. ``"auto"`` looks along the normal of the plane that best fits the
        realigned axes (their left singular vector of the smallest singular value, seen from
        above), so that the axes and ``s_opt`` spread out across the picture; ``None`` keeps
        the axes' current view; a pair is passed to ``ax.view_init``.

    Returns
    -------
    Axes
        The 3-D axes.

    Raises
    ------
    ValueError
        If ``result`` is not a ``CombineResult``, ``labels`` has the wrong length, ``view`` is
        not one of the accepted values, or ``ax`` is not 3-D.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from ftjam import combine
    >>> r = combine([[1.0, 0.2, 0.0], [0.8, -0.5, 0.3], [-0.9, 0.1, 0.4]], [1.0, 1.0, 1.0])
    >>> ax = plot_axis_sets(r, legend=False)
    >>> sorted({line.get_gid() for line in ax.lines})
    ['S', 'S_aligned', 's_opt', 'u1']
    """
    r = _check_result(result)
    K = r.K
    labels = _check_labels(labels, K)
    camera = _axis_sets_view(r, view)
    ax = _axes3d(ax, figsize=(10.0, 8.5))
    if camera is not None:
        ax.view_init(*camera)
    plot_unit_sphere(ax)
    colors = [CASE_COLORS[k % len(CASE_COLORS)] for k in range(K)]
    plot_axes_on_sphere(
        r.S, ax, colors=colors, linewidth=1.0, linestyle=":", marker=".", gid="S", label="S"
    )
    plot_axes_on_sphere(
        r.S_aligned, ax, labels=labels, colors=colors, gid="S_aligned", label="realigned s_k"
    )
    weights = np.linalg.norm(r.S_w, axis=0)
    if np.any(weights > 0):
        Sw = ax.scatter(
            *r.S_w, color=colors, marker="D", s=36, edgecolors="k", depthshade=False, label="S_w"
        )
        Sw.set_gid("S_w")
    if np.any(r.u1):
        (u1,) = ax.plot(
            *np.column_stack([-1.3 * r.u1, 1.3 * r.u1]), "k--", linewidth=1.2, label="u1(S_w)"
        )
        u1.set_gid("u1")
        head = ax.scatter(*(1.3 * r.u1), color="k", marker="^", s=40, depthshade=False)
        head.set_gid("u1_head")
    (s_opt,) = ax.plot(
        *np.column_stack([np.zeros(3), 1.2 * r.s_opt]), color="red", linewidth=3.5, label="s_opt"
    )
    s_opt.set_gid("s_opt")
    tip = ax.scatter(*(1.2 * r.s_opt), color="red", marker="*", s=140, depthshade=False)
    tip.set_gid("s_opt_tip")
    _sphere_frame(ax, 1.2)
    if legend:
        ax.legend(
            loc="upper left",
            bbox_to_anchor=(1.02, 1.0),
            fontsize=10,
            title="degenerate" if r.degenerate else None,
        )
    return ax


def _axis_sets_view(r, view):
    """Camera (elev, azim) in degrees for :func:`plot_axis_sets`, or None to keep the view."""
    if view is None:
        return None
    if isinstance(view, str):
        if view != "auto":
            raise ValueError(f'view must be "auto", None or (elev, azim), got {view!r}')
        U, _, _ = np.linalg.svd(np.column_stack([r.S_aligned, r.s_opt]), full_matrices=True)
        n = U[:, 2]
        n = -n if n[2] < 0 else n
        return float(np.degrees(np.arcsin(np.clip(n[2], -1.0, 1.0)))), float(
            np.degrees(np.arctan2(n[1], n[0]))
        )
    cam = check_array(view, "view", shape=(2,))
    return float(cam[0]), float(cam[1])


def plot_case_ratios(result, ax=None, labels=None):
    """Bar chart of each case's ratio at its own optimum (eq. 14) and at ``s_opt`` (eq. 19).

    A ratio of 1 means the backup restores the manipulability the platform had before the jam;
    the dashed line marks it.

    Parameters
    ----------
    result : CombineResult
    ax : Axes, optional
        2-D axes to draw on; created if omitted.
    labels : sequence of str, optional
        One tick label per case (``"k = 1"``, ... if omitted).

    Returns
    -------
    Axes
        The 2-D axes with ``2K`` bars: ``K`` with ``gid="f"``, then ``K`` with ``gid="f_opt"``.

    Raises
    ------
    ValueError
        If ``result`` is not a ``CombineResult``, ``labels`` has the wrong length, or ``ax`` is
        3-D.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from ftjam import combine
    >>> ax = plot_case_ratios(combine([[1.0, 0.2, 0.0], [0.8, -0.5, 0.3]], [1.0, 1.0]))
    >>> len(ax.patches)
    4
    """
    r = _check_result(result)
    K = r.K
    labels = _check_labels(labels, K) or [f"k = {k + 1}" for k in range(K)]
    ax = _axes2d(ax, figsize=(max(9.5, 0.6 * K + 2.0), 4.8))
    x = np.arange(K)
    width = 0.38
    bars_f = ax.bar(x - width / 2, r.f, width, label="f_k at its own optimum s_k (eq. 14)")
    for bar in bars_f:
        bar.set_gid("f")
    bars_o = ax.bar(x + width / 2, r.f_opt, width, label="f_k,opt at s_opt (eq. 19)")
    for bar in bars_o:
        bar.set_gid("f_opt")
    ax.axhline(1.0, color="k", linestyle="--", linewidth=0.8)
    ax.set_xticks(x)
    ax.set_xticklabels(labels, rotation=45 if K > 8 else 0, ha="right" if K > 8 else "center")
    ax.set_ylabel("ratio f (eq. 12)")
    ax.set_ylim(0.0, 1.3 * max(float(np.max(r.f)), 1.0))  # room for the legend above the bars
    ax.legend(fontsize=10, loc="upper left", ncols=2)
    return ax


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
