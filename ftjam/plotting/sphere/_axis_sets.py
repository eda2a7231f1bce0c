"""The axis sets of eqs. (13)-(18) of a :class:`~ftjam.combination.CombineResult`, and its ratios.

:func:`plot_axis_sets` draws ``S``, ``S_w``, ``u1(S_w)``, the realigned axes and ``s_opt`` on
the unit sphere; :func:`plot_case_ratios` the ratios before and after the combination (eqs. 14
and 19).
"""

from __future__ import annotations

import numpy as np

from ...checks import check_array
from ...combination import CombineResult
from .._axes import axes2d as _axes2d
from .._axes import axes3d as _axes3d
from ._unit import CASE_COLORS, _check_labels, _sphere_frame, plot_axes_on_sphere, plot_unit_sphere

__all__ = ["plot_axis_sets", "plot_case_ratios"]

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
    plot_unit_sphere(ax, resolution=12, alpha=0.2)  # a light sphere, no grid: the axes stand out
    ax.grid(False)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.pane.set_fill(False)
        axis.pane.set_edgecolor("0.85")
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
