"""The log weights of eq. (16): the matrix G, the kernel, chunking, the zero rule.

The room ``ftjam.combination._weights``.
"""

import numpy as np
import pytest
from combination_helpers import (
    _same_axis,
    seeded_cases,
)
from hypothesis import given
from hypothesis import strategies as st

import ftjam
import ftjam.combination
from conftest import (
    failure_cases,
    random_unit,
)
from ftjam.checks import TOL
from ftjam.combination._weights import _BLOCK_CASES, _kernel_inputs, _log_weight_columns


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


def test_single_case_ratios_are_the_diagonal_of_G():
    B, d, _ = seeded_cases(3, K=5)
    f = ftjam.single_case_ratios(B, d)
    np.testing.assert_allclose(f, np.diag(ftjam.ratio_matrix(B, d)), rtol=1e-12)
    np.testing.assert_allclose(f, np.linalg.norm(B, axis=1) / d)


def test_zero_ratio_threshold_is_the_named_tolerance():
    B = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    S = np.array([[1.0, np.sqrt(1 - (2 * TOL) ** 2)], [0.0, 2 * TOL], [0.0, 0.0]])
    G = ftjam.ratio_matrix(B, [1.0, 1.0], S)
    assert G[1, 0] == 0.0 and G[1, 1] > 0.0


def _kernel_case(seed, K):
    rng = np.random.default_rng(seed)
    axis = random_unit(rng)
    B = axis + 0.4 * rng.normal(size=(K, 3))  # a broad cluster: weights far apart
    d = rng.uniform(0.5, 1.5, size=K)
    UT, base = _kernel_inputs(B, d)
    return UT, base, np.ascontiguousarray(UT[:, rng.choice(K, 40, replace=False)].T)


@pytest.mark.parametrize("seed", [0, 1])
def test_the_kernel_leaves_a_sum_below_stop_with_an_upper_bound(seed):
    # more cases than a block holds, so that a partial sum can be left before the end
    K = 2 * _BLOCK_CASES + 1000
    UT, base, cols = _kernel_case(seed, K)
    exact = _log_weight_columns(cols, UT, base)
    stop = float(np.median(exact))
    value, done, terms = _log_weight_columns(cols, UT, base, stop)
    assert done.any() and not done.all()
    # the sums run to the end are the kernel's, to the last bit; the others are left below
    # stop with an upper bound of the kernel's value
    np.testing.assert_array_equal(value[done], exact[done])
    assert np.all(value[~done] < stop) and np.all(value[~done] >= exact[~done])
    assert np.all(exact[~done] < stop)
    assert done.sum() * K <= terms < cols.shape[0] * K


def test_the_kernel_gives_a_candidate_the_same_value_in_any_batch():
    UT, base, cols = _kernel_case(3, _BLOCK_CASES + 777)
    alone = np.concatenate([_log_weight_columns(cols[k : k + 1], UT, base) for k in range(40)])
    np.testing.assert_array_equal(_log_weight_columns(cols, UT, base), alone)
    np.testing.assert_array_equal(_log_weight_columns(cols[::-1].copy(), UT, base), alone[::-1])


def test_the_zero_rule_is_found_in_any_group_of_a_block():
    # isotropic rows: many groups of 16 cosines have a product below the suspect level, and a
    # few rows are perpendicular to a candidate (a zero ratio) at every place of a group
    rng = np.random.default_rng(4)
    K = _BLOCK_CASES + 300
    B = rng.normal(size=(K, 3))
    cand = random_unit(rng)
    other = np.cross(cand, random_unit(rng))
    for g in rng.choice(K, 5, replace=False):
        B[g] = other * rng.uniform(0.5, 2.0)
    d = np.ones(K)
    UT, base = _kernel_inputs(B, d)
    cols = np.vstack([cand, UT[:, :30].T])
    got = _log_weight_columns(cols, UT, base)
    cos = np.abs(cols @ UT)
    want_zero = (cos <= TOL).any(axis=1)
    assert want_zero[0] and np.array_equal(np.isneginf(got), want_zero)
    with np.errstate(divide="ignore"):
        plain = np.log(cos).sum(axis=1) + base
    np.testing.assert_allclose(got[~want_zero], plain[~want_zero], rtol=1e-12)
