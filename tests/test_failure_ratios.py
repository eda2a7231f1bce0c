"""The ratio f of eq. (12): the literal determinants against the branch identity, its invariance
(frame, reference point, unit), its units (a jammed leg), the actuator's view of f, the errors,
and the one zero rule that every room applies.

The room ``ftjam.failure._ratios``.
"""

import numpy as np
import pytest
from failure_helpers import cases
from hypothesis import assume, given
from hypothesis import strategies as st

import ftjam
import ftjam.failure
from conftest import (
    MAX_COND,
    arrays,
    branch_jacobians,
    random_unit,
    rotations,
    unit_rows,
    unit_vectors,
)
from ftjam.checks import TOL


@given(cases(), unit_vectors(6))
def test_literal_ratio_equals_branch_identity(case, twist):
    Js, active, i, j, p = case
    column = twist  # any screw: a revolute backup is the special case of zero pitch
    literal = ftjam.fault_tolerance_ratio_det(Js, active, i, j, column)
    identity = ftjam.fault_tolerance_ratio(Js[i], j, column)
    # ratios at the level of TOL are rounding noise, which the determinant path may call zero
    assert literal == pytest.approx(identity, rel=1e-9, abs=10 * TOL)


@given(cases(n_branches=3), unit_vectors(), rotations, arrays(3, -2.0, 2.0))
def test_ratio_is_invariant_under_change_of_frame_and_reference_point(case, a, R, t):
    Js, active, i, j, p = case
    column = ftjam.revolute_column(a, p)
    before_det = ftjam.fault_tolerance_ratio_det(Js, active, i, j, column)
    before_id = ftjam.fault_tolerance_ratio(Js[i], j, column)
    T = ftjam.twist_transform(R, t)
    moved = [T @ J for J in Js]
    after_det = ftjam.fault_tolerance_ratio_det(moved, active, i, j, T @ column)
    after_id = ftjam.fault_tolerance_ratio(moved[i], j, T @ column)
    assert after_det == pytest.approx(before_det, rel=1e-8)
    assert after_id == pytest.approx(before_id, rel=1e-8)


