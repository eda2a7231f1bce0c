r"""The fragility of the sense choice near the example's mirror-symmetric pose, as a figure.

:func:`fragility_sweep` moves one pose coordinate of the paper's example across its mirror plane
(``theta_x``, ``theta_z`` or ``p_y``: the mirror ``y -> -y`` maps the pose with offset ``t`` to
the pose with offset ``-t``) and combines, at every offset, the two cases of branch 1 at
location A (one pose) and the four cases of the *mirror pair* of poses ``{-t, +t}``, with the
paper's path (:attr:`~ftjam.combination.CombineResult.paper_s_opt`) and the library's
(:attr:`~ftjam.combination.CombineResult.s_opt`), and optionally the max-min axis of the pair
(:func:`ftjam.methods.max_min_method`). :func:`plot_fragility_sweep` draws one panel of it: the
jump of ``s_opt`` to its mirror (``quantity="axis"``) or the worst ratio of the mirror pair, where
the paper's senses cancel (``quantity="pair_min_f"``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..checks import check_array
from ..combination import combine
from ._axes import axes2d

__all__ = ["MIRROR_COORDINATES", "FragilitySweep", "fragility_sweep", "plot_fragility_sweep"]

#: Pose coordinates whose sign the example's mirror ``y -> -y`` reverses (index in the pose).
MIRROR_COORDINATES = {"theta_x": 0, "theta_z": 2, "p_y": 4}


@dataclass(frozen=True, eq=False)
class FragilitySweep:
    """The data of :func:`fragility_sweep`.

    Attributes
    ----------
    coordinate : str
        The pose coordinate swept (a key of :data:`MIRROR_COORDINATES`).
    offsets : numpy.ndarray, shape (n,)
        Offsets from the example pose (degrees for an angle, metres for ``p_y``).
    paper_s : numpy.ndarray, shape (n, 3)
        The paper's ``s_opt`` at the one pose of each offset.
    library_s : numpy.ndarray, shape (n, 3)
        The library's ``s_opt`` there.
    paper_f, library_f : numpy.ndarray, shape (n, 2)
        Their ratios (joint 1, joint 3 jammed).
    pair_paper_min_f, pair_library_min_f : numpy.ndarray, shape (n,)
        The worst ratio at the paper's and at the library's ``s_opt`` of the mirror pair of
        poses ``{-t, +t}`` (four cases).
    pair_max_min_f : numpy.ndarray, shape (n,)
        The max-min axis's worst ratio on the pair (NaN where not computed).
    fragile, pair_fragile : numpy.ndarray of bool, shape (n,)
        Whether the realignment was fragile (the robust realignment was used).
    """

    coordinate: str
    offsets: np.ndarray
    paper_s: np.ndarray
    library_s: np.ndarray
    paper_f: np.ndarray
    library_f: np.ndarray
    pair_paper_min_f: np.ndarray
    pair_library_min_f: np.ndarray
    pair_max_min_f: np.ndarray
    fragile: np.ndarray
    pair_fragile: np.ndarray


def fragility_sweep(offsets, coordinate="theta_x", model=None, max_min=True):
    """Combine the example's cases as one pose coordinate crosses the mirror plane.

    Parameters
    ----------
    offsets : array_like, shape (n,)
        Offsets of ``coordinate`` from the example pose (degrees or metres); every pose
        ``+-t`` must be reachable.
    coordinate : {"theta_x", "theta_z", "p_y"}, optional
        The coordinate swept; the mirror ``y -> -y`` reverses its sign.
    model : ParallelManipulator, optional
        The example manipulator (:func:`ftjam.model.example_manipulator`) if omitted.
    max_min : bool, optional
        Also compute the max-min axis of each mirror pair (about a second each).

    Returns
    -------
    FragilitySweep

    Raises
    ------
    ValueError
        On an unknown ``coordinate``, offsets that are not a non-empty finite vector or an
        unreachable pose.

    Examples
    --------
    >>> sweep = fragility_sweep([-0.5, 0.5], max_min=False)
    >>> np.round(sweep.paper_s[:, 1], 3) + 0.0  # the y component jumps to the mirror
    array([-0.707,  0.707])
    >>> np.round(sweep.pair_paper_min_f, 3) + 0.0, np.round(sweep.pair_library_min_f, 3)
    (array([0., 0.]), array([0.915, 0.915]))
    """
    from ..model import EXAMPLE_POSE, example_manipulator
    from ..study import failure_cases

    if coordinate not in MIRROR_COORDINATES:
        raise ValueError(
            f"coordinate must be one of {list(MIRROR_COORDINATES)}, got {coordinate!r}"
        )
    t = check_array(offsets, "offsets", ndim=1)
    if t.size == 0:
        raise ValueError("offsets must hold at least one offset")
    if not isinstance(max_min, bool | np.bool_):
        raise ValueError(f"max_min must be True or False, got {max_min!r}")
    model = example_manipulator() if model is None else model
    k = MIRROR_COORDINATES[coordinate]
    plus = np.tile(np.asarray(EXAMPLE_POSE, dtype=float), (t.size, 1))
    plus[:, k] += t
    minus = plus.copy()
    minus[:, k] -= 2 * t
    ok = model.reachable(np.vstack([plus, minus]))
    if not ok.all():
        bad = int(np.flatnonzero(~ok)[0]) % t.size
        raise ValueError(f"offsets[{bad}] = {t[bad]:g}: a pose of the sweep is not reachable")
    one = failure_cases(model, plus, 0)
    n = t.size
    out = {
        key: np.empty(shape)
        for key, shape in (
            ("paper_s", (n, 3)),
            ("library_s", (n, 3)),
            ("paper_f", (n, 2)),
            ("library_f", (n, 2)),
            ("pair_paper_min_f", n),
            ("pair_library_min_f", n),
        )
    }
    out["pair_max_min_f"] = np.full(n, np.nan)
    fragile, pair_fragile = np.zeros(n, dtype=bool), np.zeros(n, dtype=bool)
    for m in range(n):
        rows = one.pose_index == m
        r = combine(one.B[rows], one.d[rows])
        out["paper_s"][m], out["library_s"][m] = r.paper_s_opt, r.s_opt
        out["paper_f"][m], out["library_f"][m] = r.paper_f_opt, r.f_opt
        fragile[m] = r.fragile
        pair = failure_cases(model, np.array([minus[m], plus[m]]), 0)
        q = combine(pair.B, pair.d)
        out["pair_paper_min_f"][m] = q.paper_f_opt.min()
        out["pair_library_min_f"][m] = q.f_opt.min()
        pair_fragile[m] = q.fragile
        if max_min:
            from ..methods import max_min_method

            out["pair_max_min_f"][m] = max_min_method(pair.B, pair.d).min_f
    return FragilitySweep(
        coordinate=coordinate, offsets=t, fragile=fragile, pair_fragile=pair_fragile, **out
    )


_UNITS = {"theta_x": "deg", "theta_z": "deg", "p_y": "m"}


def plot_fragility_sweep(sweep, quantity="axis", ax=None):
    """One panel of a :class:`FragilitySweep`.

    Parameters
    ----------
    sweep : FragilitySweep
    quantity : {"axis", "pair_min_f"}, optional
        ``"axis"``: the ``y`` component of ``s_opt`` at one pose (paper and library, as markers
        at the offsets computed: the jump to the mirror twin) with its two ratios on the same
        axes; ``"pair_min_f"``: the worst ratio
        of the mirror pair of poses at the paper's and the library's ``s_opt`` (the
        cancellation) and at the max-min axis.
    ax : Axes, optional

    Returns
    -------
    Axes
        Lines with ``gid`` ``"paper"`` and ``"library"`` (and ``"f_1"``, ``"f_3"`` for
        ``"axis"``, ``"max_min"`` for ``"pair_min_f"`` when computed), and the reference lines
        ``"mirror_pose"`` (offset 0) and ``"zero"``.

    Raises
    ------
    ValueError
        If ``sweep`` is not a :class:`FragilitySweep`, ``quantity`` is unknown or ``ax`` is 3-D.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> sweep = fragility_sweep([-0.5, 0.5], max_min=False)
    >>> ax = plot_fragility_sweep(sweep, "pair_min_f")
    >>> sorted(ln.get_gid() for ln in ax.lines)
    ['library', 'mirror_pose', 'paper', 'zero']
    """
    if not isinstance(sweep, FragilitySweep):
        raise ValueError(f"sweep must be a FragilitySweep, got {type(sweep).__name__}")
    if quantity not in ("axis", "pair_min_f"):
        raise ValueError(f"quantity must be 'axis' or 'pair_min_f', got {quantity!r}")
    ax = axes2d(ax, figsize=(8.0, 5.0))
    t = sweep.offsets
    if quantity == "axis":
        lines = [
            ("paper", sweep.paper_s[:, 1],
             dict(color="tab:blue", ls="none", marker="o", ms=8, label="paper: $s_y$")),
            ("library", sweep.library_s[:, 1],
             dict(color="tab:orange", ls="none", marker="x", ms=8, mew=2, label="library: $s_y$")),
            ("f_1", sweep.library_f[:, 0],
             dict(color="tab:green", lw=1.5, label="$f_1$ (joint 1 jammed)")),
            ("f_3", sweep.library_f[:, 1],
             dict(color="tab:purple", lw=1.5, label="$f_3$ (joint 3 jammed)")),
        ]  # fmt: skip
        ylabel = "$y$ component of $s_{opt}$; ratios at $s_{opt}$"
    else:
        lines = [
            ("paper", sweep.pair_paper_min_f,
             dict(color="tab:blue", ls="none", marker="o", ms=8, label="paper's $s_{opt}$")),
            ("library", sweep.pair_library_min_f,
             dict(color="tab:orange", ls="none", marker="x", ms=8, mew=2,
                  label="library's $s_{opt}$")),
        ]  # fmt: skip
        if np.isfinite(sweep.pair_max_min_f).any():
            lines.append(
                ("max_min", sweep.pair_max_min_f,
                 dict(color="tab:green", lw=1.5, ls=":", label="max-min axis"))
            )  # fmt: skip
        ylabel = "worst ratio of the mirror pair"
    for gid, y, style in lines:
        (ln,) = ax.plot(t, y, **style)
        ln.set_gid(gid)
    ax.axvline(0.0, color="0.6", lw=0.8).set_gid("mirror_pose")
    ax.axhline(0.0, color="0.6", lw=0.8).set_gid("zero")
    unit = _UNITS[sweep.coordinate]
    ax.set_xlabel(f"offset of {sweep.coordinate} from the example pose [{unit}]")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=9)
    return ax
