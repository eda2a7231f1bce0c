"""Shared cases and checks of the tests of ftjam.combination (tests/test_combination_*.py)."""

import warnings

import numpy as np
import pytest
from hypothesis import strategies as st

import ftjam
import ftjam.combination
from conftest import (
    cancelling_cases,
    example_mirror_cases,
    failure_cases,
    tie_prone_cases,
)
from ftjam.combination import (
    CHUNK_ENTRIES,
    PRUNE_GRID_MAX,
    PRUNE_MARGIN,
)
from ftjam.methods import max_min_method


def seeded_cases(seed, K=None):
    """Random (B, d) from a seed, for the tests that are not properties."""
    rng = np.random.default_rng(seed)
    K = int(rng.integers(2, 40)) if K is None else K
    B = rng.normal(size=(K, 3)) * rng.uniform(0.2, 2.0, size=(K, 1))
    d = rng.uniform(0.2, 2.0, size=K)
    return B, d, rng


def _same_axis(u, v, atol=1e-9):
    return np.allclose(u, v, atol=atol) or np.allclose(u, -v, atol=atol)


@st.composite
def cases_with_permutation(draw):
    B, d = draw(failure_cases())
    perm = np.array(draw(st.permutations(range(len(d)))))
    flips = np.array(draw(st.lists(st.sampled_from([-1.0, 1.0]), min_size=len(d), max_size=len(d))))
    return B, d, perm, flips[:, None]


def _shown(x, decimals=6):
    """What a printed result shows: rounded, with -0.0 as 0.0."""
    return (np.round(np.asarray(x, dtype=float), decimals) + 0.0).tolist()


#: Sets where the sense choice is a tie or fragile: exact ties (mirror images, equal scores,
#: orthogonal and antiparallel candidates, all-zero weights), sets where the paper's senses
#: cancel, and pairs of poses of the example about its mirror plane.
TIE_PRONE_SETS = st.one_of(tie_prone_cases(), cancelling_cases(), example_mirror_cases())


def _combine_and_record(B, d, **options):
    """``combine(B, d)`` and whether it raised a UserWarning."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        r = ftjam.combine(B, d, **options)
    return r, any(issubclass(w.category, UserWarning) for w in caught)


def _assert_guarantee(B, d, r, warned):
    """The guarantee of :mod:`ftjam.combination` for one result.

    If the max-min axis restores every case (every ratio above zero), so does ``s_opt``;
    otherwise the result says so: ``restores_all`` is false and a UserWarning was raised
    unless the search proved that no axis restores every case.
    """
    assert r.restores_all == bool(np.all(r.f_opt > 0))
    np.testing.assert_allclose(r.f_opt, ftjam.optimal_ratios(B, d, r.s_opt))
    if not r.restores_all:
        mm = max_min_method(B, d)
        assert not mm.min_f > 0, (
            f"s_opt restores {int(np.count_nonzero(r.f_opt))} of {r.K} cases while the max-min "
            f"axis {mm.axis} restores all of them (worst ratio {mm.min_f:.3g})"
        )
        assert warned or "proves" in r.reasons[-1]


def _paper_senses(S, log_w, weights, senses, fragile, order, tol, forced=None):
    """A realignment that keeps the paper's senses (to take the robust realignment away)."""
    senses = senses.copy()
    for k, sense in (forced or {}).items():
        senses[k] = sense
    return senses, []


