"""Two backups for two jams of one branch: the bilinear form s1^T M s2 against the ratio of the
2 x 2 determinants (revolute and prismatic backups, on the base and on moving links), batched
against single, the SVD optimum against a dense sampling of the two spheres, the place a second
backup must not go, and the errors.

The room ``ftjam.failure._pairs``.
"""

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

import ftjam
import ftjam.failure as F
from conftest import arrays, manipulators, rotations, unit_vectors
from ftjam.checks import canonical_sign


def _column(kind, s, p, R):
    a = R @ s
    return ftjam.revolute_column(a, p) if kind == "R" else ftjam.prismatic_column(a)


def _fibonacci_sphere(n):
    """``n`` nearly uniform unit vectors (the Fibonacci lattice)."""
    k = np.arange(n) + 0.5
    z = 1.0 - 2.0 * k / n
    phi = np.pi * (1.0 + 5.0**0.5) * k
    r = np.sqrt(1.0 - z**2)
    return np.column_stack([r * np.cos(phi), r * np.sin(phi), z])


@st.composite
def pair_cases(draw):
    """A branch, two jammed joints, two locations (p, R) and the backups' kinds."""
    J = draw(manipulators(2))[0][0]
    jammed = draw(st.permutations(range(6)))[:2]
    p = [draw(arrays(3, -2.0, 2.0)) for _ in range(2)]
    R = [draw(rotations) for _ in range(2)]
    kinds = (draw(st.sampled_from("RP")), draw(st.sampled_from("RP")))
    return J, jammed, p, R, kinds


@given(pair_cases(), unit_vectors(), unit_vectors())
def test_bilinear_form_is_the_ratio_of_the_two_by_two_determinants(case, s1, s2):
    J, jammed, p, R, kinds = case
    N = F.jam_wrenches(J, jammed)
    d = F.jammed_determinant(J, jammed)
    M = F.jam_pair_matrix(N, p[0], p[1], R[0], R[1], backups=kinds)
    columns = np.column_stack(
        [_column(k, s, q, r) for k, s, q, r in zip(kinds, (s1, s2), p, R, strict=True)]
    )
    direct = F.jams_ratio(J, jammed, columns)
    assert F.pair_ratios(M, d, s1, s2) == pytest.approx(direct, rel=1e-9, abs=1e-12)
    # the rows of eq. (10) of each wrench column at each location (the module's B_ab)
    rows = ftjam.batched_backup_rows
    B = [
        [rows(N[None, :, a], q[None], r[None], k)[0] for q, r, k in zip(p, R, kinds, strict=True)]
        for a in (0, 1)
    ]
    np.testing.assert_allclose(
        M, np.outer(B[0][0], B[1][1]) - np.outer(B[1][0], B[0][1]), atol=1e-12
    )


@given(pair_cases())
def test_batched_pair_cases_are_the_single_ones(case):
    J, jammed, p, R, kinds = case
    Js = np.stack([J, J @ np.diag([1.0, 2.0, 1.0, 1.0, 0.5, 1.0])])
    M, d = F.batched_pair_cases(Js, jammed, p[0], np.stack([p[1], -p[1]]), R[0], None, kinds)
    assert M.shape == (2, 3, 3) and d.shape == (2,)
    N = F.batched_jam_wrenches(Js, jammed)
    for k, q2 in enumerate([p[1], -p[1]]):
        np.testing.assert_allclose(
            M[k], F.jam_pair_matrix(N[k], p[0], q2, R[0], None, kinds), atol=1e-13
        )
        assert d[k] == pytest.approx(F.jammed_determinant(Js[k], jammed), rel=1e-13)


