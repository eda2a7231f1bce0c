"""The exact pruned path of eq. (16): cells of cases, upper bounds, the candidates within reach."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..checks import (
    TOL,
    check_cases,
)
from ._weights import (
    _TERM_CEILING,
    CHUNK_ENTRIES,
    _chunk_columns,
    _kernel_inputs,
    _log_weight_columns,
    _partial_slack,
    axis_set,
)

__all__ = [
    "PRUNE_MARGIN",
    "PRUNE_FROM_K",
    "PRUNE_GRID_MAX",
    "PRUNE_CELL_CASES",
    "DOT_ROUNDING",
    "ANGLE_SLACK",
    "COMBINE_METHODS",
    "default_grid",
    "pruned_log_weights",
]

# ------------------------------------------------------------------------------------------
# The exact pruned path (see the module notes, "Pruning")
# ------------------------------------------------------------------------------------------

#: Pruning margin of the pruned path, in ``log w``. A candidate is dropped when an upper bound
#: of its ``log w_k`` lies more than ``PRUNE_MARGIN + log K`` below the largest ``log w`` found
#: so far; the dropped candidates then weigh together less than ``K * exp(-PRUNE_MARGIN -
#: log K) = exp(-40) = 4.2e-18`` of the largest weight, below half an ulp (``2**-53 =
#: 1.1e-16``) of the largest column of ``S_w`` (which is 1): leaving them out changes no sum
#: of eqs. (17)-(18) in double precision. The factor ``exp(3.3) = 26`` between the two numbers
#: absorbs rounding: the bounds hold in exact arithmetic on the stored unit vectors, and the
#: full path's own ``log w_k`` differs from that by at most ``6.7e-16 / |cos|`` per case
#: (:data:`DOT_ROUNDING`), below ``1e-12`` per case where ``|cos| >= 1e-3`` and ``6.7e-7`` even
#: at ``|cos| = TOL``: at most 3.3 in all up to ``K = 5 * 10**6`` cases whatever the cosines.
PRUNE_MARGIN = 40.0

#: ``combine(method="auto")`` takes the full path for ``K <= PRUNE_FROM_K`` cases and the
#: pruned path above. Both give the same ``s_opt``; the full path also gives every ``log w_k``
#: exactly (the book's plots show them all), and at this size it takes under 0.1 s.
PRUNE_FROM_K = 5000

#: Divisions per cube face of the pruning cells at most (``3 * 32**2 = 3072`` cells).
PRUNE_GRID_MAX = 32

#: Cases per pruning cell the default grid aims at: ``grid = sqrt(K / PRUNE_CELL_CASES)``,
#: between 2 and :data:`PRUNE_GRID_MAX`.
PRUNE_CELL_CASES = 64

#: Bound on how far two evaluations of ``|u . s|`` for the same unit 3-vectors can differ:
#: each is within ``3 * 2**-53 / (1 - 3 * 2**-53) = 3.3e-16`` of the exact product (three
#: products and two sums, with or without fused multiply-adds), so two differ by less than
#: ``6.7e-16``. Added to every cosine, or bound of one, that enters an upper bound of ``log w``.
DOT_ROUNDING = 1e-15

#: Radians added to every cell radius and taken from every angle that enters a bound, against
#: the rounding of ``arcsin`` and ``arccos``.
ANGLE_SLACK = 1e-12

#: The methods of :func:`combine`.
COMBINE_METHODS = ("auto", "full", "pruned")


def default_grid(K):
    """The default number of divisions per cube face of the pruning cells for ``K`` cases.

    ``sqrt(K / PRUNE_CELL_CASES)`` rounded down, between 2 and :data:`PRUNE_GRID_MAX`: about
    :data:`PRUNE_CELL_CASES` cases per cell while the cells are coarse, at most ``3 * 32**2``
    cells. The grid changes the speed of the pruned path, never its result.

    Parameters
    ----------
    K : int
        Number of failure cases.

    Returns
    -------
    int

    Examples
    --------
    >>> default_grid(2), default_grid(20_000), default_grid(10**6)
    (2, 17, 32)
    """
    K = _check_count(K, "K")
    return int(min(PRUNE_GRID_MAX, max(2, math.isqrt(K // PRUNE_CELL_CASES))))


def _check_count(n, name):
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise ValueError(f"{name} must be a positive integer, got {n!r}")
    return int(n)


@dataclass(frozen=True, eq=False)
class _Cells:
    """The candidates grouped into cells of the cube map of lines (see the module notes).

    Members of cell ``c`` are ``order[starts[c]:starts[c + 1]]``; ``V`` holds the unit
    vectors in that order, each with the sense that makes its largest component positive.
    """

    order: np.ndarray  # (K,) candidates sorted by cell
    starts: np.ndarray  # (M + 1,)
    cell: np.ndarray  # (K,) cell of each candidate
    V: np.ndarray  # (K, 3) sorted, sign-aligned unit vectors
    C: np.ndarray  # (M, 3) unit centres
    rho: np.ndarray  # (M,) angular radii, widened
    n: np.ndarray  # (M,) member counts (float)
    L: np.ndarray  # (M,) sum of log(v_g . c) over the members
    m: np.ndarray  # (M, 3) mean of v_g / (v_g . c) over the members

    @property
    def M(self):
        return self.C.shape[0]


def _pruning_cells(U, grid):
    """Group the unit rows ``U`` (K, 3) into the cells of a ``grid x grid`` cube map of lines."""
    K = U.shape[0]
    r = np.arange(K)
    face = np.argmax(np.abs(U), axis=1)
    V = U * np.where(U[r, face] < 0.0, -1.0, 1.0)[:, None]
    lead = V[r, face]
    key = face * grid * grid
    for axis, scale in ((1, grid), (2, 1)):
        # gnomonic coordinate (in [-1, 1]), in grid steps across the range of the face's members
        x = V[r, (face + axis) % 3] / lead
        low, span = np.zeros(3), np.ones(3)
        for f in range(3):
            on = x[face == f]
            if on.size and on.max() > on.min():
                low[f], span[f] = on.min(), on.max() - on.min()
        i = np.clip(((x - low[face]) / span[face] * grid).astype(np.int64), 0, grid - 1)
        key = key + i * scale
    order = np.argsort(key, kind="stable")
    sorted_key = key[order]
    starts = np.concatenate([[0], np.flatnonzero(np.diff(sorted_key)) + 1, [K]])
    first = starts[:-1]
    counts = np.diff(starts)
    member_cell = np.repeat(np.arange(first.size), counts)
    cell = np.empty(K, dtype=np.int64)
    cell[order] = member_cell
    V = V[order]
    C = np.add.reduceat(V, first, axis=0)
    C /= np.linalg.norm(C, axis=1, keepdims=True)
    Cm = C[member_cell]
    chord = np.linalg.norm(V - Cm, axis=1)
    angle = 2.0 * np.arcsin(np.minimum(chord / 2.0, 1.0))
    rho = np.maximum.reduceat(angle, first) * (1.0 + 1e-9) + ANGLE_SLACK
    dots = np.einsum("ij,ij->i", V, Cm)  # >= 1/3: a cell spans at most 1 x 1 of its face
    L = np.add.reduceat(np.log(dots), first)
    m = np.add.reduceat(V / dots[:, None], first, axis=0) / counts[:, None]
    return _Cells(order, starts, cell, V, C, rho, counts.astype(float), L, m)


def _cell_bounds(cells, block_entries):
    r"""Upper bounds ``F_A >= sum_g log|u_g . s|`` for every ``s`` in each cell's cap.

    Pairs of cells whose caps cannot hold a perpendicular pair of lines use Jensen's bound of
    the case cell and the tangent plane of the candidate cap; the others the angular bound.
    """
    C, rho, n, L, m = cells.C, cells.rho, cells.n, cells.L, cells.m
    M = cells.M
    m_norm = np.linalg.norm(m, axis=1)
    out = np.empty(M)
    block = max(1, block_entries // M)
    right = np.pi / 2 - ANGLE_SLACK
    for a0 in range(0, M, block):
        cA = C[a0 : a0 + block]
        rA = rho[a0 : a0 + block, None]
        phi = np.arccos(np.minimum(np.abs(_dots(cA, C)), 1.0)) - ANGLE_SLACK  # line angles
        far = phi + rA + rho < right
        crude = n * np.log(
            np.minimum(1.0, np.cos(np.clip(phi - rA - rho, 0.0, None)) + DOT_ROUNDING)
        )
        mc = _dots(cA, m)  # nonzero on far pairs: m_B lies in the cone over cap B
        mc_far = np.where(far, mc, 1.0)
        log_mc = np.log(np.abs(mc_far))
        at_centre = np.where(far, L + n * log_mc, 0.0).sum(axis=1)
        grad = np.einsum("ij,jk->ik", np.where(far, n / mc_far, 0.0), m)  # (a, 3)
        grad -= np.sum(grad * cA, axis=1, keepdims=True) * cA
        tangent = at_centre + np.linalg.norm(grad, axis=1) * np.tan(rA[:, 0])
        psi = np.arccos(np.minimum(np.abs(mc_far) / m_norm, 1.0)) - ANGLE_SLACK
        pairwise = np.where(
            far, L + n * (np.log(m_norm) + np.log(np.cos(np.clip(psi - rA, 0.0, None)))), 0.0
        ).sum(axis=1)
        out[a0 : a0 + block] = np.minimum(tangent, pairwise) + np.where(far, 0.0, crude).sum(axis=1)
    return out


def _dots(A, Bm):
    """``A @ Bm.T`` for rows of 3-vectors, without the BLAS (see :func:`_weights._cosines`)."""
    return np.einsum("ij,kj->ik", A, Bm)


def _candidate_bounds(s, cells, threshold, max_terms):
    r"""Upper bounds ``>= sum_g log|u_g . s_k|`` for the candidate rows ``s`` (m, 3).

    A cell whose cap the plane ``s_k^perp`` misses gives Jensen's bound
    ``L_B + n_B log|m_B . s_k|``; a cell it cuts first the angular bound ``n_B log(|c_B . s_k|
    + chord_B)``, then, for a candidate whose bound is still at least ``threshold`` and whose
    cut cells hold at most ``max_terms`` members, every member's ``log(|u_g . s_k| +
    DOT_ROUNDING)``. Returns the bounds and the number of single terms evaluated.
    """
    C, n, L, m = cells.C, cells.n, cells.L, cells.m
    sin_rho = np.sin(cells.rho) + ANGLE_SLACK
    chord = 2.0 * np.sin(cells.rho / 2.0) + DOT_ROUNDING
    counts = np.diff(cells.starts)
    L_all = float(L.sum())
    out = np.empty(s.shape[0])
    terms = 0
    rows_per = max(1, _BOUND_ENTRIES // cells.M)
    for r0 in range(0, s.shape[0], rows_per):
        sc = s[r0 : r0 + rows_per]
        cs = np.abs(_dots(sc, C))
        near = cs <= sin_rho
        lm = np.abs(_dots(sc, m))
        lm[near] = 1.0
        np.log(lm, out=lm)
        # Jensen's bound of the cells the plane misses
        bound = L_all - np.einsum("ij,j->i", near.astype(float), L) + np.einsum("ij,j->i", lm, n)
        rows, cols = np.nonzero(near)
        if rows.size:
            angular = n[cols] * np.log(np.minimum(1.0, cs[rows, cols] + chord[cols]))
            bound += np.bincount(rows, weights=angular, minlength=sc.shape[0])
            load = np.bincount(rows, weights=counts[cols], minlength=sc.shape[0])
            refine = (bound >= threshold) & (load <= max_terms)
            pick = refine[rows]
            rows, cols = rows[pick], cols[pick]
        if rows.size:
            # the cut cells' members of the candidates still above the threshold
            cnt = counts[cols]
            exact_near = np.zeros(sc.shape[0])
            ends = np.cumsum(cnt)
            # expand at most _BOUND_ENTRIES members (or one pair's) at once
            cut = np.searchsorted(ends, np.arange(_BOUND_ENTRIES, ends[-1], _BOUND_ENTRIES))
            for p0, p1 in zip(np.r_[0, cut], np.r_[cut, rows.size], strict=True):
                if p1 <= p0:
                    continue
                c_ = cnt[p0:p1]
                rep = np.repeat(rows[p0:p1], c_)
                offset = np.repeat(cells.starts[cols[p0:p1]] - (np.cumsum(c_) - c_), c_)
                members = np.arange(rep.size) + offset
                cos = np.abs(np.einsum("ij,ij->i", sc[rep], cells.V[members]))
                exact_near += np.bincount(
                    rep, weights=np.log(np.minimum(1.0, cos + DOT_ROUNDING)), minlength=sc.shape[0]
                )
                terms += rep.size
            angular_rows = np.bincount(
                rows,
                weights=n[cols] * np.log(np.minimum(1.0, cs[rows, cols] + chord[cols])),
                minlength=sc.shape[0],
            )
            has = np.bincount(rows, minlength=sc.shape[0]) > 0
            bound[has] = np.minimum(bound[has], bound[has] - angular_rows[has] + exact_near[has])
        out[r0 : r0 + rows_per] = bound
    return out, terms


#: Entries of the bound computations held at once (cell pairs, candidate-cell pairs, members).
_BOUND_ENTRIES = 1 << 18

#: Candidates bounded together on the pruned path (the members of whole cells, best first).
_CELL_BATCH = 256

#: Cells whose most central candidate is evaluated first, for a first lower bound.
_FIRST_CELLS = 4

#: What a (candidate, cell) term of a bound costs in terms of one ratio of the exact kernel
#: (measured: about 25 ns against 1.2 ns; the bounds make more numpy temporaries per term): a
#: candidate gets a bound of its own only when ``M * _BOUND_COST <= K``. Speed only.
_BOUND_COST = 20

#: The same for a member of a cut cell summed into a candidate's bound (gathers and scatters:
#: about 80 ns): done only for candidates whose cut cells hold at most ``K / _NEAR_COST``
#: members. Speed only.
_NEAR_COST = 64


def _pruned_log_weights(S, UT, base, step, grid):
    """The pruned path on checked inputs (see :func:`pruned_log_weights`)."""
    K = S.shape[1]
    margin = PRUNE_MARGIN + math.log(K)
    line = _line_log_weights(S, UT, base, step)
    if line is not None:
        log_w, exact, stats = line
        stats.update(method="pruned", K=K, grid=grid, cells=0, cells_visited=0, margin=margin)
        return log_w, exact, _count_work(stats, exact)
    U = np.ascontiguousarray(S.T)
    cells = _pruning_cells(U, grid)
    M = cells.M
    cell_ub = _cell_bounds(cells, _BOUND_ENTRIES) + base
    log_w = cell_ub[cells.cell]  # an upper bound of every log w_k, tightened below
    exact = np.zeros(K, dtype=bool)
    stats = _new_stats()
    best = -np.inf

    def evaluate(ks, stop=None):
        nonlocal best
        ks = np.asarray(ks, dtype=np.int64)
        _evaluate_columns(S, UT, base, step, log_w, exact, ks, stats, stop)
        done = ks[exact[ks]]
        if done.size:
            best = max(best, float(log_w[done].max()))

    by_cell = np.argsort(-cell_ub, kind="stable")
    # a first lower bound: the most central candidate of the best-bounded cells
    first = by_cell[:_FIRST_CELLS]
    for c in first:
        k = cells.order[
            cells.starts[c]
            + int(np.argmax(cells.V[cells.starts[c] : cells.starts[c + 1]] @ cells.C[c]))
        ]
        if not exact[k]:
            evaluate([k])
    visited = 0
    bound_each = M * _BOUND_COST <= K  # else a bound of its own costs more than exactness
    pos = 0
    while pos < M:
        if cell_ub[by_cell[pos]] < best - margin:
            break
        # a batch of cells, best bound first, of about _CELL_BATCH members
        stop = pos
        members = 0
        while stop < M and members < _CELL_BATCH and cell_ub[by_cell[stop]] >= best - margin:
            members += cells.starts[by_cell[stop] + 1] - cells.starts[by_cell[stop]]
            stop += 1
        batch = by_cell[pos:stop]
        visited += batch.size
        pos = stop
        cand = np.concatenate([cells.order[cells.starts[c] : cells.starts[c + 1]] for c in batch])
        cand = cand[~exact[cand]]
        if not cand.size:
            continue
        if bound_each:
            ub, terms = _candidate_bounds(U[cand], cells, best - margin - base, K // _NEAR_COST)
            stats["bounded"] += cand.size
            stats["bound_terms"] += terms
            log_w[cand] = np.minimum(log_w[cand], ub + base)
        # best bound first, ``step`` candidates at a time, while the bounds reach the margin;
        # a sum found below the margin before its end is left there (an upper bound)
        cand = cand[np.argsort(-log_w[cand], kind="stable")]
        for p0 in range(0, cand.size, step):
            picks = cand[p0 : p0 + step]
            picks = picks[log_w[picks] >= best - margin]
            if not picks.size:
                break
            evaluate(picks, best - margin)
    # the tie rule's margin (tied_with_best) is far below PRUNE_MARGIN for any log w short of
    # 4e10 in size; should it not be, the candidates within it are evaluated too
    if np.isfinite(best):
        tie = TOL * max(1.0, abs(best))
        if tie >= margin:
            late = np.flatnonzero(~exact & (log_w >= best - tie))
            _evaluate_columns(S, UT, base, step, log_w, exact, late, stats)
    stats.update(method="pruned", K=K, grid=grid, cells=M, cells_visited=visited, margin=margin)
    return log_w, exact, _count_work(stats, exact)


def _line_log_weights(S, UT, base, step):
    r"""The pruned path on cases whose rows lie on one line: every weight tied, in ``O(K)``.

    With every unit row within the angle ``theta`` of the line of ``s_0`` (``sin theta`` the
    largest ``|u_g x s_0|``, widened by :data:`DOT_ROUNDING`), every pair of rows meets at
    most ``2 theta`` apart, so every term of every candidate's sum lies in ``[log(cos 2 theta
    - DOT_ROUNDING), _TERM_CEILING]`` and every log weight, as the kernel computes it, in an
    interval ``[lo, hi]`` (the kernel's rounding included, :func:`_weights._partial_slack`).
    When that interval is narrower than half the tie tolerance of the tie rule
    (:func:`~ftjam.checks.tied_with_best`: ``TOL max(1, |log w|)``), every weight is tied
    with the largest, which no bound can prune: the set is solved directly. Candidate 0 (the
    tie rule's pick) is evaluated exactly and every other candidate holds ``hi``, an upper
    bound of its log weight; :func:`_combine.combine` then weighs every column of ``S_w`` alike.
    Returns ``None`` when the rows are not on one line within that precision, else
    ``(log_w, exact, stats)`` with ``stats["line"]`` true and ``stats["line_width"]``, the
    width ``hi - lo``.
    """
    K = S.shape[1]
    c = S[:, 0]
    sines = np.linalg.norm(np.cross(S.T, c), axis=1)
    sin_max = float(sines.max()) + DOT_ROUNDING
    if sin_max >= math.sqrt(0.5):
        return None
    low_cos = math.cos(2.0 * (math.asin(sin_max) + ANGLE_SLACK)) - DOT_ROUNDING
    term_low = math.log(low_cos) - _TERM_CEILING
    slack = float(_partial_slack(K * abs(term_low), K))
    lo = base + K * term_low - slack
    hi = base + K * _TERM_CEILING + slack
    rounding = 4.0 * np.finfo(float).eps * max(abs(lo), abs(hi))  # the addition of base
    lo, hi = lo - rounding, hi + rounding
    nearest = 0.0 if lo <= 0.0 <= hi else min(abs(lo), abs(hi))
    if not hi - lo <= 0.5 * TOL * max(1.0, nearest):
        return None
    log_w = np.full(K, hi)
    exact = np.zeros(K, dtype=bool)
    stats = _new_stats()
    _evaluate_columns(S, UT, base, step, log_w, exact, np.array([0]), stats)
    stats.update(line=True, line_width=float(hi - lo))
    return log_w, exact, stats


def _new_stats():
    """The counters of the pruned path (see :func:`pruned_log_weights`)."""
    return {"bounded": 0, "bound_terms": 0, "chunks": 0, "stopped": 0, "stopped_terms": 0}


def _evaluate_columns(S, UT, base, step, log_w, exact, ks, stats, stop=None):
    """Evaluate exactly the log weights of the candidates ``ks``, ``step`` columns at a time.

    Through the kernel of :func:`log_weights` (:func:`_log_weight_columns`): each value is a
    row of the same computation, the same three-term dot products and the same order of the
    products and sums, whichever columns share its batch. With ``stop``, a candidate whose
    partial sum falls below ``stop`` is left with that upper bound (``log_w`` lowered to it,
    not exact). Writes ``log_w`` and ``exact`` in place and counts the batches and terms in
    ``stats`` (candidates already exact are skipped).
    """
    K = S.shape[1]
    ks = np.asarray(ks, dtype=np.int64)
    ks = ks[~exact[ks]]
    for p0 in range(0, ks.size, step):
        picks = ks[p0 : p0 + step]
        cols = np.ascontiguousarray(S[:, picks].T)
        if stop is None:
            log_w[picks] = _log_weight_columns(cols, UT, base)
            exact[picks] = True
            terms = picks.size * K
        else:
            value, done, terms = _log_weight_columns(cols, UT, base, stop)
            log_w[picks] = np.where(done, value, np.minimum(log_w[picks], value))
            exact[picks] = done
            # the partial sums of the candidates left are work for their bounds
            left = terms - int(done.sum()) * K
            stats["bound_terms"] += left
            stats["stopped_terms"] += left
            stats["stopped"] += int(np.count_nonzero(~done))
        stats["chunks"] += 1


def _count_work(stats, exact):
    """``stats`` with the counts of the pruning (kept, pruned, terms) brought up to date."""
    K = exact.size
    n_exact = int(exact.sum())
    stats.update(
        kept=n_exact,
        pruned=K - n_exact,
        exact_terms=n_exact * K,
        terms=n_exact * K + stats["bound_terms"],
    )
    return stats


def _fragile_weights(S, UT, base, step, log_w, exact, fragile, tol, stats, cells=None):
    """The exact weights the robust realignment's order needs, on the pruned path.

    The order of :func:`_combine._fragile_order` needs the exact weights of the fragile
    candidates. Two of them whose log weights differ by more than ``2 tol`` (and the rounding
    of ``top - tol``) come in the order of their weights whatever lies between them: only a
    fragile candidate within that of another (*near-tied*) may share a group of weights within
    ``tol`` with it, and that group is set by the run of weights, each within ``tol`` of the
    next, that holds it: at most ``K`` weights, so within ``span = K (tol + rounding)`` above
    its lowest member, and a candidate below a near-tied fragile weight comes after it in the
    scan of :func:`_combine._weight_order` and cannot change its group. So besides the fragile
    candidates, only a candidate whose weight may lie in ``[f, f + span]`` for a near-tied
    fragile weight ``f`` is needed: one whose upper bound reaches ``f`` and whose lower bound
    (:func:`_lower_bounds`: the angular bound of each cell the plane ``s^perp`` misses) does
    not exceed ``f + span``. Each is evaluated and left as soon as its partial sum falls below
    the smallest such ``f`` (:func:`_log_weight_columns` with ``stop``). Writes ``log_w``,
    ``exact`` and ``stats``; returns the number of candidates evaluated for the order besides
    the fragile ones.
    """
    K = S.shape[1]
    _evaluate_columns(S, UT, base, step, log_w, exact, np.flatnonzero(fragile), stats)
    tied = _near_tied(log_w[fragile], tol)
    reach = np.zeros(0, dtype=np.int64)
    if tied.size:
        span = K * (tol + 4.0 * np.finfo(float).eps * max(1.0, float(np.abs(tied).max())))
        reach = np.flatnonzero(~exact & (log_w >= tied[0]))
        if reach.size:
            cells = (
                _pruning_cells(np.ascontiguousarray(S.T), default_grid(K))
                if cells is None
                else cells
            )
            low = _lower_bounds(np.ascontiguousarray(S[:, reach].T), cells) + base
            low -= _partial_slack(low, K) + K * DOT_ROUNDING
            # the smallest near-tied weight at or above low - span must not exceed the bound
            at = np.searchsorted(tied, low - span, side="left")
            inside = at < tied.size
            inside[inside] = tied[at[inside]] <= log_w[reach[inside]]
            reach = reach[inside]
            reach = reach[np.argsort(-log_w[reach], kind="stable")]
            _evaluate_columns(S, UT, base, step, log_w, exact, reach, stats, float(tied[0]))
    stats["order_candidates"] = int(reach.size)
    _count_work(stats, exact)
    return int(reach.size)


def _near_tied(lw, tol):
    """The finite log weights of ``lw`` within ``2 tol`` (and rounding) of another, sorted."""
    lw = np.sort(lw[np.isfinite(lw)])
    if lw.size < 2:
        return lw[:0]
    rounding = 8.0 * np.finfo(float).eps * np.maximum(1.0, np.abs(lw[1:]))
    close = lw[1:] - lw[:-1] <= 2.0 * tol + rounding
    keep = np.zeros(lw.size, dtype=bool)
    keep[1:] |= close
    keep[:-1] |= close
    return lw[keep]


def _lower_bounds(s, cells):
    r"""Lower bounds ``<= sum_g log|u_g . s_k|`` for the candidate rows ``s`` (m, 3).

    A cell whose cap (centre ``c_B``, radius ``rho_B``) the plane ``s_k^perp`` misses holds
    only lines at angle at most ``beta + rho_B`` from ``s_k`` (``cos beta = |c_B . s_k|``), so
    each of its terms is at least ``log(cos(beta + rho_B) - DOT_ROUNDING)``; a cell the plane
    cuts may hold a zero ratio and gives ``-inf``.
    """
    C, n = cells.C, cells.n
    sin_rho = np.sin(cells.rho) + ANGLE_SLACK
    cos_rho = np.cos(cells.rho + ANGLE_SLACK)
    out = np.empty(s.shape[0])
    rows_per = max(1, _BOUND_ENTRIES // cells.M)
    with np.errstate(divide="ignore", invalid="ignore"):
        for r0 in range(0, s.shape[0], rows_per):
            cs = np.minimum(np.abs(_dots(s[r0 : r0 + rows_per], C)), 1.0)
            low = cs * cos_rho - np.sqrt(1.0 - cs * cs) * sin_rho - DOT_ROUNDING
            terms = np.where((cs > sin_rho) & (low > 0.0), np.log(np.maximum(low, 1e-300)), -np.inf)
            out[r0 : r0 + rows_per] = np.where(np.isfinite(terms), terms * n, -np.inf).sum(axis=1)
    return out


def pruned_log_weights(B, d, chunk_entries=CHUNK_ENTRIES, grid=None):
    r"""Log weights of eq. (16) where they matter, upper bounds elsewhere: the pruned path.

    .. math::

        \log {}^{i}w_k = \sum_{g} \log f_{g,k} \;\le\; \text{bound}_k ,\qquad
        \text{candidate } k \text{ dropped when } \text{bound}_k <
        \max_{k'} \log w_{k'} - \mathtt{PRUNE\_MARGIN} - \log K

    Every candidate gets an upper bound from its pruning cell, the candidates of the cells
    that are not dropped a bound of their own, and those not dropped then the exact value,
    best bound first, by the kernel of :func:`log_weights`. See the module
    notes ("Pruning") for the bounds and why the result of :func:`combine` is exact.

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10), one per case.
    d : array_like, shape (K,)
        The positive ``d_g = |N^T c_j|`` of the cases (the denominators of eq. 12).
    chunk_entries : int, optional
        Entries of ``G`` evaluated at once (``chunk_entries // K`` candidates per batch).
    grid : int, optional
        Divisions per cube face of the pruning cells, 2 to :data:`PRUNE_GRID_MAX`
        (:func:`default_grid` if omitted). Changes the speed and the bounds, not the exact
        values.

    Returns
    -------
    log_w : numpy.ndarray, shape (K,)
        ``log w_k`` where ``exact[k]``, else an upper bound of it, below the largest
        ``log w`` by more than ``PRUNE_MARGIN + log K``.
    exact : numpy.ndarray of bool, shape (K,)
        The candidates evaluated exactly (always including every one within the margin of
        the largest).
    stats : dict
        ``method`` (``"pruned"``), ``K``, ``grid``, ``cells`` (non-empty cells),
        ``cells_visited``, ``margin``, ``kept`` (candidates evaluated exactly), ``pruned``
        (the others), ``bounded`` (candidates given a bound of their own), ``stopped``
        (candidates whose partial sum fell below the margin before its end), ``exact_terms``
        (ratios ``f_{g,k}`` evaluated exactly, ``kept * K``), ``bound_terms`` (ratios
        evaluated for the bounds, the ``stopped_terms`` of the partial sums included) and
        ``terms`` (their sum; the full path evaluates ``K**2``), and for cases on one line
        (module notes) ``line`` (true) and ``line_width``; :func:`combine` adds
        ``kept_by_pruning`` and, after a fragile realignment, ``order_candidates``.

    Examples
    --------
    Two clusters of directions (as for a branch with two active joints), four columns of
    ``G`` at a time:

    >>> from ftjam.combination import log_weights
    >>> rng = np.random.default_rng(0)
    >>> B = np.repeat([[1.0, 0.2, 0.1], [0.1, 1.0, 0.3]], 1500, axis=0)
    >>> B += 0.05 * rng.normal(size=(3000, 3))
    >>> lw, exact, stats = pruned_log_weights(B, np.ones(3000), chunk_entries=4 * 3000)
    >>> full = log_weights(B, np.ones(3000), chunk_entries=4 * 3000)
    >>> same = np.allclose(lw[exact], full[exact], rtol=1e-12, atol=0)  # to the rounding
    >>> bool(same), bool(np.all(lw >= full - 1e-9))
    (True, True)
    >>> int(np.argmax(lw)) == int(np.argmax(full)), stats["kept"] < 100, stats["pruned"] > 2900
    (True, True, True)
    """
    B, d = check_cases(B, d)
    K = B.shape[0]
    grid = _check_grid(grid, K)
    UT, base = _kernel_inputs(B, d)
    return _pruned_log_weights(axis_set(B), UT, base, _chunk_columns(K, chunk_entries), grid)


def _check_grid(grid, K):
    if grid is None:
        return default_grid(K)
    if isinstance(grid, bool) or not isinstance(grid, int | np.integer):
        raise ValueError(f"grid must be an integer from 2 to {PRUNE_GRID_MAX}, got {grid!r}")
    if not 2 <= grid <= PRUNE_GRID_MAX:
        raise ValueError(f"grid must be an integer from 2 to {PRUNE_GRID_MAX}, got {grid!r}")
    return int(grid)
