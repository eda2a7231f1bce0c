import tracemalloc
import warnings
from unittest import mock

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

import ftjam
import ftjam.combination
from conftest import (
    arrays,
    cancelling_cases,
    clustered_cases,
    example_mirror_cases,
    failure_cases,
    fewer_examples,
    perturbed,
    prune_tie_cases,
    random_unit,
    tie_prone_cases,
    unit_vectors,
)
from ftjam.checks import TOL, canonical_sign
from ftjam.combination import (
    CHUNK_ENTRIES,
    PRUNE_FROM_K,
    PRUNE_GRID_MAX,
    PRUNE_MARGIN,
    _fragile_order,
    _weight_order,
    default_grid,
    pruned_log_weights,
)
from ftjam.methods import max_min_method
from ftjam.study import failure_cases as study_cases
from ftjam.study import sample_poses


def seeded_cases(seed, K=None):
    """Random (B, d) from a seed, for the tests that are not properties."""
    rng = np.random.default_rng(seed)
    K = int(rng.integers(2, 40)) if K is None else K
    B = rng.normal(size=(K, 3)) * rng.uniform(0.2, 2.0, size=(K, 1))
    d = rng.uniform(0.2, 2.0, size=K)
    return B, d, rng


def _same_axis(u, v, atol=1e-9):
    return np.allclose(u, v, atol=atol) or np.allclose(u, -v, atol=atol)


def test_paper_example_is_degenerate_and_keeps_the_given_senses():
    # rows built from the printed null vectors and p_r of Section 4 (values of the paper)
    p = [0.300, 0.0, 0.416]
    N1 = [0, 0.044, 0, -0.973, 0, 0.225]
    N3 = [0.001, 0, 0.196, 0, -0.981, 0]
    B = np.array([ftjam.backup_row(N1, p), ftjam.backup_row(N3, p)])
    r = ftjam.combine(B, [1.0, 1.0])
    assert r.degenerate
    assert np.all(r.log_w == -np.inf)
    np.testing.assert_array_equal(r.S_w, 0.0)
    np.testing.assert_array_equal(r.u1, 0.0)
    np.testing.assert_array_equal(r.S_aligned, r.S)
    expected = (r.S[:, 0] + r.S[:, 1]) / np.linalg.norm(r.S[:, 0] + r.S[:, 1])
    np.testing.assert_allclose(r.s_opt, expected)
    # the mirror image gives the same ratios
    mirror = (r.S[:, 0] - r.S[:, 1]) / np.linalg.norm(r.S[:, 0] - r.S[:, 1])
    np.testing.assert_allclose(ftjam.optimal_ratios(B, [1.0, 1.0], mirror), r.f_opt)


def test_rounding_noise_does_not_pick_a_sense():
    """An orthogonal pair perturbed at rounding level gives exactly zero weights."""
    B = np.array([[0.0, -0.428, 0.0], [0.409, 1e-17, -0.098]])
    r = ftjam.combine(B, [0.33, 0.24])
    assert r.degenerate and np.all(r.log_w == -np.inf)
    r2 = ftjam.combine(B * [[1.0], [1.0 + 1e-15]], [0.33, 0.24])
    np.testing.assert_allclose(r.s_opt, r2.s_opt, atol=1e-12)  # same sense, not the mirror


@given(failure_cases(K=12))
def test_G_is_the_matrix_of_ratios(case):
    B, d = case
    r = ftjam.combine(B, d)
    for g in range(3):
        for k in range(3):
            # the library's zero rule: a ratio with |cos(B_g, s_k)| <= TOL counts as zero
            zero_rule = TOL * np.linalg.norm(B[g]) / d[g]
            want = ftjam.axis_ratio(B[g], d[g], r.S[:, k])
            assert r.G[g, k] == pytest.approx(want, rel=1e-12, abs=zero_rule)
    np.testing.assert_allclose(np.diag(r.G), r.f, rtol=1e-12)
    with np.errstate(divide="ignore"):  # a zero ratio has log -inf
        np.testing.assert_allclose(r.log_w, np.log(r.G).sum(axis=0), rtol=1e-10)
    assert r.f.max() == pytest.approx(np.max(np.linalg.norm(B, axis=1) / d))


