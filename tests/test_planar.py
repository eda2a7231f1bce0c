"""The planar method (m = 3): columns, force lines, ratios of distances, location search, 3-RRR."""

from __future__ import annotations

from fractions import Fraction

import matplotlib
import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import ftjam
from conftest import MAX_COND
from ftjam import planar as pl
from ftjam.plotting import plot_planar_ratio_map, plot_planar_robot

matplotlib.use("Agg")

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


# ------------------------------------------------------------------------------------------
# Columns and branch Jacobians
# ------------------------------------------------------------------------------------------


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


# ------------------------------------------------------------------------------------------
# The identity, the moment and the distances
# ------------------------------------------------------------------------------------------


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


# ------------------------------------------------------------------------------------------
# Regions, cells, the location search
# ------------------------------------------------------------------------------------------


def test_region_checks():
    with pytest.raises(ValueError, match="at least 3 vertices"):
        pl.check_polygon([[0, 0], [1, 0]])
    with pytest.raises(ValueError, match="convex polygon"):
        pl.check_polygon([[0, 0], [2, 0], [2, 2], [1, 0.5], [0, 2]])
    with pytest.raises(ValueError, match="nonzero area"):
        pl.check_polygon([[0, 0], [1, 1], [2, 2]])
    with pytest.raises(ValueError, match="x_min < x_max"):
        ftjam.box_region(1, 0, 0, 1)
    with pytest.raises(ValueError, match="no backup location restores it"):
        ftjam.best_location([[0, 0]], [0], [1], ftjam.box_region(0, 1, 0, 1))
    with pytest.raises(ValueError, match=r"d\[0\]"):
        ftjam.best_location([[1, 0]], [0], [0], ftjam.box_region(0, 1, 0, 1))
    with pytest.raises(ValueError, match=r"b must have shape \(1,\)"):
        ftjam.best_location([[1, 0]], [0, 1], [1], ftjam.box_region(0, 1, 0, 1))


def _random_cases(seed, K):
    rng = np.random.default_rng(seed)
    W = rng.normal(size=(K, 2))
    b = rng.normal(size=K)
    d = rng.uniform(0.2, 2.0, size=K)
    return W, b, d


@pytest.mark.parametrize("seed", range(6))
def test_cells_tile_the_region_with_constant_signs(seed):
    W, b, _ = _random_cases(seed, 4)
    region = ftjam.box_region(-1.5, 1.0, -1.0, 2.0)
    cells = ftjam.arrangement_cells(W, b, region)
    area = sum(pl._area(V) for V, _ in cells)
    assert abs(area - pl._area(region)) <= 1e-9
    for V, signs in cells:
        assert np.all(signs[None, :] * (V @ W.T + b) >= -1e-9)
        assert np.all(signs * (V.mean(axis=0) @ W.T + b) > 0)
    assert len({tuple(s) for _, s in cells}) == len(cells)


@pytest.mark.parametrize("seed", range(8))
def test_location_search_against_a_dense_grid(seed):
    K = 1 + seed % 5
    W, b, d = _random_cases(100 + seed, K)
    region = np.array([[-1.0, -1.0], [1.5, -0.5], [1.2, 1.4], [-0.8, 1.0]])
    res = ftjam.best_location(W, b, d, region)
    # a dense grid of the region's bounding box, restricted to the region
    xs = np.linspace(-1.0, 1.5, 501)
    ys = np.linspace(-1.0, 1.4, 481)
    G = np.stack(np.meshgrid(xs, ys), axis=-1).reshape(-1, 2)
    edges = np.roll(region, -1, axis=0) - region
    inside = np.all(ftjam.cross2(edges[None], G[:, None] - region[None]) >= 0, axis=1)
    values = ftjam.log_ratio_product(W, b, d, G[inside])
    grid_best = float(np.max(values))
    assert res.log_product >= grid_best - 1e-9
    assert res.upper_bound >= grid_best
    assert res.gap <= 1e-6
    # the optimum is in the region and the reported ratios are the ratios there
    assert np.all(ftjam.cross2(edges, res.A_opt - region) >= -1e-9)
    np.testing.assert_allclose(res.f_opt, np.abs(W @ res.A_opt + b) / d)
    # the grid's best is close: the grid spacing is 5e-3, the objective Lipschitz near it
    assert grid_best >= res.log_product - 0.5


@given(points2, st.floats(-1, 1), st.floats(0.1, 2))
def test_single_case_search_is_the_farthest_vertex(w, b, d):
    assume(np.linalg.norm(w) > 1e-3)
    region = ftjam.box_region(-1, 2, -0.5, 1)
    A, f = ftjam.best_location_single(w, b, d, region)
    assert f == pytest.approx(float(np.max(np.abs(region @ w + b) / d)))
    res = ftjam.best_location([w], [b], [d], region)
    assert res.log_product == pytest.approx(np.log(f), abs=1e-9)


# ------------------------------------------------------------------------------------------
# The planar 3-RRR manipulator
# ------------------------------------------------------------------------------------------

POSES = [(0.7, 0.6, 60.0), (0.6, 0.35, 0.0), (0.55, 0.45, 20.0), (0.7, 0.35, -15.0)]


