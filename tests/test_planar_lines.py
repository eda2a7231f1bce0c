"""The planar method (m = 3), one case (ftjam.planar._lines): columns, force lines, distances."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import ftjam
from conftest import MAX_COND

coords = st.floats(-1.0, 1.0, allow_nan=False, allow_infinity=False, width=64)
#: Three planar branches of three revolute joints: joint centres, shape (3, 3, 2).
branch_points = arrays(np.float64, (3, 3, 2), elements=coords)
points2 = arrays(np.float64, (2,), elements=coords)

HAND_POSE = (0.7, 0.6, 60.0)


def _branches(points, P):
    return [ftjam.branch_jacobian([1, 1, 1], pts, P) for pts in points]


def _well_conditioned(Js, active):
    if max(np.linalg.cond(J) for J in Js) >= MAX_COND:
        return False
    stack = np.vstack([np.linalg.inv(J)[list(a)] for J, a in zip(Js, active, strict=True)])
    return np.linalg.cond(stack) < MAX_COND


# --------------------------------------------------------------------------------------
# Columns and branch Jacobians
# --------------------------------------------------------------------------------------


@given(points2, points2)
def test_planar_branch_jacobian_has_the_planar_columns(A, P):
    J = ftjam.branch_jacobian([1.0, -2.0], [A, A + 0.5], P)
    np.testing.assert_allclose(J[:, 0], [1.0, -(P - A)[1], (P - A)[0]])
    np.testing.assert_allclose(J[:, 1], -ftjam.planar_revolute_column(P - A - 0.5))


def test_planar_input_rejected_with_clear_errors():
    J3 = np.array([[1.0, 1, 1], [0, -0.4, 0], [0, 0.3, 0.7]])
    with pytest.raises(ValueError, match=r"axes must have shape \(2,\)"):
        ftjam.branch_jacobian([1, 1, 1], [[0, 0], [1, 0]], [0, 0])
    with pytest.raises(ValueError, match=r"P must have shape \(2,\)"):
        ftjam.branch_jacobian([1, 1], [[0, 0], [1, 0]], [0, 0, 0])
    with pytest.raises(ValueError, match="sense must be nonzero"):
        ftjam.branch_jacobian([1, 0], [[0, 0], [1, 0]], [0, 0])
    with pytest.raises(ValueError, match=r"J must have shape \(3, n\) or \(6, n\)"):
        ftjam.constraint_wrench(np.eye(4), 0)
    with pytest.raises(ValueError, match="out of range"):
        ftjam.reduced_jacobian(J3, 3)
    with pytest.raises(ValueError, match=r"column must have shape \(3,\)"):
        ftjam.fault_tolerance_ratio(np.eye(3), 0, np.ones(6))
    with pytest.raises(ValueError, match=r"like branch_jacobians\[0\]"):
        ftjam.parallel_jacobian([np.eye(3), np.eye(6)], [[0], [0]])
    with pytest.raises(ValueError, match="three actuated joints"):
        ftjam.parallel_jacobian([np.eye(3)] * 2, [[0], [1]])
    with pytest.raises(ValueError, match="must be square"):
        ftjam.branch_inverse(np.ones((3, 2)))
    with pytest.raises(ValueError, match=r"column must have shape \(3,\)"):
        ftjam.fault_tolerance_ratio_det([np.eye(3)] * 3, [[0], [1], [2]], 0, 0, np.ones(6))
    with pytest.raises(ValueError, match=r"J must have shape \(3, 3\)"):
        ftjam.planar_failure_case(np.eye(6), 0, [0, 0])
    with pytest.raises(ValueError, match="singular"):
        ftjam.planar_failure_case(np.ones((3, 3)), 0, [0, 0])
    with pytest.raises(ValueError, match="pure moment"):
        ftjam.force_line([1.0, 0.0, 0.0], [0, 0])
    with pytest.raises(ValueError, match=r"p must have shape \(2,\)"):
        ftjam.planar_revolute_column([1, 2, 3])
    with pytest.raises(ValueError, match="u must be a nonzero direction"):
        ftjam.planar_prismatic_column([0, 0])
    with pytest.raises(ValueError, match="must be finite"):
        ftjam.planar_revolute_column([np.nan, 0])


# --------------------------------------------------------------------------------------
# The identity, the moment and the distances
# --------------------------------------------------------------------------------------


@given(branch_points, points2, points2, st.integers(0, 2))
def test_det_ratio_equals_identity_equals_distance_ratio(points, P, A_r, j):
    active = [[j], [0], [0]]
    Js = _branches(points, P)
    assume(_well_conditioned(Js, active))
    c_r = ftjam.planar_revolute_column(P - A_r)
    literal = ftjam.fault_tolerance_ratio_det(Js, active, 0, j, c_r)
    identity = ftjam.fault_tolerance_ratio(Js[0], j, c_r)
    N = ftjam.constraint_wrench(Js[0], j)
    assume(np.linalg.norm(N[1:]) > 1e-3)  # a force, not (nearly) a pure moment
    by_distance = ftjam.force_line_distance(N, P, A_r) / ftjam.force_line_distance(
        N, P, points[0, j]
    )
    w, b, d = ftjam.planar_failure_case(Js[0], j, P)
    by_affine = ftjam.planar_ratio(w, b, d, A_r)
    scale = max(1.0, literal)
    assert abs(literal - identity) <= 1e-8 * scale
    assert abs(identity - by_distance) <= 1e-8 * scale
    assert abs(identity - by_affine) <= 1e-8 * scale


@given(branch_points, points2, st.integers(0, 2))
def test_force_line_passes_through_the_healthy_joints(points, P, j):
    J = _branches(points, P)[0]
    assume(np.linalg.cond(J) < MAX_COND)
    N = ftjam.constraint_wrench(J, j)
    assume(np.linalg.norm(N[1:]) > 1e-3)
    for k in set(range(3)) - {j}:
        assert ftjam.force_line_distance(N, P, points[0, k]) <= 1e-9
    # N . c_r is the moment of the force about A_r: (X0 - A_r) x F
    X0, _ = ftjam.force_line(N, P)
    A = points[1, 0]
    moment = ftjam.cross2(X0 - A, N[1:])
    assert abs(N @ ftjam.planar_revolute_column(P - A) - moment) <= 1e-9


@given(branch_points, points2, points2, points2)
def test_ratio_does_not_depend_on_the_reference_point(points, P, Q, A_r):
    """Moving the platform point P changes N's moment part, not the ratio."""
    J_P, J_Q = _branches(points, P)[0], _branches(points, Q)[0]
    assume(np.linalg.cond(J_P) < MAX_COND and np.linalg.cond(J_Q) < MAX_COND)
    f_P = ftjam.planar_ratio(*ftjam.planar_failure_case(J_P, 0, P), A_r)
    f_Q = ftjam.planar_ratio(*ftjam.planar_failure_case(J_Q, 0, Q), A_r)
    assert abs(f_P - f_Q) <= 1e-8 * max(1.0, f_P)


