"""The unit sphere of axis directions, and axes drawn on it as arrows from its centre.

:func:`plot_unit_sphere` draws the sphere; :func:`plot_axes_on_sphere` draws unit axes (the
columns of ``S``, optionally weighted as in ``S_w``). The checks and the case colours here serve
every plot of :mod:`ftjam.plotting.sphere`.
"""

from __future__ import annotations

import numpy as np

from ...checks import TOL, check_array
from ...directions import sphere_directions
from .._axes import axes3d as _axes3d
from .._axes import check_resolution

__all__ = ["plot_unit_sphere", "plot_axes_on_sphere"]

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


def _lon_lat_edges(n):
    """Longitudes and latitudes (degrees) of ``n`` latitude bands and ``2 n`` sectors."""
    return np.linspace(-180.0, 180.0, 2 * n + 1), np.linspace(-90.0, 90.0, n + 1)


def _sphere_grid(n):
    """The unit directions at the corners of :func:`_lon_lat_edges`, shape (n + 1, 2n + 1, 3)."""
    return sphere_directions(*np.meshgrid(*_lon_lat_edges(n)))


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
    n = check_resolution(resolution)
    ax = _axes3d(ax)
    X = _sphere_grid(n)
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
