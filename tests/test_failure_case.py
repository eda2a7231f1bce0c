"""One failure case: the constraint wrench N, the backup row B and its rotation with the link
(eq. 9), the optimal axis, and the pair (B, d) of a revolute or a prismatic backup.

The room ``ftjam.failure._case``.
"""

import numpy as np
import pytest
from failure_helpers import cases
from hypothesis import given
from hypothesis import strategies as st

import ftjam
from conftest import (
    arrays,
    branch_jacobians,
    rotations,
    unit_vectors,
)


@given(branch_jacobians(), st.integers(0, 5))
def test_constraint_wrench_is_reciprocal_to_the_healthy_joints(J, j):
    N = ftjam.constraint_wrench(J, j)
    assert np.isclose(np.linalg.norm(N), 1.0)
    np.testing.assert_allclose(np.delete(J, j, axis=1).T @ N, 0.0, atol=1e-10)
    assert abs(N @ J[:, j]) > 0
    # the sense rule: first non-negligible component positive, whatever the column order
    first = N[np.argmax(np.abs(N) > 1e-9)]
    assert first > 0


def test_constraint_wrench_rejects_non_one_dimensional_null_space():
    J = np.eye(6)
    J[:, 1] = J[:, 0]  # dependent healthy columns: 2-D null space after jamming joint 5
    with pytest.raises(ValueError, match="dimension 2"):
        ftjam.constraint_wrench(J, 5)
    with pytest.raises(ValueError, match="dimension 2"):
        ftjam.constraint_wrench(np.eye(6)[:, :5], 0)  # a five-joint branch
    with pytest.raises(ValueError, match="out of range"):
        ftjam.constraint_wrench(np.eye(6), 6)
    with pytest.raises(ValueError, match="J must have shape"):
        ftjam.constraint_wrench(np.eye(5), 0)


@given(cases(n_branches=3, kind="revolute"), unit_vectors())
def test_identity_equals_B_over_d(case, a):
    Js, active, i, j, p = case
    B, d = ftjam.failure_case(Js[i], j, p)
    assert ftjam.axis_ratio(B, d, a) == pytest.approx(
        ftjam.fault_tolerance_ratio(Js[i], j, ftjam.revolute_column(a, p)), rel=1e-12
    )


#: 2000 fixed axes spread over the sphere (a Fibonacci lattice), for brute-force maxima.
_n = np.arange(2000) + 0.5


_z = 1 - 2 * _n / 2000


SPHERE = np.column_stack(
    [np.sqrt(1 - _z**2) * np.cos(np.pi * (1 + 5**0.5) * _n),
     np.sqrt(1 - _z**2) * np.sin(np.pi * (1 + 5**0.5) * _n), _z]
)  # fmt: skip


@given(cases(n_branches=3, kind="revolute"))
def test_optimal_axis_is_never_beaten_by_random_axes(case):
    Js, active, i, j, p = case
    N = ftjam.constraint_wrench(Js[i], j)
    a_opt = ftjam.optimal_backup_axis(N, p)
    best = ftjam.fault_tolerance_ratio(Js[i], j, ftjam.revolute_column(a_opt, p))
    B, d = ftjam.failure_case(Js[i], j, p)
    assert best == pytest.approx(np.linalg.norm(B) / d, rel=1e-12)
    # brute force on a dense sphere grid, by the definition of eq. (12) at the branch level:
    # |det| of the branch with the backup column in place of joint j over |det| of the branch
    restored = np.repeat(Js[i][None], len(SPHERE), axis=0)
    restored[:, :, j] = SPHERE @ ftjam.moment_matrix(p).T
    grid = np.abs(np.linalg.det(restored)) / abs(np.linalg.det(Js[i]))
    assert grid.max() <= best * (1 + 1e-9)
    assert grid.max() >= best * np.cos(0.1)  # the grid's spacing is below 0.1 rad
    # and the literal determinants agree that it is the best of the lot
    literal = ftjam.fault_tolerance_ratio_det(Js, active, i, j, ftjam.revolute_column(a_opt, p))
    assert literal == pytest.approx(best, rel=1e-9)


@given(unit_vectors(6), arrays(3, -2.0, 2.0), unit_vectors(), rotations, rotations)
def test_backup_row_follows_a_rotation_of_the_design_frame(N, p, a, R_c0, R_c):
    """Eq. (9): B(R) a = B(I) (R a): the row rotates with the link."""
    R = ftjam.relative_rotation(R_c, R_c0)
    np.testing.assert_allclose(R, R_c @ R_c0.T, atol=1e-12)
    assert ftjam.backup_row(N, p, R) @ a == pytest.approx(ftjam.backup_row(N, p) @ (R @ a))


@given(cases(), unit_vectors())
def test_prismatic_backup_ratio_equals_the_literal_determinants(case, u):
    # a backup slider's column is [0; u]: N^T c_r = F . u, whatever the point
    Js, active, i, j, p = case
    B, d = ftjam.failure_case(Js[i], j, p, backup="P")
    N = ftjam.constraint_wrench(Js[i], j)
    np.testing.assert_allclose(B, N[3:], atol=1e-15)
    column = ftjam.prismatic_column(u)
    literal = ftjam.fault_tolerance_ratio_det(Js, active, i, j, column)
    assert np.isclose(abs(B @ u) / d, literal, rtol=1e-7, atol=1e-9)
    # the location does not matter: another point gives the same row
    np.testing.assert_array_equal(ftjam.failure_case(Js[i], j, p + 1.0, backup="P")[0], B)


@given(cases(), rotations)
def test_prismatic_backup_on_a_moving_link_uses_R_r(case, R):
    Js, active, i, j, p = case
    B, d = ftjam.failure_case(Js[i], j, p, R, backup="P")
    u = np.array([0.6, 0.0, 0.8])
    literal = ftjam.fault_tolerance_ratio_det(Js, active, i, j, ftjam.prismatic_column(R @ u))
    assert np.isclose(abs(B @ u) / d, literal, rtol=1e-7, atol=1e-9)