@given(failure_cases(), st.sampled_from([1, 7, 64, 10_000]))
def test_log_weights_do_not_depend_on_the_chunking(case, chunk):
    B, d = case
    full = ftjam.log_weights(B, d)
    np.testing.assert_allclose(ftjam.log_weights(B, d, chunk_entries=chunk), full, rtol=1e-12)


def test_log_space_survives_20000_cases_near_one_half():
    rng = np.random.default_rng(7)
    K = 20_000
    base = random_unit(rng)
    B = 0.5 * (base + 0.01 * rng.normal(size=(K, 3)))
    d = np.linalg.norm(B, axis=1) / rng.uniform(0.45, 0.55, size=K)  # ratios about 0.5
    r = ftjam.combine(B, d)
    assert np.prod(r.f) == 0.0  # the plain product underflows
    assert np.all(np.isfinite(r.log_w)) and not r.degenerate
    assert r.log_w.max() == pytest.approx(K * np.log(0.5), rel=0.02)
    # u1 and s_opt point along the cluster
    assert _same_axis(r.s_opt, base, atol=1e-3)
    assert r.log_w_opt >= r.log_w.max() - 1e-6 * abs(r.log_w.max())
    assert np.isfinite(r.log_w_opt)


@st.composite
def cases_with_permutation(draw):
    B, d = draw(failure_cases())
    perm = np.array(draw(st.permutations(range(len(d)))))
    flips = np.array(draw(st.lists(st.sampled_from([-1.0, 1.0]), min_size=len(d), max_size=len(d))))
    return B, d, perm, flips[:, None]


@given(cases_with_permutation())
def test_combine_is_invariant_under_permutation_and_sign_flips(case):
    B, d, perm, flips = case
    r = ftjam.combine(B, d)
    assume(not r.degenerate)
    q = ftjam.combine(B[perm] * flips, d[perm])
    assert not q.degenerate
    assert _same_axis(q.s_opt, r.s_opt, atol=1e-9)
    np.testing.assert_allclose(q.f_opt, r.f_opt[perm], rtol=1e-9)
    np.testing.assert_allclose(q.log_w, r.log_w[perm], rtol=1e-9)
    assert q.log_w_opt == pytest.approx(r.log_w_opt, rel=1e-9, abs=1e-12)


@given(failure_cases())
def test_realigned_axes_face_u1(case):
    B, d = case
    r = ftjam.combine(B, d)
    assume(not r.degenerate)
    assert np.all(r.u1 @ r.S_aligned > 0)
    assert np.isclose(np.linalg.norm(r.s_opt), 1.0)
    # eq. (18): s_opt is along the plain sum of the realigned unit vectors, in the sense rule's
    # sense (first non-negligible component positive)
    total = r.S_aligned.sum(axis=1)
    np.testing.assert_allclose(r.s_opt, canonical_sign(total / np.linalg.norm(total)))
    assert r.s_opt[np.flatnonzero(np.abs(r.s_opt) > 1e-9)[0]] > 0
    # eq. (19)-(20)
    np.testing.assert_allclose(r.f_opt, np.abs(B @ r.s_opt) / d)
    assert r.log_w_opt == pytest.approx(np.sum(np.log(r.f_opt)))


@given(failure_cases(K=6))
def test_weighted_variant_sums_the_weighted_vectors(case):
    B, d = case
    r = ftjam.combine(B, d, weighted=True)
    assume(not r.degenerate)
    w = np.exp(r.log_w - r.log_w.max())
    total = r.S_aligned @ w
    np.testing.assert_allclose(r.s_opt, canonical_sign(total / np.linalg.norm(total)), atol=1e-12)
    assert r.weighted


def test_single_case_ratios_are_the_diagonal_of_G():
    B, d, _ = seeded_cases(3, K=5)
    f = ftjam.single_case_ratios(B, d)
    np.testing.assert_allclose(f, np.diag(ftjam.ratio_matrix(B, d)), rtol=1e-12)
    np.testing.assert_allclose(f, np.linalg.norm(B, axis=1) / d)


