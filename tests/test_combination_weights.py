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