def test_hand_computation_of_the_worked_example():
    """The chapter's worked example, redone with exact fractions and elementary geometry."""
    F = Fraction
    P = (F(7, 10), F(6, 10))
    A1, E1, C1 = (F(0), F(0)), (F(3, 10), F(4, 10)), (F(7, 10), F(4, 10))
    A_r = (F(2, 10), F(-2, 10))

    def column(A):  # [1, -p_y, p_x], p = P - A
        return (F(1), -(P[1] - A[1]), P[0] - A[0])

    def cross(u, v):
        return (
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        )

    def dot(u, v):
        return sum(a * b for a, b in zip(u, v, strict=True))

    N = cross(column(E1), column(C1))
    f_hand = abs(dot(N, column(A_r))) / abs(dot(N, column(A1)))
    # the force line is the distal link E1 C1, the line y = 0.4: distances are |y - 0.4|
    assert E1[1] == C1[1]
    f_distance = abs(A_r[1] - E1[1]) / abs(A1[1] - E1[1])
    assert f_hand == f_distance

    robot = ftjam.Planar3RRR()
    pts = robot.joint_points(HAND_POSE)
    np.testing.assert_allclose(pts[0], np.array([A1, E1, C1], dtype=float), atol=1e-12)
    Js = robot.branch_jacobians(HAND_POSE)
    c_r = ftjam.planar_revolute_column(np.array(P, dtype=float) - np.array(A_r, dtype=float))
    f_det = ftjam.fault_tolerance_ratio_det(Js, robot.active, 0, 0, c_r)
    assert abs(f_det - float(f_hand)) <= 1e-12
    N = np.array(N, dtype=float)
    np.testing.assert_allclose(ftjam.constraint_wrench(Js[0], 0), N / np.linalg.norm(N), atol=1e-12)