def test_single_case():
    r = ftjam.combine([[0.0, 3.0, 4.0]], [2.0])
    np.testing.assert_allclose(r.s_opt, [0.0, 0.6, 0.8])
    assert r.f_opt[0] == pytest.approx(2.5) and not r.degenerate


def test_tie_in_u1_is_flagged():
    # three axes 120 degrees apart in the xy plane: every weight is (1/2)^2, nonzero, and
    # S_w S_w^T = w^2 (3/2) (I - z z^T): sigma_1 = sigma_2, so u1 is not unique
    t = np.radians([0.0, 120.0, 240.0])
    B = np.column_stack([np.cos(t), np.sin(t), np.zeros(3)])
    r = ftjam.combine(B, [1.0, 1.0, 1.0])
    assert np.all(np.isfinite(r.log_w)) and np.allclose(r.log_w, 2 * np.log(0.5))
    assert r.degenerate and not r.u1.any()
    assert r.reasons[0] == "the two largest singular values of S_w are equal, so u1 is not unique"
    assert r.fragile and r.restores_all


def test_all_zero_weights_are_flagged_with_their_reason():
    # three mutually orthogonal axes: each single-case axis is useless for the others
    B = np.array([[1.0, 1.0, 0.0], [1.0, -1.0, 0.0], [0.0, 0.0, 1.0]])
    r = ftjam.combine(B, [1.0, 1.0, 1.0])
    assert r.degenerate and np.all(r.log_w == -np.inf)
    assert r.reasons[0] == "all weights are zero (S_w = 0), so u1 is undefined"


def test_axis_orthogonal_to_u1_is_flagged():
    # a dominant cluster along x and one axis along z, orthogonal to u1
    B = np.array([[1.0, 0.1, 0.0], [1.0, -0.1, 0.0], [0.0, 0.0, 1.0]])
    S = ftjam.axis_set(B)
    u1 = np.array([1.0, 0.0, 0.0])
    S_al, tied = ftjam.realign_axes(S, u1)
    assert tied.tolist() == [False, False, True]
    np.testing.assert_array_equal(S_al[:, 2], S[:, 2])
    # in combine: a set symmetric about the planes y = 0 and z = 0 has u1 = x, and its two
    # axes in the plane x = 0 are orthogonal to u1 while every weight is nonzero
    B = np.array([(1, 0.3, 0.2), (1, -0.3, 0.2), (1, 0.3, -0.2), (1, -0.3, -0.2),
                  (0, 0.6, 0.8), (0, 0.6, -0.8)])  # fmt: skip
    r = ftjam.combine(B, np.ones(6))
    assert np.all(np.isfinite(r.log_w)) and abs(r.u1[0]) == pytest.approx(1.0)
    assert r.tied.tolist() == [False] * 4 + [True] * 2
    assert r.reasons[0] == "2 axis(es) orthogonal to u1 within tolerance"
    assert r.fragile and r.restores_all


def test_principal_direction_sign_is_canonical():
    S_w = np.array([[-1.0, -0.9], [0.0, 0.1], [0.0, 0.0]])
    u1, determined = ftjam.principal_direction(S_w)
    assert determined and u1[0] > 0
    u1b, _ = ftjam.principal_direction(-S_w)
    np.testing.assert_allclose(u1, u1b)


def test_weighted_axis_set_scales_to_the_largest_weight():
    S = np.eye(3)
    S_w = ftjam.weighted_axis_set(S, [-1000.0, -1001.0, -np.inf])
    np.testing.assert_allclose(np.linalg.norm(S_w, axis=0), [1.0, np.exp(-1.0), 0.0])
    with pytest.raises(ValueError, match="log_w must have shape"):
        ftjam.weighted_axis_set(S, [0.0, 0.0])
    with pytest.raises(ValueError, match="NaN"):
        ftjam.weighted_axis_set(S, [0.0, np.nan, 0.0])


def test_resultant_of_opposite_axes_is_zero():
    S = np.array([[1.0, -1.0], [0.0, 0.0], [0.0, 0.0]])
    np.testing.assert_array_equal(ftjam.resultant_axis(S), np.zeros(3))


