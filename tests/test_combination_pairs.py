"""Two backups over many poses: combine_pair's certified bound against a dense sampling of the
two spheres, the one-pose closed form, the alternation's fixed point, the invariance under a
change of frame of each axis, a pose no pair restores, and the errors.

The room ``ftjam.combination._pairs``.
"""

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

import ftjam.failure as F
from conftest import fewer_examples, manipulators, rotations
from ftjam.checks import canonical_sign
from ftjam.combination import combine_pair, pair_log_weight
from ftjam.maxmin import refine_log_weight


def _fibonacci_sphere(n):
    k = np.arange(n) + 0.5
    z = 1.0 - 2.0 * k / n
    phi = np.pi * (1.0 + 5.0**0.5) * k
    r = np.sqrt(1.0 - z**2)
    return np.column_stack([r * np.cos(phi), r * np.sin(phi), z])


@st.composite
def pair_poses(draw, max_poses=3):
    """``(M, d)`` of two jams at two base locations over 1 to ``max_poses`` poses: one random
    branch moved by small twists (poses of one manipulator are related, not independent)."""
    J = draw(manipulators(2))[0][0]
    jammed = draw(st.permutations(range(6)))[:2]
    P = draw(st.integers(1, max_poses))
    rng = np.random.default_rng(draw(st.integers(0, 2**16)))
    Js = np.stack([J + 0.2 * rng.normal(size=(6, 6)) * (p > 0) for p in range(P)])
    assume(all(np.linalg.cond(X) < 1e3 for X in Js))
    p1, p2 = rng.uniform(-1, 1, size=3), rng.uniform(-1, 1, size=3)
    return F.batched_pair_cases(Js, jammed, p1, p2)


def _sampled_max(M, d, S):
    x = np.abs(np.einsum("ai,pij,bj->abp", S, M / d[:, None, None], S))
    with np.errstate(divide="ignore"):
        return float(np.log(x).sum(axis=2).max())


@given(pair_poses())
@fewer_examples(6)
def test_bound_is_above_a_dense_sampling_and_the_pair_attains_it(case):
    M, d = case
    r = combine_pair(M, d)
    sampled = _sampled_max(M, d, _fibonacci_sphere(300))
    assert r.bound >= sampled
    assert r.log_w == pytest.approx(pair_log_weight(M, d, r.s1, r.s2), rel=1e-12)
    assert r.bound >= r.log_w
    if r.certified:
        # the true maximum is at least the sampled one, and within the gap of log_w
        assert r.log_w >= sampled - 1e-5 * max(1.0, abs(r.log_w))
    np.testing.assert_allclose(
        r.f, np.abs(np.einsum("i,pij,j->p", r.s1, M, r.s2)) / d, rtol=1e-12, atol=1e-15
    )


@given(pair_poses(max_poses=1))
@fewer_examples(4)
def test_one_pose_is_the_closed_form_of_the_svd(case):
    M, d = case
    r = combine_pair(M, d)
    best = F.optimal_backup_pair(M[0], float(d[0]))
    assert r.certified
    assert r.log_w == pytest.approx(np.log(best.ratio), abs=1e-9)
    if best.unique:
        np.testing.assert_allclose(r.s1, best.s1, atol=1e-5)
        np.testing.assert_allclose(r.s2, best.s2, atol=1e-5)


@given(pair_poses())
@fewer_examples(6)
def test_each_axis_is_optimal_for_the_other_fixed(case):
    """The alternation's fixed point: for the s1 returned, no local ascent in s2 improves."""
    M, d = case
    r = combine_pair(M, d)
    assume(np.isfinite(r.log_w))
    rows2 = np.einsum("i,pij->pj", r.s1, M)
    rows1 = np.einsum("pij,j->pi", M, r.s2)
    for rows, s in ((rows2, r.s2), (rows1, r.s1)):
        _, value = refine_log_weight(rows, d, s)
        assert value <= r.log_w + 1e-9 * max(1.0, abs(r.log_w))


@given(pair_poses(), rotations, rotations)
@fewer_examples(6)
def test_a_change_of_frame_of_each_axis_moves_the_pair_with_it(case, R1, R2):
    M, d = case
    r = combine_pair(M, d)
    moved = combine_pair(np.einsum("ai,pab,bj->pij", R1, M, R2), d)  # s_b -> R_b^T s_b
    tol = 1e-5 * max(1.0, abs(r.log_w))
    assert moved.log_w == pytest.approx(r.log_w, abs=tol)
    assert moved.bound >= r.log_w - tol and r.bound >= moved.log_w - tol
    # swapping the roles of the two backups transposes M
    swapped = combine_pair(np.transpose(M, (0, 2, 1)), d)
    assert swapped.log_w == pytest.approx(r.log_w, abs=tol)


def test_a_pose_that_no_pair_restores_is_certified_minus_infinity():
    M = np.stack([np.diag([1.0, 2.0, 0.0]), np.zeros((3, 3))])
    r = combine_pair(M, [1.0, 1.0])
    assert r.log_w == -np.inf and r.bound == -np.inf and r.certified and r.gap == 0.0
    assert not r.restores_all and r.f[1] == 0.0


def test_the_returned_axes_are_in_the_canonical_sense():
    M = np.random.default_rng(3).normal(size=(2, 3, 3))
    r = combine_pair(M, [1.0, 2.0])
    np.testing.assert_array_equal(r.s1, canonical_sign(r.s1))
    np.testing.assert_array_equal(r.s2, canonical_sign(r.s2))
    assert r.certified and r.restores_all


def test_combine_pair_errors():
    M = np.eye(3)[None]
    with pytest.raises(ValueError, match=r"M must have shape \(n, 3, 3\)"):
        combine_pair(np.eye(3), [1.0])
    with pytest.raises(ValueError, match="M must hold at least one pose"):
        combine_pair(np.zeros((0, 3, 3)), [])
    with pytest.raises(ValueError, match="d must be positive"):
        combine_pair(M, [0.0])
    with pytest.raises(ValueError, match=r"d must have shape \(1,\)"):
        combine_pair(M, [1.0, 1.0])
    with pytest.raises(ValueError, match="gap_tol must be a small positive number"):
        combine_pair(M, [1.0], gap_tol=0.0)
    with pytest.raises(ValueError, match="level must be an integer in 0..4"):
        combine_pair(M, [1.0], level=7)
    with pytest.raises(ValueError, match="max_cells"):
        combine_pair(M, [1.0], max_cells=0)
    with pytest.raises(ValueError, match="s2 must be a nonzero axis"):
        pair_log_weight(M, [1.0], [1, 0, 0], [0, 0, 0])