@given(pair_cases())
def test_svd_optimum_beats_a_dense_sampling_of_the_two_spheres(case):
    J, jammed, p, R, kinds = case
    M, d = F.batched_pair_cases(J[None], jammed, p[0], p[1], R[0], R[1], kinds)
    M, d = M[0], float(d[0])
    assume(np.linalg.norm(M) > 1e-6)
    best = F.optimal_backup_pair(M, d)
    assert best.ratio == pytest.approx(float(F.pair_ratios(M, d, best.s1, best.s2)), rel=1e-12)
    assert best.s1 == pytest.approx(canonical_sign(best.s1))
    S = _fibonacci_sphere(600)
    # every sampled pair is at most the optimum ...
    sampled = F.pair_ratios(M, d, S[:, None, :], S[None, :, :])
    assert sampled.max() <= best.ratio * (1 + 1e-12)
    # ... and the sampling comes close to it: for each s1 the best s2 is M^T s1 (eq. 11)
    per_s1 = np.linalg.norm(S @ M, axis=1) / d
    assert per_s1.max() == pytest.approx(best.ratio, rel=0.01)
    assert sampled.max() == pytest.approx(best.ratio, rel=0.05)


@given(pair_cases(), unit_vectors())
def test_a_second_backup_orthogonal_to_m_transpose_s1_restores_nothing(case, s1):
    J, jammed, p, R, kinds = case
    M = F.batched_pair_cases(J[None], jammed, p[0], p[1], R[0], R[1], kinds)[0][0]
    row = M.T @ s1
    assume(np.linalg.norm(row) > 1e-3)
    s2 = np.cross(row, [0.3, -0.5, 0.8])
    assume(np.linalg.norm(s2) > 1e-3)
    columns = np.column_stack(
        [_column(kinds[0], s1, p[0], R[0]), _column(kinds[1], s2 / np.linalg.norm(s2), p[1], R[1])]
    )
    assert F.jams_ratio(J, jammed, columns) == pytest.approx(0.0, abs=1e-9)


def test_optimal_pair_of_a_plane_of_equal_singular_values_is_not_unique():
    pair = F.optimal_backup_pair(np.diag([1.0, 1.0, 0.0]), 2.0)
    assert pair.ratio == 0.5 and not pair.unique
    assert F.optimal_backup_pair(np.diag([1.0, 0.5, 0.0]), 2.0).unique


def test_pair_errors():
    N = np.eye(6)[:, :2]
    with pytest.raises(ValueError, match=r"N must have shape \(6, 2\) or \(P, 6, 2\)"):
        F.jam_pair_matrix(np.eye(6)[:, :3], [0, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match=r"p2 must have shape \(3,\)"):
        F.jam_pair_matrix(N, [0, 0, 0], [0, 0])
    with pytest.raises(ValueError, match=r"p1 must have shape \(2, 3\)"):
        F.jam_pair_matrix(np.stack([N, N]), np.zeros((3, 3)), [0, 0, 0])
    with pytest.raises(ValueError, match="backups must be a pair of joint types"):
        F.jam_pair_matrix(N, [0, 0, 0], [0, 0, 0], backups="RR")
    with pytest.raises(ValueError, match="backup must be a joint type"):
        F.jam_pair_matrix(N, [0, 0, 0], [0, 0, 0], backups=("R", "S"))
    with pytest.raises(ValueError, match="jammed must name two joints"):
        F.batched_pair_cases(np.eye(6)[None], [0, 1, 2], [0, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match=r"J must have shape \(P, 6, 6\) for a pair"):
        F.batched_pair_cases(np.eye(3)[None], [0, 1], [0, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match="M is zero"):
        F.optimal_backup_pair(np.zeros((3, 3)), 1.0)
    with pytest.raises(ValueError, match="d must be positive"):
        F.optimal_backup_pair(np.eye(3), 0.0)
    with pytest.raises(ValueError, match=r"M must have shape \(3, 3\)"):
        F.optimal_backup_pair(np.eye(2), 1.0)
    with pytest.raises(ValueError, match="s2 must hold nonzero axes"):
        F.pair_ratios(np.eye(3), 1.0, [1, 0, 0], [0, 0, 0])
