"""``combine``: eqs. (13)-(20) end to end, the robust realignment, the guarantee, the result."""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ..checks import (
    REALIGN_TOL,
    TOL,
    canonical_sign,
    check_cases,
    choose_axis,
    tied_with_best,
)
from ..maxmin import max_min_method  # the certified search of the guarantee, a module below
from ._alignment import (
    log_weight_opt,
    optimal_ratios,
    principal_direction,
    realign_axes,
    resultant_axis,
    weighted_axis_set,
)
from ._pruning import (
    COMBINE_METHODS,
    PRUNE_FROM_K,
    _check_grid,
    _fragile_weights,
    _pruned_log_weights,
)
from ._weights import (
    CHUNK_ENTRIES,
    _chunk_columns,
    _kernel_inputs,
    axis_set,
    log_weights,
    ratio_matrix,
    single_case_ratios,
)

__all__ = [
    "CombineResult",
    "MAX_ALTERNATIVES",
    "combine",
]


@dataclass(frozen=True, eq=False)
class CombineResult:
    """Everything eqs. (13)-(20) compute for one branch and backup location.

    Attributes
    ----------
    B : numpy.ndarray, shape (K, 3)
    d : numpy.ndarray, shape (K,)
    S : numpy.ndarray, shape (3, K)
        Single-case optimal axes (eq. 13), in the senses of ``B``.
    f : numpy.ndarray, shape (K,)
        Single-case optimal ratios (eq. 14).
    log_w : numpy.ndarray, shape (K,)
        Log weights (eq. 16); ``-inf`` for a zero weight. On the pruned path, exact where
        ``log_w_exact`` and an upper bound elsewhere (more than ``PRUNE_MARGIN + log K`` below
        the largest), so that ``log_w`` is at least the true log weight everywhere.
    S_w : numpy.ndarray, shape (3, K)
        Weighted axes (eq. 17), scaled so the largest weight is 1; on the pruned path the
        columns of the pruned candidates are 0 (their weights are below ``exp(-PRUNE_MARGIN) /
        K`` of the largest, see the module notes).
    u1 : numpy.ndarray, shape (3,)
        Principal direction of ``S_w``; zero when undetermined.
    S_aligned : numpy.ndarray, shape (3, K)
        The candidate axes in the senses that describe ``s_opt``: the realigned axes whose
        resultant it is (the paper's realignment unless it was fragile, see the module notes),
        or, when the guarantee returned another axis (``fallback``), each axis in its sense
        towards ``s_opt`` (as given where it is orthogonal to ``s_opt`` within ``tol``).
    s_opt : numpy.ndarray, shape (3,)
        The combined backup axis (eq. 18; robust realignment and guarantee of the module notes),
        in the canonical sense.
    f_opt : numpy.ndarray, shape (K,)
        Ratios at ``s_opt`` (eq. 19).
    log_w_opt : float
        Log weight of ``s_opt`` (eq. 20).
    degenerate : bool
        The paper's sense choice was a tie (see the module notes).
    reasons : tuple of str
        Why, when ``degenerate``, ``fragile`` or a ``fallback`` was taken.
    tied : numpy.ndarray of bool, shape (K,)
        Cases whose sense the paper's ``u1`` could not decide (kept as given).
    weighted : bool
        Whether eq. (18) was replaced by the weighted-sum variant.
    paper_S_aligned : numpy.ndarray, shape (3, K)
        The paper's realignment (``u1`` and the tie rule), unchanged.
    paper_s_opt : numpy.ndarray, shape (3,)
        The paper's ``s_opt`` of eq. (18), unchanged (the reproduction of Section 4).
    singular_values : numpy.ndarray, shape (3,)
        Of ``S_w``; the relative gap of the first two decides whether ``u1`` is fragile.
    fragile : bool
        Whether the paper's realignment was fragile (``REALIGN_TOL``), so that ``s_opt`` comes
        from the robust realignment.
    ambiguous : tuple of int
        Candidates whose sense the robust realignment found orthogonal to the resultant and
        kept as given (a true tie: the example's mirror twins); empty when the guarantee
        returned another axis (``fallback``: no sense choice decides that axis).
    alternatives : tuple of numpy.ndarray
        ``s_opt`` first, then the axes of the other resolutions of the ambiguous choices
        (canonical sense, distinct lines, at most :data:`MAX_ALTERNATIVES`); ``s_opt`` alone
        after a ``fallback``.
    fallback : str or None
        ``"best_single"`` or ``"max_min"`` when the guarantee replaced the realigned axis.
    restores_all : bool
        Whether ``s_opt`` restores every case: no ratio of ``f_opt`` is zero by the zero rule
        (:func:`ftjam.failure.axis_ratios`), computed for the axis returned, fallback or not.
    best_alternative : numpy.ndarray or None, shape (3,)
        When the guarantee could not be met (``restores_all`` false): the best alternative the
        guarantee found, the max-min axis of the certified search (the largest worst-case
        ratio it reached), carried beside ``s_opt``; ``None`` otherwise.
    method : str
        ``"full"`` or ``"pruned"``: the path that computed the log weights.
    log_w_exact : numpy.ndarray of bool, shape (K,)
        Where ``log_w`` is exact (everywhere on the full path).
    pruning : dict
        How much work the log weights took: ``method``, ``K``, ``kept`` (candidates evaluated
        exactly), ``pruned``, ``terms`` (ratios ``f_{g,k}`` evaluated; ``K**2`` on the full
        path) and, on the pruned path, the other statistics of :func:`pruned_log_weights` and
        ``kept_by_pruning`` (the candidates the pruning kept; ``kept`` adds those a fragile
        realignment needed, see the module notes).
    """

    B: np.ndarray
    d: np.ndarray
    S: np.ndarray
    f: np.ndarray
    log_w: np.ndarray
    S_w: np.ndarray
    u1: np.ndarray
    S_aligned: np.ndarray
    s_opt: np.ndarray
    f_opt: np.ndarray
    log_w_opt: float
    degenerate: bool
    reasons: tuple = field(default=())
    tied: np.ndarray = field(default=None, repr=False)
    weighted: bool = False
    paper_S_aligned: np.ndarray = field(default=None, repr=False)
    paper_s_opt: np.ndarray = None
    singular_values: np.ndarray = field(default=None, repr=False)
    fragile: bool = False
    ambiguous: tuple = ()
    alternatives: tuple = ()
    fallback: str | None = None
    restores_all: bool = True
    best_alternative: np.ndarray | None = None
    method: str = "full"
    log_w_exact: np.ndarray = field(default=None, repr=False)
    pruning: dict = field(default_factory=dict, repr=False)

    @property
    def K(self):
        """Number of failure cases."""
        return self.B.shape[0]

    @cached_property
    def G(self):
        """The full ``K x K`` matrix of eq. (15), computed on first access (on either path)."""
        return ratio_matrix(self.B, self.d, self.S)

    @property
    def best_single(self):
        """Index of the single-case axis with the largest weight (lowest index on ties).

        Weights within the tie tolerance of the largest (:func:`~ftjam.checks.tied_with_best`)
        count as tied, so that rounding noise cannot change the index.
        """
        return _best_index(self.log_w)

    @property
    def worst_case(self):
        """Index of the case with the smallest ratio at ``s_opt``."""
        return int(np.argmin(self.f_opt))

    @cached_property
    def paper_f_opt(self):
        """Ratios at the paper's ``s_opt`` (eq. 19), shape (K,)."""
        return optimal_ratios(self.B, self.d, self.paper_s_opt)

    @property
    def paper_log_w_opt(self):
        """Log weight of the paper's ``s_opt`` (eq. 20)."""
        return log_weight_opt(self.paper_f_opt)

    @property
    def tie(self):
        """Whether ``s_opt`` was chosen among tied alternatives (listed in ``alternatives``)."""
        return len(self.alternatives) > 1