def assert_same_combination(full, pruned):
    """The pruned path's result is the full path's, as the module notes claim."""
    assert full.method == "full" and pruned.method == "pruned"
    K, exact = full.K, pruned.log_w_exact
    if pruned.pruning.get("line"):
        _assert_same_line_log_weights(full, pruned)
    else:
        _assert_same_log_weights(full, pruned)
    # the same SVD decisions, senses and flags
    np.testing.assert_allclose(pruned.u1, full.u1, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(pruned.tied, full.tied)
    np.testing.assert_array_equal(pruned.S_aligned, full.S_aligned)
    assert pruned.degenerate == full.degenerate and pruned.reasons == full.reasons
    # the paper's realignment, its fragility, the robust realignment and the guarantee
    np.testing.assert_array_equal(pruned.paper_S_aligned, full.paper_S_aligned)
    np.testing.assert_allclose(pruned.paper_s_opt, full.paper_s_opt, rtol=0, atol=1e-12)
    assert (pruned.fragile, pruned.ambiguous) == (full.fragile, full.ambiguous)
    assert (pruned.fallback, pruned.restores_all) == (full.fallback, full.restores_all)
    assert pruned.tie == full.tie and len(pruned.alternatives) == len(full.alternatives)
    np.testing.assert_allclose(pruned.alternatives, full.alternatives, rtol=0, atol=1e-12)
    # eqs. (18)-(20)
    np.testing.assert_allclose(pruned.s_opt, full.s_opt, rtol=0, atol=1e-12)
    np.testing.assert_allclose(pruned.f_opt, full.f_opt, rtol=1e-12, atol=0)
    if np.isfinite(full.log_w_opt):
        # on one line the weighted sum weighs every axis 1, the full path within rounding of
        # it: s_opt agrees to its last bits, and log w_opt = sum log f_opt (which can round to
        # nearly 0) to the f_opt's 1e-12 over the K cases
        close = 1e-12 * K if pruned.pruning.get("line") else 0.0
        assert pruned.log_w_opt == pytest.approx(full.log_w_opt, rel=1e-12, abs=close)
    else:
        assert pruned.log_w_opt == full.log_w_opt
    np.testing.assert_allclose(pruned.paper_f_opt, full.paper_f_opt, rtol=1e-12, atol=0)
    stats = pruned.pruning
    assert stats["kept"] == exact.sum() and stats["pruned"] == K - exact.sum()
    assert stats["kept_by_pruning"] <= stats["kept"]
    if not full.fragile:  # only a fragile realignment asks for more exact weights
        assert stats["kept_by_pruning"] == stats["kept"]
    assert stats["exact_terms"] == stats["kept"] * K
    assert stats["terms"] == stats["exact_terms"] + stats["bound_terms"]


chunkings = st.sampled_from([None, 1, 4, 7])  # columns of G at once (None: the default)


def _assert_same_log_weights(full, pruned):
    """The pruning's log weights and ``S_w`` are the full path's (the module notes' claim)."""
    K = full.K
    exact = pruned.log_w_exact
    # the same largest log w and index; every exact log w the full path's, to the rounding of
    # the dot products (BLAS rounds a column differently in batches of other sizes)
    assert pruned.log_w.max() == pytest.approx(full.log_w.max(), rel=1e-12, abs=1e-14)
    assert pruned.best_single == full.best_single
    np.testing.assert_allclose(pruned.log_w[exact], full.log_w[exact], rtol=1e-12, atol=1e-14)
    # the others are upper bounds, far enough below the largest to be dropped
    rounding = 1e-9 * np.maximum(1.0, np.abs(full.log_w[~exact]))
    assert np.all(pruned.log_w[~exact] >= full.log_w[~exact] - rounding)
    assert np.all(pruned.log_w[~exact] < full.log_w.max() - PRUNE_MARGIN - np.log(K))
    # S_w: the pruning's columns as on the full path, the others (dropped by the pruning; some
    # evaluated later for a fragile realignment) 0 where the full path has below e^-40 / K
    kept = pruned.S_w.any(axis=0)
    np.testing.assert_allclose(pruned.S_w[:, kept], full.S_w[:, kept], rtol=1e-12, atol=1e-14)
    assert np.all(np.abs(full.S_w[:, ~kept]) < np.exp(-PRUNE_MARGIN) / K)
    assert kept.sum() <= pruned.pruning["kept_by_pruning"]
    np.testing.assert_allclose(pruned.singular_values, full.singular_values, rtol=1e-12, atol=1e-15)


def _assert_same_line_log_weights(full, pruned):
    """On one line (every weight tied): the tie, the bounds and ``S_w`` of the module notes."""
    width = pruned.pruning["line_width"]
    exact = pruned.log_w_exact
    assert exact[0] and exact.sum() == pruned.pruning["kept_by_pruning"] == 1
    # every log w of the full path within the width of the exact one, below the bounds held
    assert np.all(np.abs(full.log_w - pruned.log_w[0]) <= width)
    assert np.all(pruned.log_w >= full.log_w)
    top = full.log_w.max()
    assert np.all(full.log_w >= top - 0.5 * ftjam.TOL * max(1.0, abs(top)))
    assert pruned.best_single == full.best_single == 0
    # S_w: every column weighs 1, as every column of the full path does within the width
    np.testing.assert_array_equal(pruned.S_w, pruned.S)
    np.testing.assert_allclose(full.S_w, full.S, rtol=width + 1e-15, atol=0)
    # (the two smaller singular values of a line are rounding, a few ulps of the largest)
    sv, sv_full = pruned.singular_values, full.singular_values
    np.testing.assert_allclose(sv, sv_full, rtol=width + 1e-12, atol=1e-14 * sv_full[0])


def _both(B, d, weighted, grid, chunk):
    kw = {"weighted": weighted}
    kw["chunk_entries"] = CHUNK_ENTRIES if chunk is None else chunk * len(d)
    full = ftjam.combine(B, d, method="full", **kw)
    return full, ftjam.combine(B, d, method="pruned", grid=grid, **kw)


grids = st.sampled_from([None, 2, 3, 8, PRUNE_GRID_MAX])


def _around_x(n, spread=0.3):
    """``4 n`` rows about the x axis, symmetric in y and z: ``u1`` is exactly ``e_x``."""
    t = np.linspace(0.1, 1.0, n)[:, None]
    half = np.hstack([np.ones((n, 1)), spread * t, spread * t**2])
    return np.vstack([half * s for s in ([1, 1, 1], [1, -1, 1], [1, 1, -1], [1, -1, -1])])