@pytest.mark.parametrize("pose", POSES)
def test_3rrr_inverse_kinematics(pose):
    robot = ftjam.Planar3RRR()
    pts = robot.joint_points(pose)
    np.testing.assert_allclose(np.linalg.norm(pts[:, 1] - pts[:, 0], axis=1), robot.l1)
    np.testing.assert_allclose(np.linalg.norm(pts[:, 2] - pts[:, 1], axis=1), robot.l2)
    # the elbow mode: E_i is to the left of A_i -> C_i
    assert np.all(ftjam.cross2(pts[:, 2] - pts[:, 0], pts[:, 1] - pts[:, 0]) > 0)
    # forward kinematics from the joint angles closes the loop
    q = robot.joint_angles(pose)
    for i in range(3):
        t1, t12 = q[i, 0], q[i, 0] + q[i, 1]
        C = pts[i, 0] + robot.l1 * np.array([np.cos(t1), np.sin(t1)])
        C = C + robot.l2 * np.array([np.cos(t12), np.sin(t12)])
        np.testing.assert_allclose(C, pts[i, 2], atol=1e-12)
        assert np.isclose(np.exp(1j * q[i].sum()), np.exp(1j * np.radians(pose[2])))


@pytest.mark.parametrize("pose", POSES)
def test_3rrr_parallel_jacobian_matches_finite_differences(pose):
    """J_a^-1 maps the platform twist [omega; v_P] to the rates of the base joints."""
    robot = ftjam.Planar3RRR()
    Ja = robot.parallel_jacobian(pose)
    h = 1e-6
    twist = np.array([0.3, -0.2, 0.5])  # [omega_z (rad/s); v_x; v_y]
    step = np.array([twist[1] * h, twist[2] * h, np.degrees(twist[0] * h)])
    q0 = robot.joint_angles(pose)[:, 0]
    q1 = robot.joint_angles(np.array(pose) + step)[:, 0]
    rates = np.angle(np.exp(1j * (q1 - q0))) / h
    np.testing.assert_allclose(rates, np.linalg.solve(Ja, twist), rtol=1e-4, atol=1e-6)


def test_3rrr_rejects_bad_input():
    robot = ftjam.Planar3RRR()
    with pytest.raises(ValueError, match="unreachable for branch"):
        robot.joint_points([5.0, 5.0, 0.0])
    with pytest.raises(ValueError, match=r"pose must have shape \(3,\)"):
        robot.joint_points([0.6, 0.35])
    with pytest.raises(ValueError, match="elbow must be three entries"):
        ftjam.Planar3RRR(elbow=(1, 0, 1))
    with pytest.raises(ValueError, match="l1 must be positive"):
        ftjam.Planar3RRR(l1=-0.5)
    with pytest.raises(ValueError, match="out of range"):
        robot.failure_case(POSES[0], i=3)


def test_3rrr_jam_of_a_base_joint_gives_the_distal_link_line():
    robot = ftjam.Planar3RRR()
    for pose in POSES:
        pts = robot.joint_points(pose)
        w, b, d = robot.failure_case(pose, i=1, j=0)
        assert np.all(np.abs(pts[1, 1:] @ w + b) <= 1e-12)  # zero on E_2 and C_2
        assert abs(abs(pts[1, 0] @ w + b) - d) <= 1e-12  # d is the value at A_2


# ------------------------------------------------------------------------------------------
# Plotting
# ------------------------------------------------------------------------------------------


def test_plot_planar_ratio_map_returns_axes_and_rejects_bad_input():
    import matplotlib.pyplot as plt
    from matplotlib.axes import Axes

    W, b, d = _random_cases(3, 3)
    ax = plot_planar_ratio_map(W, b, d, (-1, 1, -1, 1), resolution=50, mark=(0.2, 0.1))
    assert isinstance(ax, Axes)
    assert ax.images[0].get_array().shape == (50, 50)
    assert {ln.get_gid() for ln in ax.lines} >= {"mark", "force line 0"}
    _, given_ax = plt.subplots()
    assert plot_planar_ratio_map(W[:1], b[:1], d[:1], (-1, 1, -1, 1), ax=given_ax) is given_ax
    with pytest.raises(ValueError, match="x_min < x_max"):
        plot_planar_ratio_map(W, b, d, (1, -1, -1, 1))
    with pytest.raises(ValueError, match="resolution must be at least 2"):
        plot_planar_ratio_map(W, b, d, (-1, 1, -1, 1), resolution=1)
    with pytest.raises(ValueError, match="ax must be a 2-D Axes"):
        plot_planar_ratio_map(W, b, d, (-1, 1, -1, 1), ax=plt.figure().add_subplot(projection="3d"))
    with pytest.raises(ValueError, match=r"W must have shape \(n, 2\)"):
        plot_planar_ratio_map(np.ones((3, 3)), b, d, (-1, 1, -1, 1))
    plt.close("all")


def test_plot_planar_robot_returns_axes_and_rejects_bad_input():
    import matplotlib.pyplot as plt
    from matplotlib.axes import Axes

    ax = plot_planar_robot(ftjam.Planar3RRR(), POSES[0], backup=(0.2, -0.2))
    assert isinstance(ax, Axes)
    assert "backup" in {ln.get_gid() for ln in ax.lines}
    with pytest.raises(ValueError, match="robot must be a Planar3RRR"):
        plot_planar_robot(ftjam.example_manipulator(), POSES[0])
    with pytest.raises(ValueError, match="unreachable"):
        plot_planar_robot(ftjam.Planar3RRR(), (3.0, 3.0, 0.0))
    plt.close("all")