#: Largest number of alternative axes :func:`combine` lists for ambiguous sense choices.
MAX_ALTERNATIVES = 8


def _best_index(log_w):
    """Lowest index among the log weights tied with the largest (the tie rule)."""
    return int(np.argmax(tied_with_best(log_w)))


def _resultant_or_fallback(S_aligned, weights, u1, determined, log_w, S):
    """Eq. (18) (plain or weighted sum), with the paper's fallbacks when the sum vanishes."""
    s = resultant_axis(S_aligned, weights)
    vanished = not s.any()
    if vanished:
        s = u1 if determined else S[:, _best_index(log_w)].copy()
    return canonical_sign(s), vanished


def _weight_order(log_w, tol):
    """Indices by decreasing weight; weights within ``tol`` (relative, in ``w``) in index order."""
    order = sorted(range(log_w.size), key=lambda k: (-log_w[k], k))
    groups, top = [], None
    for k in order:
        lw = log_w[k]
        same = groups and (
            (top == -np.inf and lw == -np.inf) or (top != -np.inf and lw >= top - tol)
        )
        if same:
            groups[-1].append(k)
        else:
            groups.append([k])
            top = lw
    return [k for g in groups for k in sorted(g)]


def _fragile_order(log_w, fragile, tol):
    """The fragile candidates in the order of :func:`_weight_order`, from the weights needed.

    The order of the whole set restricted to the fragile candidates, computed on the
    candidates whose log weight is at least the smallest finite one of a fragile candidate,
    and the fragile ones of weight zero: a candidate below that comes after every fragile one
    of nonzero weight in the scan of :func:`_weight_order` and cannot change their groups, nor
    the index order of the group of zero weights. So the pruned path needs the exact weights
    of these candidates only.
    """
    finite = fragile & np.isfinite(log_w)
    keep = fragile.copy()
    if finite.any():
        keep |= log_w >= log_w[finite].min()
    sub = np.flatnonzero(keep)
    order = sub[_weight_order(log_w[sub], tol)]
    return order[fragile[order]]


