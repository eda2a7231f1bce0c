"""Eqs. (17)-(19): the weighted axis set, u1, the realignment, the resultant.

The room ``ftjam.combination._alignment``.
"""

import numpy as np
import pytest
from hypothesis import assume, given

import ftjam
import ftjam.combination
from conftest import (
    failure_cases,
)
from ftjam.checks import canonical_sign


@given(failure_cases())
def test_realigned_axes_face_u1(case):
    B, d = case
    r = ftjam.combine(B, d)
    assume(not r.degenerate)
    # the paper's senses face u1 (no tie); the robust realignment's, which replace them where
    # the paper's were fragile, need not (B = [e_y, e_x, (-1, 1e-7, 0)]: an ambiguous choice
    # keeps its given sense)
    assert np.all(r.u1 @ r.paper_S_aligned > 0)
    if not r.fragile:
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


def test_optimal_ratios_and_log_weight_opt_errors():
    with pytest.raises(ValueError, match="unit axis"):
        ftjam.optimal_ratios([[1.0, 0.0, 0.0]], [1.0], [2.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="non-negative"):
        ftjam.log_weight_opt([-1.0])
    assert ftjam.log_weight_opt([0.0, 2.0]) == -np.inf