def test_failure_errors():
    J = np.eye(6)
    with pytest.raises(ValueError, match="B = N\\^T C R is zero"):
        # a pure force through the backup point: N = [0; f] at p = 0
        ftjam.optimal_backup_axis([0, 0, 0, 1, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match="N must have shape"):
        ftjam.backup_row([1, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match="R must be a rotation"):
        ftjam.backup_row(np.eye(6)[0], [0, 0, 0], 2 * np.eye(3))
    with pytest.raises(ValueError, match="column must have shape"):
        ftjam.fault_tolerance_ratio(J, 0, [1, 0, 0])
    singular = J.copy()
    singular[:, 0] = singular[:, 1]
    with pytest.raises(ValueError, match="singular"):
        ftjam.fault_tolerance_ratio(singular, 2, np.ones(6))
    with pytest.raises(ValueError, match="must be an active joint"):
        ftjam.fault_tolerance_ratio_det([J, J], [[0, 1, 2], [3, 4, 5]], 0, 4, np.ones(6))
    with pytest.raises(ValueError, match="i = 2 is out of range"):
        ftjam.fault_tolerance_ratio_det([J, J], [[0, 1, 2], [3, 4, 5]], 2, 0, np.ones(6))
    with pytest.raises(ValueError, match="d must be positive"):
        ftjam.axis_ratio([1, 0, 0], 0.0, [1, 0, 0])
    with pytest.raises(ValueError, match="a must be a nonzero axis"):
        ftjam.axis_ratio([1, 0, 0], 1.0, [0, 0, 0])


def test_literal_ratio_is_zero_when_the_backup_cannot_take_over():
    J = np.eye(6)
    # backup column inside the span of the healthy columns: the restored branch is singular
    assert ftjam.fault_tolerance_ratio_det([J, J], [[0, 1, 2], [3, 4, 5]], 0, 0, J[:, 1]) == 0.0
    assert ftjam.fault_tolerance_ratio(J, 0, J[:, 1]) == 0.0


def test_non_sequence_arguments_raise_value_errors():
    with pytest.raises(ValueError, match="branch_jacobians must be a sequence"):
        ftjam.fault_tolerance_ratio_det(None, [[0]], 0, 0, np.ones(6))
    with pytest.raises(ValueError, match="active must be a sequence"):
        ftjam.fault_tolerance_ratio_det([np.eye(6)], 7, 0, 0, np.ones(6))
    with pytest.raises(ValueError, match="d must"):
        ftjam.axis_ratio([1, 0, 0], "x", [1, 0, 0])


@given(
    unit_rows(6),
    arrays((6, 3)),
    arrays((3, 3)),
    unit_vectors(),
    st.integers(0, 5),
    st.floats(min_value=1e-3, max_value=1e3),
)
def test_ratio_does_not_depend_on_the_length_unit_nor_on_the_choice_of_P(
    axes, points, P_P_other_A_r, a_r, j, scale
):
    """Corollary of the branch identity: f is a ratio of two moments of the same wrench N.

    Random revolute branches with a revolute backup: rescaling every length (points, P and the
    backup point, i.e. changing the unit) or moving the reference point P leaves f unchanged.
    """
    P, P_other, A_r = P_P_other_A_r
    J = ftjam.branch_jacobian(axes, points, P)
    assume(np.linalg.cond(J) < MAX_COND)

    def ratio(scale, P):
        Js = ftjam.branch_jacobian(axes, scale * points, scale * P)
        return ftjam.fault_tolerance_ratio(Js, j, ftjam.revolute_column(a_r, scale * (P - A_r)))

    f = ratio(1.0, P)
    assume(f > 1e-6)
    assert ratio(scale, P) == pytest.approx(f, rel=1e-7)
    assert ratio(1.0, P_other) == pytest.approx(f, rel=1e-7)
    # the literal determinants agree in the new unit too (a manipulator of this one branch)
    Js = ftjam.branch_jacobian(axes, scale * points, scale * P)
    c_r = ftjam.revolute_column(a_r, scale * (P - A_r))
    by_det = ftjam.fault_tolerance_ratio_det([Js], [list(range(6))], 0, j, c_r)
    assert by_det == pytest.approx(f, rel=1e-6)


def test_literal_ratio_of_a_large_backup_column_is_large_not_zero():
    """A well-formed backup column of large norm makes the restored branch badly scaled, not
    singular: the literal determinants give its ratio (here 1e10), as the identity does. Only a
    column in the span of the healthy ones gives 0."""
    Js = [np.eye(6), np.eye(6)]
    active = [[0, 1, 2], [3, 4, 5]]
    big = np.array([1e10, 0.0, 0.0, 0.0, 0.0, 0.0])
    f = ftjam.fault_tolerance_ratio_det(Js, active, 0, 0, big)
    assert f == pytest.approx(1e10, rel=1e-9)
    assert f == pytest.approx(ftjam.fault_tolerance_ratio(Js[0], 0, big), rel=1e-9)
    assert ftjam.fault_tolerance_ratio_det(Js, active, 0, 0, [0, 1.0, 0, 0, 0, 0]) == 0.0
    with pytest.raises(ValueError, match="column must be finite"):
        ftjam.fault_tolerance_ratio_det(Js, active, 0, 0, [np.nan, 0, 0, 0, 0, 0])


# -- ratios with units: a jammed prismatic leg and a revolute backup --------------------------


def _ups_branch(A_u, dS, dP, axes):
    """A U-P-S leg: (J, P, S, u) with J's columns [U1, U2, P, S1, S2, S3]."""
    S = A_u + dS + np.array([0.0, 0.0, 1.5])
    u = (S - A_u) / np.linalg.norm(S - A_u)
    P = dP + S
    cols = [ftjam.revolute_column(axes[k], P - A_u) for k in range(2)]
    cols.append(ftjam.prismatic_column(u))
    cols += [ftjam.revolute_column(axes[k], P - S) for k in range(2, 5)]
    return np.column_stack(cols), P, S, u


@given(arrays(3), arrays(3), arrays(3, -0.5, 0.5), unit_rows(5), arrays(3), unit_vectors())
def test_jammed_leg_ratio_is_the_lever_arm_of_the_leg_force(A_u, dS, dP, axes, A_r, a):
    """f = |a . ((S - A_r) x u)| for a U-P-S branch: a length, not a pure number."""
    J, P, S, u = _ups_branch(A_u, dS, dP, axes)
    assume(np.linalg.cond(J) < MAX_COND)
    f = ftjam.fault_tolerance_ratio(J, 2, ftjam.revolute_column(a, P - A_r))
    assert ftjam.leg_force_ratio(a, S, A_r, u) == pytest.approx(f, rel=1e-9, abs=1e-12)
    # the constraint wrench is the leg force: along u, through S
    N = ftjam.constraint_wrench(J, 2)
    np.testing.assert_allclose(np.cross(N[3:], u), 0.0, atol=1e-9)  # N = [(S - P) x F; F]
    np.testing.assert_allclose(N[:3], np.cross(S - P, N[3:]), atol=1e-9)
    # scaling every length by 1000 (metres to millimetres) scales the ratio by 1000
    J_mm = J.copy()
    J_mm[3:, [0, 1, 3, 4, 5]] *= 1000.0  # revolute columns' velocities are lengths
    f_mm = ftjam.fault_tolerance_ratio(J_mm, 2, ftjam.revolute_column(a, 1000.0 * (P - A_r)))
    # to rounding: an absolute error of about 1e-12 in metres is 1e-9 in millimetres
    assert f_mm == pytest.approx(1000.0 * f, rel=1e-8, abs=1e-8)
    assert ftjam.ratio_unit("P") == "m" and ftjam.ratio_unit("R") == "1"


def test_gough_stewart_ratio_equals_the_closed_form_at_every_location():
    from ftjam.study import failure_cases

    model = ftjam.builtin_manipulator("gough-stewart")
    poses = model.sample_poses(4, seed=5)
    J = model.branch_jacobians(poses)
    S = model.spherical_centres(poses)
    U = model.joint_axes_points(poses)[1][:, :, 0]  # the universal joint's centre
    rng = np.random.default_rng(0)
    for i in range(model.n_branches):
        (j,) = model.active[i]
        assert model.joint_types[i][j] == "P"
        for loc in model.backup_locations:
            cases = failure_cases(model, poses, i, loc, J=J)
            assert set(cases.unit) == {"m"}
            A = loc.position(model, poses, i)
            R = loc.R_r(model, poses, None, i)
            for m in range(len(poses)):
                np.testing.assert_allclose(J[m, i][:3, j], 0.0, atol=1e-12)  # prismatic
                # the leg force acts along the line through the U and S centres (reciprocal to
                # their five axes), which the prismatic axis J[3:, j] follows to the catalogue's
                # six printed digits
                u = (S[m, i] - U[m, i]) / np.linalg.norm(S[m, i] - U[m, i])
                assert abs(u @ J[m, i][3:, j]) > 1 - 1e-9
                a = random_unit(rng)  # the axis at the design pose; R turns it with its link
                closed = ftjam.leg_force_ratio(R[m] @ a, S[m, i], A[m], u)
                column = ftjam.revolute_column(R[m] @ a, poses[m, 3:] - A[m])
                f = ftjam.fault_tolerance_ratio(J[m, i], j, column)
                assert closed == pytest.approx(f, rel=1e-9, abs=1e-12)
                assert ftjam.axis_ratio(cases.B[m], cases.d[m], a) == pytest.approx(
                    f, rel=1e-9, abs=1e-12
                )


def test_ratio_unit_rejects_unknown_types():
    with pytest.raises(ValueError, match="joint types 'R' or 'P'"):
        ftjam.ratio_unit("S")


# -- the actuator's view of f -------------------------------------------------------------


@given(branch_jacobians(), st.integers(0, 5), unit_vectors(), arrays(3), arrays(6))
def test_after_the_switch_the_backup_runs_at_1_over_f_and_carries_f_times_the_torque(
    J, j, a, p, twist
):
    """For the same platform twist, the backup's rate is 1/f times the rate the jammed joint
    needed (row j of J'^{-1} is row j of J^{-1} divided by x_j, |x_j| = f), and against the
    constraint wrench N it carries f times the jammed joint's torque; the power is the same."""
    c_r = ftjam.revolute_column(a, p)
    B, d = ftjam.failure_case(J, j, p)
    f = ftjam.axis_ratio(B, d, a)
    assume(f > 1e-3)
    J_switched = ftjam.replace_column(J, j, c_r)
    assume(np.linalg.cond(J_switched) < MAX_COND)
    rates = np.linalg.solve(J, twist)  # the healthy branch, jammed joint j included
    rates_after = np.linalg.solve(J_switched, twist)  # joint j's place taken by the backup
    scale = max(1.0, float(np.abs(rates).max()), float(np.abs(rates_after).max()))
    assert abs(rates_after[j]) * f == pytest.approx(abs(rates[j]), abs=1e-8 * scale)
    # the other joints make up the rest: q'_k = q_k - (x_k / x_j) q_j, x = J^{-1} c_r
    x = np.linalg.solve(J, c_r)
    np.testing.assert_allclose(rates_after[j], rates[j] / x[j], atol=1e-8 * scale)
    others = np.arange(6) != j
    np.testing.assert_allclose(
        rates_after[others], rates[others] - x[others] / x[j] * rates[j], atol=1e-8 * scale
    )
    # by duality: the joint torques that balance the wrench N are J^T N; only the jammed joint
    # (then the backup) carries it, the healthy joints of the branch do no work against N
    N = ftjam.constraint_wrench(J, j)
    torques, torques_after = J.T @ N, J_switched.T @ N
    np.testing.assert_allclose(torques[others], 0.0, atol=1e-9)
    np.testing.assert_allclose(torques_after[others], 0.0, atol=1e-9)
    assert abs(torques_after[j]) == pytest.approx(f * abs(torques[j]), rel=1e-9, abs=1e-12)
    assert torques_after[j] * rates_after[j] == pytest.approx(
        torques[j] * rates[j], rel=1e-7, abs=1e-9 * scale
    )


def test_the_actuator_view_by_hand():
    """The book's exercise: a planar branch with joints at A1 = (0, 0), A2 = (1, 0) and
    A3 = P = (1, 1). Joint 1 jams; the constraint force runs along the line x = 1 through A2
    and A3, at distance 1 from A1 and 2 from a backup at (-1, 0): f = 2, so the backup turns at
    half the jammed joint's rate and carries twice its torque."""
    P = np.array([1.0, 1.0])
    J = np.column_stack([ftjam.planar_revolute_column(P - A) for A in ([0, 0], [1, 0], [1, 1])])
    c_r = ftjam.planar_revolute_column(P - np.array([-1.0, 0.0]))
    N = ftjam.constraint_wrench(J, 0)
    np.testing.assert_allclose(np.abs(N), [0.0, 0.0, 1.0], atol=1e-12)  # a force along y
    f = abs(N @ c_r) / abs(N @ J[:, 0])
    assert f == pytest.approx(2.0)
    twist = np.array([0.5, 0.2, -0.3])  # [omega_z, v_x, v_y] of P
    rates = np.linalg.solve(J, twist)
    rates_after = np.linalg.solve(ftjam.replace_column(J, 0, c_r), twist)
    assert rates_after[0] == pytest.approx(rates[0] / 2.0)
    assert abs(N @ c_r) == pytest.approx(2.0 * abs(N @ J[:, 0]))


# -- the one zero rule, in every room that computes a ratio --------------------------------


def test_every_room_applies_the_one_zero_rule():
    """A ratio whose ``|B_g . s|`` lies below ``TOL |B_g|`` is exactly zero wherever it is
    computed: the ratios and log weight of ``ftjam.failure``, the combination's ratio matrix
    and ``optimal_ratios``, the certified objectives and bounds of ``ftjam.maxmin``; just above
    the rule it is positive everywhere."""
    from ftjam.checks import TOL
    from ftjam.combination import optimal_ratios, ratio_matrix
    from ftjam.maxmin import log_weight_bounds, log_weight_of, worst_ratio_bounds, worst_ratio_of

    s = np.array([0.0, 0.0, 1.0])
    for eps, zero in ((0.5 * TOL, True), (2.0 * TOL, False)):
        B = np.array([[1.0, 0.0, eps], [0.0, 0.0, 2.0]])  # |B_0 . s| = eps |B_0| to rounding
        d = np.array([1.0, 0.5])
        f = ftjam.failure.axis_ratios(B, d, s)
        assert bool(f[0] == 0.0) == zero and f[1] > 0
        assert bool(ftjam.failure.log_weight(B, d, s) == -np.inf) == zero
        assert bool(optimal_ratios(B, d, s)[0] == 0.0) == zero
        assert bool(ratio_matrix(B, d, s[:, None])[0, 0] == 0.0) == zero
        assert bool(log_weight_of(B, d, s) == -np.inf) == zero
        assert bool(worst_ratio_of(B, d, s) == 0.0) == zero
        assert bool(log_weight_bounds(B, d, s[None], np.zeros(1))[0][0] == -np.inf) == zero
        assert bool(worst_ratio_bounds(B, d, s[None], np.zeros(1))[0][0] == 0.0) == zero