def _robust_senses(S, log_w, weights, senses, fragile, order, tol, forced=None):
    """The robust realignment (module notes): fragile senses agree with the running resultant.

    ``senses`` holds the decided senses (+-1) of the candidates that are not fragile. Returns
    the senses and the indices whose choice was ambiguous (kept as given). ``forced`` maps an
    index to the sense it must take (to list the other resolution of an ambiguous choice).
    """
    senses = senses.copy()
    w = np.ones(S.shape[1]) if weights is None else weights
    partial = (S[:, ~fragile] * (senses[~fragile] * w[~fragile])).sum(axis=1)
    ambiguous = []
    for k in order:
        if not fragile[k]:
            continue
        dot = float(partial @ S[:, k])
        if forced is not None and k in forced:
            senses[k] = forced[k]
        elif not partial.any():
            senses[k] = 1.0  # the first vector placed: its sense only sets the overall sign
        elif abs(dot) <= tol * float(np.linalg.norm(partial)):
            senses[k] = 1.0  # orthogonal to everything placed so far: keep the given sense
            ambiguous.append(int(k))
        else:
            senses[k] = 1.0 if dot > 0 else -1.0
        partial = partial + senses[k] * w[k] * S[:, k]
    return senses, ambiguous


def _restores_every_case(f_opt):
    """Whether no ratio ``f_opt`` (of :func:`ftjam.failure.axis_ratios`, the zero rule applied)
    is zero: the axis restores every case."""
    return bool(np.all(f_opt > 0))


def _senses_towards(S, s, tol):
    """The senses (+-1) that turn each column of ``S`` towards ``s`` (+1 within ``tol`` of
    orthogonal: the sense given)."""
    return np.where(s @ S < -tol, -1.0, 1.0)