@pytest.mark.parametrize(
    "B, d, match",
    [
        (np.zeros((0, 3)), np.zeros(0), "K = 0"),
        ([[1.0, 0.0]], [1.0], r"B must have shape \(K, 3\)"),
        ([[1.0, 0.0, 0.0]], [0.0], r"d\[0\] = 0"),
        ([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], [1.0, -1.0], r"d\[1\]"),
        ([[1.0, 0.0, 0.0], [0.0, 0.0, 0.0]], [1.0, 1.0], r"B\[1\] is zero"),
        ([[np.nan, 0.0, 0.0]], [1.0], "finite"),
        ([[1.0, 0.0, 0.0]], [1.0, 2.0], r"d must have shape \(1,\)"),
        ([[1.0, 0.0, 0.0]], [np.inf], "finite"),
    ],
)
def test_combine_rejects_bad_cases(B, d, match):
    with pytest.raises(ValueError, match=match):
        ftjam.combine(B, d)


def test_optimal_ratios_and_log_weight_opt_errors():
    with pytest.raises(ValueError, match="unit axis"):
        ftjam.optimal_ratios([[1.0, 0.0, 0.0]], [1.0], [2.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="non-negative"):
        ftjam.log_weight_opt([-1.0])
    assert ftjam.log_weight_opt([0.0, 2.0]) == -np.inf


def test_zero_ratio_threshold_is_the_named_tolerance():
    B = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    S = np.array([[1.0, np.sqrt(1 - (2 * TOL) ** 2)], [0.0, 2 * TOL], [0.0, 0.0]])
    G = ftjam.ratio_matrix(B, [1.0, 1.0], S)
    assert G[1, 0] == 0.0 and G[1, 1] > 0.0


def test_combine_rejects_bad_options():
    with pytest.raises(ValueError, match="tol"):
        ftjam.combine([[1.0, 0.0, 0.0]], [1.0], tol=-1.0)
    with pytest.raises(ValueError, match="weighted"):
        ftjam.combine([[1.0, 0.0, 0.0]], [1.0], weighted="yes")


# -- floating-point noise decides nothing ---------------------------------------------------


def _shown(x, decimals=6):
    """What a printed result shows: rounded, with -0.0 as 0.0."""
    return (np.round(np.asarray(x, dtype=float), decimals) + 0.0).tolist()


@given(tie_prone_cases(), st.data())
def test_noise_of_1e_12_changes_no_rounded_result_sense_or_flag(case, data):
    """On sets with exact ties (mirror images, equal scores, orthogonal and antiparallel
    candidates), perturbing B and d by 1e-12 of their size, as another processor's rounding
    would, changes no printed digit of s_opt or f_opt, no sense of the realigned axes, no tie
    flag or reason and not the best single axis."""
    B, d = case
    noise_B = data.draw(arrays(B.shape))
    noise_d = data.draw(arrays(d.shape))
    r = ftjam.combine(B, d)
    q = ftjam.combine(perturbed(B, noise_B), d * (1.0 + 1e-12 * noise_d))
    assert _shown(q.s_opt) == _shown(r.s_opt)
    assert _shown(q.f_opt) == _shown(r.f_opt)
    assert _shown(q.S_aligned) == _shown(r.S_aligned)
    assert (q.degenerate, q.reasons) == (r.degenerate, r.reasons)
    assert q.tied.tolist() == r.tied.tolist()
    assert q.best_single == r.best_single
    assert np.isfinite(q.log_w).tolist() == np.isfinite(r.log_w).tolist()


# -- the guarantee: never a silent axis that restores nothing -------------------------------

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
    if r.restores_all:
        return
    mm = max_min_method(B, d)
    assert not mm.min_f > 0, (
        f"s_opt restores {int(np.count_nonzero(r.f_opt))} of {r.K} cases while the max-min "
        f"axis {mm.axis} restores all of them (worst ratio {mm.min_f:.3g})"
    )
    assert warned or "proves" in r.reasons[-1]


@given(TIE_PRONE_SETS)
def test_combine_restores_every_case_whenever_the_max_min_axis_does(case):
    B, d = case
    r, warned = _combine_and_record(B, d)
    _assert_guarantee(B, d, r, warned)
    if r.fallback is not None:
        assert r.fallback in ("best_single", "max_min") and r.restores_all


def _paper_senses(S, log_w, weights, senses, fragile, order, tol, forced=None):
    """A realignment that keeps the paper's senses (to take the robust realignment away)."""
    senses = senses.copy()
    for k, sense in (forced or {}).items():
        senses[k] = sense
    return senses, []


@fewer_examples(2)
@given(st.one_of(cancelling_cases(), example_mirror_cases()))
def test_the_guarantee_alone_restores_every_case_when_the_senses_cancel(case):
    """With the robust realignment taken away, the paper's senses cancel on these sets; the
    guarantee (best single axis or max-min axis) must still return an axis restoring all."""
    B, d = case
    with mock.patch.object(ftjam.combination._combine, "_robust_senses", _paper_senses):
        r, warned = _combine_and_record(B, d)
    _assert_guarantee(B, d, r, warned)
    if np.any(r.paper_f_opt == 0):
        assert r.fallback in ("best_single", "max_min")
        assert "restores every case and is returned instead" in r.reasons[-1]


def test_the_guarantee_checks_can_fail():
    """On a cancelling set the paper's axis restores neither case of the cancelled line, so
    the property above fails without the guarantee and the robust realignment."""
    B = np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    d = np.ones(3)
    r, warned = _combine_and_record(B, d)
    np.testing.assert_array_equal(r.paper_f_opt, [0.0, 0.0, 1.0])  # eq. (18): a - a + b = b
    assert r.fragile and r.restores_all and np.all(r.f_opt > 0) and not warned
    with mock.patch.object(ftjam.combination._combine, "_robust_senses", _paper_senses):
        bare, warned = _combine_and_record(B, d, guarantee=False)
        guarded, _ = _combine_and_record(B, d)
    assert not bare.restores_all and not warned
    with pytest.raises(AssertionError, match="restores 1 of 3 cases"):
        _assert_guarantee(B, d, bare, warned)
    assert guarded.fallback == "max_min" and guarded.restores_all  # every weight is zero
    _assert_guarantee(B, d, guarded, False)


def test_an_unmet_guarantee_warns_and_carries_the_best_alternative():
    """When no restoring axis is found and none is proved impossible (the search's budget ran
    out), combine warns, says so, and carries the search's max-min axis beside s_opt."""
    from types import SimpleNamespace

    B = np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    d = np.ones(3)
    found = np.array([0.6, 0.8, 0.0])
    budget_ran_out = SimpleNamespace(axis=found, min_f=0.0, upper_bound=None)
    with (
        mock.patch.object(ftjam.combination._combine, "_robust_senses", _paper_senses),
        mock.patch("ftjam.combination._combine.max_min_method", return_value=budget_ran_out),
    ):
        r, warned = _combine_and_record(B, d)
    assert warned and not r.restores_all and r.fallback is None
    np.testing.assert_array_equal(r.best_alternative, found)
    assert "carried in best_alternative" in r.reasons[-1]
    # met guarantees carry none
    assert ftjam.combine(B, d).best_alternative is None


def test_the_example_mirror_pair_cancels_in_the_paper_path_and_not_in_combine():
    """Two poses theta_x = +-0.5 degrees about the example pose: the paper's senses cancel the
    two joint-1 candidates, its s_opt restores no jam of joint 1; combine restores all four."""
    model = ftjam.model.example_manipulator()
    poses = np.tile(np.asarray(ftjam.model.EXAMPLE_POSE, float), (2, 1))
    poses[:, 0] += [0.5, -0.5]
    cases = ftjam.study.failure_cases(model, poses, 0)
    r, warned = _combine_and_record(cases.B, cases.d)
    assert np.all(r.paper_f_opt[cases.joint == 0] < 1e-3)
    assert r.fragile and r.restores_all and not warned
    assert np.all(r.f_opt > 0.9)


# -- the exact pruned path --------------------------------------------------------------------


def assert_same_combination(full, pruned):
    """The pruned path's result is the full path's, as the module notes claim."""
    assert full.method == "full" and pruned.method == "pruned"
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
    # the same SVD decisions, senses and flags
    np.testing.assert_allclose(pruned.u1, full.u1, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(pruned.tied, full.tied)
    np.testing.assert_array_equal(pruned.S_aligned, full.S_aligned)
    assert pruned.degenerate == full.degenerate and pruned.reasons == full.reasons
    # the paper's realignment, its fragility, the robust realignment and the guarantee
    np.testing.assert_array_equal(pruned.paper_S_aligned, full.paper_S_aligned)
    np.testing.assert_allclose(pruned.paper_s_opt, full.paper_s_opt, rtol=0, atol=1e-12)
    np.testing.assert_allclose(pruned.singular_values, full.singular_values, rtol=1e-12, atol=1e-15)
    assert (pruned.fragile, pruned.ambiguous) == (full.fragile, full.ambiguous)
    assert (pruned.fallback, pruned.restores_all) == (full.fallback, full.restores_all)
    assert pruned.tie == full.tie and len(pruned.alternatives) == len(full.alternatives)
    np.testing.assert_allclose(pruned.alternatives, full.alternatives, rtol=0, atol=1e-12)
    # eqs. (18)-(20)
    np.testing.assert_allclose(pruned.s_opt, full.s_opt, rtol=0, atol=1e-12)
    np.testing.assert_allclose(pruned.f_opt, full.f_opt, rtol=1e-12, atol=0)
    if np.isfinite(full.log_w_opt):
        assert pruned.log_w_opt == pytest.approx(full.log_w_opt, rel=1e-12, abs=0)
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


def _both(B, d, weighted, grid, chunk):
    kw = {"weighted": weighted}
    kw["chunk_entries"] = CHUNK_ENTRIES if chunk is None else chunk * len(d)
    full = ftjam.combine(B, d, method="full", **kw)
    return full, ftjam.combine(B, d, method="pruned", grid=grid, **kw)


grids = st.sampled_from([None, 2, 3, 8, PRUNE_GRID_MAX])


@given(st.one_of(failure_cases(), clustered_cases()), st.booleans(), grids, chunkings)
def test_pruned_path_equals_full_path_on_random_cases(case, weighted, grid, chunk):
    B, d = case
    assert_same_combination(*_both(B, d, weighted, grid, chunk))


@given(
    clustered_cases(min_clusters=2, min_size=50, max_size=150),
    st.booleans(),
    st.sampled_from([2, 3, 4, 8]),
    st.sampled_from([1, 4]),
)
def test_pruned_path_equals_full_path_where_it_prunes(case, weighted, grid, chunk):
    # several clusters of 50 to 150 cases, coarse cells, one or four columns per chunk: most
    # of these sets are pruned, many through bounds of single candidates
    B, d = case
    assert_same_combination(*_both(B, d, weighted, grid, chunk))


@given(st.one_of(tie_prone_cases(), prune_tie_cases()), st.booleans(), grids, chunkings)
def test_pruned_path_equals_full_path_on_tie_prone_cases(case, weighted, grid, chunk):
    B, d = case
    full, pruned = _both(B, d, weighted, grid, chunk)
    assert_same_combination(full, pruned)
    if np.all(full.log_w == -np.inf):  # nothing to prune against: everything was evaluated
        assert pruned.log_w_exact.all() and pruned.degenerate


def _around_x(n, spread=0.3):
    """``4 n`` rows about the x axis, symmetric in y and z: ``u1`` is exactly ``e_x``."""
    t = np.linspace(0.1, 1.0, n)[:, None]
    half = np.hstack([np.ones((n, 1)), spread * t, spread * t**2])
    return np.vstack([half * s for s in ([1, 1, 1], [1, -1, 1], [1, 1, -1], [1, -1, -1])])


@pytest.mark.parametrize("x", [0.0, 1e-7, -3e-7])
@pytest.mark.parametrize("weighted", [False, True])
def test_pruned_fragile_candidates_get_their_exact_weights(x, weighted):
    # a heavy cluster about e_x and a few rows (nearly) perpendicular to it: their senses are
    # fragile (|u1 . s_k| <= REALIGN_TOL; tied as well for x = 0), their weights far below the
    # largest, so the pruning drops them and the robust realignment needs them back
    signs = np.array([[1, 1, 1], [1, -1, 1], [1, 1, -1], [1, -1, -1]])
    rows = np.vstack([[x, 1.0, 0.2] * signs, [x, 0.3, 1.0] * signs])  # symmetric, as the cluster
    B = np.vstack([_around_x(250, spread=0.6), rows])
    full, pruned = _both(B, np.ones(len(B)), weighted, 4, 4)
    assert full.fragile and pruned.pruning["kept_by_pruning"] < len(B) / 2
    assert full.degenerate == (x == 0.0)
    assert pruned.log_w_exact[-8:].all()  # the fragile ones, evaluated for their order
    assert_same_combination(full, pruned)


def test_a_fragile_gap_needs_every_weight():
    # three clusters about e_x, e_y and e_z, each the others turned by a third of a turn about
    # (1, 1, 1): sigma_1 = sigma_2 up to rounding, every sense is fragile, and the robust
    # realignment orders every candidate by its weight
    X = _around_x(60, spread=0.6)
    B = np.vstack([X, X[:, [2, 0, 1]], X[:, [1, 2, 0]]])
    full, pruned = _both(B, np.ones(len(B)), False, 4, 4)
    gap = full.singular_values[0] - full.singular_values[1]
    assert full.fragile and gap <= 1e-6 * full.singular_values[0]
    assert pruned.pruning["kept_by_pruning"] < 0.6 * len(B) and pruned.log_w_exact.all()
    assert_same_combination(full, pruned)


@given(clustered_cases(min_clusters=1, min_size=20), unit_vectors(), st.booleans(), grids)
def test_pruned_path_equals_full_path_with_fragile_rows(case, axis, weighted, grid):
    # clustered cases and rows perpendicular to the first one's direction (often fragile)
    B, d = case
    perp = np.cross(B[0], axis)
    assume(np.linalg.norm(perp) >= 0.1 * np.linalg.norm(B[0]))
    B = np.vstack([B, perp, np.cross(B[0], perp)])
    assert_same_combination(*_both(B, np.concatenate([d, [1.0, 0.7]]), weighted, grid, 4))


def test_fragile_order_is_the_weight_order_of_the_fragile_candidates():
    rng = np.random.default_rng(8)
    for _ in range(200):
        K = int(rng.integers(1, 30))
        log_w = np.round(rng.normal(size=K), 5) + rng.choice([0.0, 4e-7, 9e-7], size=K)
        log_w[rng.random(K) < 0.2] = -np.inf
        fragile = rng.random(K) < 0.4
        want = [k for k in _weight_order(log_w, 1e-6) if fragile[k]]
        assert _fragile_order(log_w, fragile, 1e-6).tolist() == want


def test_equal_weights_cannot_be_pruned():
    # the ten axes through opposite vertices of a dodecahedron (one scale, one d): every
    # candidate meets the others at the same angles, so every weight is the same
    phi = (1 + 5**0.5) / 2
    axes = [[1, 1, 1], [1, 1, -1], [1, -1, 1], [-1, 1, 1]]
    axes += [[0, 1 / phi, phi], [0, 1 / phi, -phi], [1 / phi, phi, 0], [1 / phi, -phi, 0]]
    axes += [[phi, 0, 1 / phi], [phi, 0, -1 / phi]]
    B = np.tile(np.array(axes) / np.linalg.norm(axes, axis=1, keepdims=True), (40, 1))
    full, pruned = _both(B, np.ones(len(B)), False, 8, 4)
    assert np.ptp(full.log_w) < 1e-9 * abs(full.log_w.max())
    assert pruned.log_w_exact.all() and pruned.pruning["pruned"] == 0
    assert_same_combination(full, pruned)


def test_the_pruned_path_prunes_the_example():
    model = ftjam.example_manipulator()
    cases = study_cases(model, sample_poses(2000, seed=3, model=model), 0)
    B, d = cases.B, cases.d
    full, pruned = _both(B, d, False, None, 4)
    assert_same_combination(full, pruned)
    stats = pruned.pruning
    assert stats["kept"] < 0.02 * cases.K and stats["terms"] < 0.02 * cases.K**2
    # the grid changes the work, never the result
    again = ftjam.combine(B, d, method="pruned", grid=PRUNE_GRID_MAX, chunk_entries=4 * len(d))
    np.testing.assert_array_equal(again.s_opt, pruned.s_opt)
    assert again.log_w_opt == pruned.log_w_opt and again.best_single == pruned.best_single


@given(failure_cases(), grids)
def test_pruned_log_weights_bound_every_log_weight(case, grid):
    B, d = case
    lw, exact, stats = pruned_log_weights(B, d, grid=grid)
    full = ftjam.log_weights(B, d)
    np.testing.assert_allclose(lw[exact], full[exact], rtol=1e-12, atol=1e-14)
    assert np.all(lw[~exact] >= full[~exact] - 1e-9 * np.maximum(1.0, np.abs(full[~exact])))
    assert lw.max() == pytest.approx(full.max(), rel=1e-12, abs=1e-14) and stats["grid"] == (
        default_grid(len(d)) if grid is None else grid
    )


def test_auto_picks_the_path_by_K():
    rng = np.random.default_rng(5)
    small = ftjam.combine(rng.normal(size=(PRUNE_FROM_K, 3)), np.ones(PRUNE_FROM_K))
    assert small.method == "full" and small.log_w_exact.all()
    assert small.pruning == {
        "method": "full",
        "K": PRUNE_FROM_K,
        "kept": PRUNE_FROM_K,
        "pruned": 0,
        "terms": PRUNE_FROM_K**2,
    }
    K = PRUNE_FROM_K + 1
    B = np.repeat([[1.0, 0.1, 0.2], [0.2, 1.0, -0.3]], [K // 2, K - K // 2], axis=0)
    B += 0.05 * rng.normal(size=(K, 3))
    big = ftjam.combine(B, np.ones(K))
    assert big.method == "pruned" and big.pruning["K"] == K
    assert_same_combination(ftjam.combine(B, np.ones(K), method="full"), big)


def test_the_pruned_path_keeps_G_on_demand():
    B, d, _ = seeded_cases(11, K=30)
    r = ftjam.combine(B, d, method="pruned")
    np.testing.assert_array_equal(r.G, ftjam.ratio_matrix(B, d))


def test_the_pruned_path_holds_no_K_by_K_array():
    # K = 60000 clustered cases: G would take 28.8 GB; the pruned path holds a few arrays of K
    rng = np.random.default_rng(2)
    K = 60_000
    B = np.repeat([[1.0, 0.1, 0.2], [0.2, 1.0, -0.3]], K // 2, axis=0)
    B += 0.05 * rng.normal(size=(K, 3))
    d = rng.uniform(0.5, 1.5, size=K)
    tracemalloc.start()
    r = ftjam.combine(B, d, method="pruned", chunk_entries=4 * K)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert r.pruning["kept"] < 100
    assert peak < 400 * K  # bytes: about 50 float64 values per case, nothing of size K**2


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"method": "fast"}, "method must be one of"),
        ({"method": None}, "method must be one of"),
        ({"grid": 1}, "grid must be an integer from 2 to 32, got 1"),
        ({"grid": 33}, "grid must be an integer from 2 to 32"),
        ({"grid": 4.0}, "grid must be an integer"),
        ({"grid": True}, "grid must be an integer"),
    ],
)
def test_combine_rejects_a_bad_method_or_grid(kwargs, match):
    with pytest.raises(ValueError, match=match):
        ftjam.combine([[1.0, 0.0, 0.0], [0.0, 1.0, 1.0]], [1.0, 1.0], **kwargs)
    if "grid" in kwargs:
        with pytest.raises(ValueError, match=match):
            pruned_log_weights([[1.0, 0.0, 0.0]], [1.0], grid=kwargs["grid"])


def test_default_grid():
    assert [default_grid(K) for K in (1, 255, 256, 20_000, 10**6)] == [2, 2, 2, 17, 32]
    with pytest.raises(ValueError, match="K must be a positive integer"):
        default_grid(0)
