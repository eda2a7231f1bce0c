"""combine: eqs. (13)-(20) end to end, ties, fragility, the guarantee.

The room ``ftjam.combination._combine``.
"""

from unittest import mock

import numpy as np
import pytest
from combination_helpers import (
    TIE_PRONE_SETS,
    _assert_guarantee,
    _combine_and_record,
    _paper_senses,
    _same_axis,
    _shown,
    cases_with_permutation,
)
from hypothesis import assume, example, given
from hypothesis import strategies as st

import ftjam
import ftjam.combination
from conftest import (
    arrays,
    cancelling_cases,
    example_mirror_cases,
    fewer_examples,
    perturbed,
    tie_prone_cases,
)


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


def test_combine_rejects_bad_options():
    with pytest.raises(ValueError, match="tol"):
        ftjam.combine([[1.0, 0.0, 0.0]], [1.0], tol=-1.0)
    with pytest.raises(ValueError, match="weighted"):
        ftjam.combine([[1.0, 0.0, 0.0]], [1.0], weighted="yes")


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


@given(TIE_PRONE_SETS)
def test_combine_restores_every_case_whenever_the_max_min_axis_does(case):
    B, d = case
    r, warned = _combine_and_record(B, d)
    _assert_guarantee(B, d, r, warned)
    if r.fallback is not None:
        assert r.fallback in ("best_single", "max_min") and r.restores_all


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


#: The issue's set: the realigned axis restores 4 of 5 cases and the guarantee returns the
#: max-min axis (0, 0, 1); the old result kept the abandoned resultant's S_aligned, its
#: ambiguous choices (1, 2) and a restores_all set to True without a computation.
FALLBACK_B = np.array([[1, 0, -1], [1, 0, 1], [0, -1, -1], [-1, -1, 1], [0, -1, -1]], float)


def _assert_fields_describe_s_opt(B, d, r):
    """Every field of a result describes the axis it returns (fallback or not)."""
    from ftjam.checks import TOL, canonical_sign
    from ftjam.failure import axis_ratios, log_weight

    f = axis_ratios(B, d, r.s_opt)  # the zero rule of ftjam.failure, recomputed here
    np.testing.assert_array_equal(r.f_opt, f)
    assert r.restores_all == bool(np.all(f > 0))
    assert r.log_w_opt == pytest.approx(float(log_weight(B, d, r.s_opt)), rel=1e-12, abs=0)
    senses = np.sign(np.sum(r.S_aligned * r.S, axis=0))
    assert np.all(np.abs(senses) == 1)  # each candidate, in one of its two senses
    np.testing.assert_allclose(r.S_aligned, r.S * senses, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(r.alternatives[0], r.s_opt)
    assert r.tie == (len(r.alternatives) > 1)
    assert set(r.ambiguous) <= set(range(r.K))
    if r.fallback is None:
        # s_opt is the resultant of S_aligned (eq. 18: the plain or the weighted sum)
        top = float(r.log_w.max())
        w = np.exp(r.log_w - top) if r.weighted and np.isfinite(top) else np.ones(r.K)
        total = (r.S_aligned * w).sum(axis=1)
        assert np.linalg.norm(total) > 0
        np.testing.assert_allclose(
            r.s_opt, canonical_sign(total / np.linalg.norm(total)), rtol=0, atol=1e-9
        )
    else:
        assert r.restores_all and r.best_alternative is None
        assert r.ambiguous == () and not r.tie and len(r.alternatives) == 1
        assert np.all(r.s_opt @ r.S_aligned >= -TOL)  # every candidate turned towards s_opt


@example(case=(FALLBACK_B, np.ones(5)), weighted=False)
@given(TIE_PRONE_SETS, st.booleans())
def test_every_field_of_the_result_describes_the_returned_axis(case, weighted):
    B, d = case
    r, _ = _combine_and_record(B, d, weighted=weighted)
    _assert_fields_describe_s_opt(B, d, r)


def test_after_the_fallback_the_result_describes_the_fallback_axis():
    r, warned = _combine_and_record(FALLBACK_B, np.ones(5))
    assert r.fallback == "max_min" and not warned
    np.testing.assert_allclose(r.s_opt, [0, 0, 1], atol=1e-12)
    assert r.ambiguous == () and not r.tie and r.restores_all
    assert np.all(r.S_aligned[2] > 0)  # every candidate turned towards (0, 0, 1)
    assert "restored 4 of 5 cases" in r.reasons[-1]
    _assert_fields_describe_s_opt(FALLBACK_B, np.ones(5), r)


def test_restores_all_after_the_fallback_is_computed_from_its_ratios():
    """A fallback axis whose ratios the zero rule calls zero is not said to restore all."""
    from types import SimpleNamespace

    B = np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    d = np.ones(3)
    almost = np.array([1e-13, 1.0, 0.0])  # orthogonal to the first two rows within TOL
    almost /= np.linalg.norm(almost)
    claims = SimpleNamespace(axis=almost, min_f=1e-13, upper_bound=None)
    with (
        mock.patch.object(ftjam.combination._combine, "_robust_senses", _paper_senses),
        mock.patch("ftjam.combination._combine.max_min_method", return_value=claims),
    ):
        r, _ = _combine_and_record(B, d)
    assert r.fallback == "max_min"
    assert not r.restores_all and np.count_nonzero(r.f_opt == 0) == 2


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