def _restoring_alternative(B, d, log_w, S):
    """An axis that restores every case, for the guarantee.

    Returns ``(axis, name, proved_none, best_found)``: the best single-case axis when its
    weight is nonzero (all its ratios are then positive), else the max-min axis of the
    certified search when its worst ratio is positive; else ``axis`` is ``None``,
    ``proved_none`` is true when the search's certified bound on the worst ratio is zero, and
    ``best_found`` is the search's max-min axis, the best alternative it found.
    """
    k = _best_index(log_w)
    if np.isfinite(log_w[k]):
        return canonical_sign(S[:, k]), "best_single", False, None
    mm = max_min_method(B, d)
    if mm.min_f > 0:
        return mm.axis, "max_min", False, None
    proved_none = bool(mm.upper_bound is not None and mm.upper_bound <= 0)
    return None, None, proved_none, mm.axis


def combine(
    B,
    d,
    *,
    weighted=False,
    tol=TOL,
    realign_tol=REALIGN_TOL,
    guarantee=True,
    chunk_entries=CHUNK_ENTRIES,
    method="auto",
    grid=None,
):
    r"""Combine ``K`` failure cases into one backup axis, eqs. (13)-(20).

    The paper's steps, with its realignment made robust where it is fragile and the guarantee
    that the axis returned restores every case when some axis does (module notes); the
    paper's own ``s_opt`` is kept in :attr:`CombineResult.paper_s_opt`.

    .. math::

        {}^{i}\mathbf{s}_{opt} = \frac{\sum_k {}^{i}\mathbf{s}_k}{\|\sum_k {}^{i}\mathbf{s}_k\|}

    Parameters
    ----------
    B : array_like, shape (K, 3)
        Row ``g`` is ``B`` of eq. (10) for failure case ``g``.
    d : array_like, shape (K,)
        ``d[g] = |N_g^T c_j|``, so that ``f_g(s) = |B[g] . s| / d[g]``.
    weighted : bool, optional
        Use the weighted sum ``sum_k w_k s_k`` instead of eq. (18)'s plain sum (a variant for
        comparison; the paper sums the realigned unit vectors).
    tol : float, optional
        Tie tolerance of the paper's steps for ``u1`` and the sense choice
        (:data:`~ftjam.checks.TOL`).
    realign_tol : float, optional
        Below this relative margin a sense choice is fragile
        (:data:`~ftjam.checks.REALIGN_TOL`).
    guarantee : bool, optional
        Apply the guarantee (module notes); ``False`` returns the realigned axis as it is.
    chunk_entries : int, optional
        Entries of ``G`` evaluated at once.
    method : {"auto", "full", "pruned"}, optional
        ``"full"``: every log weight from every entry of ``G`` (``K**2`` ratios; eq. 16 as
        printed). ``"pruned"``: the exact pruned path (:func:`pruned_log_weights`; about ``K``
        times the candidates within reach of the largest weight). ``"auto"``: the full path
        for ``K <= PRUNE_FROM_K``, else the pruned one. Both give the same ``s_opt``,
        ``f_opt``, ``log_w_opt``, largest ``log w``, senses, flags and reasons (module notes).
    grid : int, optional
        Divisions per cube face of the pruning cells (:func:`pruned_log_weights`); the pruned
        path's speed only.

    Returns
    -------
    CombineResult

    Raises
    ------
    ValueError
        On malformed ``B`` or ``d``, ``K = 0``, a zero row of ``B``, ``d[g] <= 0``, an
        unknown ``method`` or a bad ``grid``.

    Warns
    -----
    UserWarning
        When ``s_opt`` leaves a case unrestored and the search neither found an axis that
        restores every case nor proved that none exists.

    Examples
    --------
    The two cases of the paper's example are orthogonal to each other's optimum, so both
    weights vanish and the senses stay as given; the other choice gives the mirror axis:

    >>> r = combine([[0, -0.428, 0], [0.409, 0, -0.098]], [0.331, 0.2443])
    >>> r.degenerate, np.round(r.s_opt, 3), np.round(r.alternatives[1], 3)
    (True, array([ 0.688, -0.707, -0.165]), array([ 0.688,  0.707, -0.165]))
    """
    B, d = check_cases(B, d)
    if not (np.isfinite(tol) and 0 < tol < 1):
        raise ValueError(f"tol must be a small positive number, got {tol!r}")
    if not (np.isfinite(realign_tol) and tol <= realign_tol < 1):
        raise ValueError(f"realign_tol must lie in [tol, 1), got {realign_tol!r}")
    for name, flag in (("weighted", weighted), ("guarantee", guarantee)):
        if not isinstance(flag, bool | np.bool_):
            raise ValueError(f"{name} must be True or False, got {flag!r}")
    if method not in COMBINE_METHODS:
        raise ValueError(f"method must be one of {COMBINE_METHODS}, got {method!r}")
    K = B.shape[0]
    grid = _check_grid(grid, K)
    if method == "auto":
        method = "full" if K <= PRUNE_FROM_K else "pruned"
    S = axis_set(B)
    f = single_case_ratios(B, d)
    line = False
    if method == "full":
        log_w = log_weights(B, d, S, chunk_entries)
        exact = np.ones(K, dtype=bool)
        stats = {"method": "full", "K": K, "kept": K, "pruned": 0, "terms": K * K}
        S_w = weighted_axis_set(S, log_w)
    else:
        UT, base = _kernel_inputs(B, d)
        step = _chunk_columns(K, chunk_entries)
        log_w, exact, stats = _pruned_log_weights(S, UT, base, step, grid)
        line = bool(stats.get("line", False))
        stats["kept_by_pruning"] = stats["kept"]
        # on one line every weight is tied (module notes, "Pruning"): every column weighs 1
        S_w = S.copy() if line else weighted_axis_set(S, np.where(exact, log_w, -np.inf))
    # the SVD of S_w is that of its nonzero columns (on the pruned path, a few of K)
    live = S_w.any(axis=0)
    S_w_live = S_w[:, live] if live.any() and not live.all() else S_w
    u1, determined = principal_direction(S_w_live, tol)
    S_aligned, tied = realign_axes(S, u1, determined, tol)
    reasons = []
    if np.all(log_w == -np.inf):
        reasons.append("all weights are zero (S_w = 0), so u1 is undefined")
    elif not determined:
        reasons.append("the two largest singular values of S_w are equal, so u1 is not unique")
    elif tied.any():
        reasons.append(f"{int(tied.sum())} axis(es) orthogonal to u1 within tolerance")
    degenerate = bool(reasons)
    weights = None
    if weighted:
        top = float(log_w.max())
        weights = np.zeros_like(log_w) if top == -np.inf else np.exp(log_w - top)
        if line:
            weights = np.ones_like(log_w)  # every weight tied (module notes, "Pruning")
        else:
            weights[~exact] = 0.0  # below exp(-PRUNE_MARGIN) / K each: see the module notes
        if not weights.any():
            weights = None
            reasons.append("weighted sum with all weights zero: fell back to the plain sum")
    paper_s_opt, vanished = _resultant_or_fallback(S_aligned, weights, u1, determined, log_w, S)
    if vanished:
        reasons.append("the realigned axes sum to zero; s_opt fell back to u1 or the best axis")

    # -- fragility of the paper's realignment, and the robust realignment ------------------
    sv = np.linalg.svd(S_w_live, compute_uv=False)
    sv = np.concatenate([sv, np.zeros(3 - sv.size)])
    gap_fragile = not determined or sv[0] - sv[1] <= realign_tol * sv[0]
    fragile = np.ones(S.shape[1], dtype=bool) if gap_fragile else np.abs(u1 @ S) <= realign_tol
    senses = np.sign(np.sum(S_aligned * S, axis=0))  # the paper's senses (+-1 per candidate)
    ambiguous, alternatives = [], [paper_s_opt]
    s_opt, S_opt_aligned = paper_s_opt, S_aligned
    if fragile.any():
        if method == "pruned":
            # the order of the fragile candidates needs their exact weights, and those of the
            # candidates that may lie among them (module notes, "Pruning")
            _fragile_weights(S, UT, base, step, log_w, exact, fragile, realign_tol, stats)
        order = _fragile_order(np.where(exact, log_w, -np.inf), fragile, realign_tol)
        senses, ambiguous = _robust_senses(S, log_w, weights, senses, fragile, order, realign_tol)
        S_opt_aligned = S * senses
        s_opt, _ = _resultant_or_fallback(S_opt_aligned, weights, u1, determined, log_w, S)
        alternatives = [s_opt]
        for k in ambiguous[:MAX_ALTERNATIVES]:
            other, _ = _robust_senses(
                S, log_w, weights, np.sign(np.sum(S_aligned * S, axis=0)), fragile, order,
                realign_tol, forced={k: -1.0},
            )  # fmt: skip
            alternatives.append(_resultant_or_fallback(S * other, weights, u1, True, log_w, S)[0])
        if gap_fragile and determined:
            reasons.append(
                "the two largest singular values of S_w are within REALIGN_TOL: u1 is fragile, "
                "the senses come from the robust realignment"
            )
        elif not gap_fragile:
            reasons.append(
                f"{int(fragile.sum())} sense choice(s) within REALIGN_TOL of u1's plane: fragile, "
                "chosen by the robust realignment"
            )
    alternatives = choose_axis(np.array(alternatives)) if len(alternatives) > 1 else [s_opt]
    alternatives = [s_opt] + [a for a in alternatives if 1.0 - abs(float(a @ s_opt)) > tol]

    # -- the guarantee ----------------------------------------------------------------------
    f_opt = optimal_ratios(B, d, s_opt)
    fallback = best_alternative = None
    restores_all = _restores_every_case(f_opt)
    if guarantee and not restores_all:
        axis, name, proved_none, best_found = _restoring_alternative(B, d, log_w, S)
        if axis is not None:
            lost = int(np.count_nonzero(f_opt == 0))
            reasons.append(
                f"the realigned axis restored {f_opt.size - lost} of {f_opt.size} cases; the "
                f"{name.replace('_', ' ')} axis restores every case and is returned instead"
            )
            s_opt, fallback = axis, name
            # every field now describes the axis returned: its ratios, the candidates in
            # their senses towards it, no ambiguous sense choice and no alternative
            f_opt = optimal_ratios(B, d, s_opt)
            restores_all = _restores_every_case(f_opt)
            S_opt_aligned = S * _senses_towards(S, s_opt, tol) + 0.0  # no -0.0
            ambiguous, alternatives = [], [s_opt]
        elif proved_none:
            reasons.append("no axis restores every case (the certified search proves it)")
        else:
            best_alternative = best_found
            message = (
                "s_opt leaves a case unrestored and no axis restoring every case was found "
                "(the search's budget ran out before it could prove that none exists); the "
                "max-min axis found is carried in best_alternative"
            )
            reasons.append(message)
            warnings.warn(message, UserWarning, stacklevel=2)
    return CombineResult(
        B=B,
        d=d,
        S=S,
        f=f,
        log_w=log_w,
        S_w=S_w,
        u1=u1,
        S_aligned=S_opt_aligned,
        s_opt=s_opt,
        f_opt=f_opt,
        log_w_opt=log_weight_opt(f_opt),
        degenerate=degenerate,
        reasons=tuple(reasons),
        tied=tied,
        weighted=weighted,
        paper_S_aligned=S_aligned,
        paper_s_opt=paper_s_opt,
        singular_values=sv,
        fragile=bool(fragile.any()),
        ambiguous=tuple(ambiguous),
        alternatives=tuple(alternatives),
        fallback=fallback,
        restores_all=restores_all,
        best_alternative=best_alternative,
        method=method,
        log_w_exact=exact,
        pruning=stats,
    )
