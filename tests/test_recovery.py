"""After the jam: the simulation of a jam along a path (ftjam.recovery), checked by cross-checks.

Every check compares the simulation with something it does not compute itself: eq. (12) by the
branch identity (``fault_tolerance_ratio``, the study's ``(B, d)``), the model's own forward
kinematics and inverse kinematics, an independent forward kinematics of the new chain (a SciPy
rotation about the backup's moved line applied to the model's chain), and finite differences.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import ftjam
from conftest import unit_vectors
from ftjam.kinematics import platform_rotation
from ftjam.methods import max_min_method
from ftjam.recovery import (
    REASONS,
    JamSimulation,
    ReconfiguredBranch,
    RecoveryStatus,
    circle_path,
    line_path,
    path_twists,
    planar_circle_path,
    simulate_jam,
    simulate_planar_jam,
)
from ftjam.study import failure_cases, study_location

MODELS = {name: ftjam.builtin_manipulator(name) for name in ftjam.builtin_manipulators()}
MODELS["paper-3rrrs"] = ftjam.example_manipulator()
#: A location of each model where the jam of branch 0 is restorable (B != 0).
RESTORABLE = {"paper-3rrrs": "A", "gough-stewart": "base_out", "6-rus": "A"}
#: Short paths (13 instants), one per model, for the properties.
PATHS = {name: circle_path(m, n=13) for name, m in MODELS.items()}


def _location(model, name):
    return next(loc for loc in model.backup_locations if loc.name == name)


def _jam_case(model, pose, branch, joint, location):
    """``(B, d)`` of the jam at ``pose`` by the study's batched identity (not the simulation)."""
    cases = failure_cases(model, pose[None], branch, location)
    k = list(model.active[branch]).index(joint)
    return cases.B[k], cases.d[k]


@st.composite
def jams(draw, names=tuple(MODELS)):
    """A model, a branch, an active joint, a restorable location, an axis and a jam instant."""
    name = draw(st.sampled_from(names))
    model = MODELS[name]
    branch = draw(st.integers(0, model.n_branches - 1))
    joint = draw(st.sampled_from(model.active[branch]))
    location = _location(model, RESTORABLE[name])
    axis = draw(unit_vectors())
    poses, times = PATHS[name]
    k = draw(st.integers(1, len(times) - 2))
    return name, branch, joint, location, axis, k


# --------------------------------------------------------------------------------------
# Item 2: the checks that can fail
# --------------------------------------------------------------------------------------


@given(jams())
def test_det_ratio_at_the_jam_is_the_ratio_of_eq_12(jam):
    name, branch, joint, location, axis, k = jam
    model = MODELS[name]
    poses, times = PATHS[name]
    B, d = _jam_case(model, poses[k], branch, joint, location)
    f = abs(B @ axis) / d
    assume(f > 0.05)
    sim = simulate_jam(
        model, poses, times, branch=branch, joint=joint, at=times[k], location=location, axis=axis
    )
    assert sim.jam_index == k and sim.followed[k]
    # by two determinants of J_a (the simulation) against the identity |B a| / d (the study)
    assert sim.det_ratio[k] == pytest.approx(f, rel=1e-9)
    # and against eq. (12) by the branch identity on the healthy branch Jacobian
    J = model.branch_jacobians(poses[k])[branch]
    a_w, A_w = sim.backup_axes[k], sim.backup_points[k]
    c_r = ftjam.revolute_column(a_w, poses[k, 3:] - A_w)
    assert sim.det_ratio[k] == pytest.approx(ftjam.fault_tolerance_ratio(J, joint, c_r), rel=1e-9)
    assert abs(sim.jam_ratio) == pytest.approx(f, rel=1e-9)
    np.testing.assert_array_equal(sim.det_ratio[:k], 1.0)


@given(jams())
def test_the_backup_turns_at_the_jammed_rate_over_the_signed_ratio(jam):
    name, branch, joint, location, axis, k = jam
    model = MODELS[name]
    poses, times = PATHS[name]
    B, d = _jam_case(model, poses[k], branch, joint, location)
    assume(abs(B @ axis) / d > 0.05)
    sim = simulate_jam(
        model, poses, times, branch=branch, joint=joint, at=times[k], location=location, axis=axis
    )
    jammed = sim.healthy_active_rates[k, sim.slot]
    scale = np.abs(sim.healthy_active_rates[k]).max()
    assert sim.backup_rate[k] == pytest.approx(jammed / sim.jam_ratio, abs=1e-9 * scale / 0.05)
    assert sim.active_rates[k, sim.slot] == sim.backup_rate[k]
    # the sign: N^T xdot is the same before and after, N^T c_r q_r = N^T c_j q_j
    J = model.branch_jacobians(poses[k])[branch]
    N = ftjam.constraint_wrench(J, joint)
    c_r = ftjam.revolute_column(sim.backup_axes[k], poses[k, 3:] - sim.backup_points[k])
    assert sim.jam_ratio == pytest.approx((N @ c_r) / (N @ J[:, joint]), rel=1e-9)


def test_the_backup_rate_follows_from_the_rate_just_before_the_jam():
    model = MODELS["gough-stewart"]
    poses, times = circle_path(model, n=801)
    k = 300
    sim = simulate_jam(model, poses, times, branch=1, joint=2, at=times[k], location="base_out")
    before = sim.active_rates[k - 1, sim.slot]  # the leg's rate one instant before the jam
    assert sim.status[k - 1] == RecoveryStatus.HEALTHY and sim.status[k] == RecoveryStatus.FOLLOWED
    dt = times[k] - times[k - 1]
    accel = np.abs(np.diff(sim.healthy_active_rates[:, sim.slot])).max() / dt
    tol = 2 * accel * dt / abs(sim.jam_ratio)  # the rate changes by at most accel dt per instant
    assert sim.backup_rate[k] == pytest.approx(before / sim.jam_ratio, abs=tol)
    assert sim.unit == "m"  # a leg force carried by a revolute backup: the ratio is a lever arm


def _independent_pose(model, sim, k):
    """The new chain's platform pose by the model's chain and a SciPy rotation (not ftjam's PoE).

    With the backup at angle ``phi``, the new chain is the healthy chain at the same readings
    followed by the rotation by ``phi`` about the backup's line, carried by the links before it.
    """
    b, loc = sim.branch, sim.location
    q = sim.joint_values[k, b]
    ch = model.branch_forward_kinematics(b, q)
    link = model.link_index(loc.link)
    home = model.branch_forward_kinematics(b, model.inverse_kinematics(model.home_pose)[b])
    # the backup's line at the home pose (the design pose), moved by the links before it
    a0, A0 = sim.axis, loc.position(model, model.home_pose, b)
    R_l = ch.link_rotations[link] @ home.link_rotations[link].T
    t_l = ch.link_origins[link] - R_l @ home.link_origins[link]
    a, A = R_l @ a0, R_l @ A0 + t_l
    turn = Rotation.from_rotvec(sim.backup_angle[k] * a)
    R = turn.as_matrix() @ ch.R
    P = A + turn.apply(ch.P - A)
    return ftjam.pose_from_platform(R, P)


@pytest.mark.parametrize(
    ("name", "location", "joint"),
    [
        ("paper-3rrrs", "A", 0),
        ("paper-3rrrs", "link1_mid", 2),
        ("paper-3rrrs", "link1_mid", 0),
        ("gough-stewart", "base_out", 2),
        ("6-rus", "crank_mid", 0),
    ],
)
def test_the_new_chain_reproduces_every_followed_pose(name, location, joint):
    model = MODELS[name]
    poses, times = circle_path(model, n=61)
    loc = _location(model, location)
    B, d = _jam_case(model, poses[20], 0, joint, loc)
    axis = B / np.linalg.norm(B)  # the single-case optimum at the jam (eq. 11)
    sim = simulate_jam(
        model, poses, times, branch=0, joint=joint, at=times[20], location=loc, axis=axis
    )
    after = np.flatnonzero(sim.followed & (np.arange(sim.T) >= sim.jam_index))
    assert after.size >= 20, sim.failures()[:3]
    # ftjam's product of exponentials of the new chain
    reached = sim.chain.pose(sim.backup_angle[after], sim.joint_values[after, 0])
    assert np.abs(reached - poses[after]).max() < 1e-9
    # an independent forward kinematics: the model's chain and a SciPy rotation
    for k in after[:: max(1, after.size // 8)]:
        assert np.abs(_independent_pose(model, sim, k) - poses[k]).max() < 1e-9
    # the backup moves (the check above is not about a chain at rest)
    assert np.ptp(sim.backup_angle[after]) > 1e-3


@pytest.mark.parametrize("name", list(MODELS))
def test_the_jammed_joint_does_not_move_and_the_others_are_healthy(name):
    model = MODELS[name]
    poses, times = line_path(model, n=41)
    branch, joint = 1, model.active[1][-1]
    sim = simulate_jam(
        model, poses, times, branch=branch, joint=joint, at=4.0, location=RESTORABLE[name]
    )
    k = sim.jam_index
    q_healthy = model.inverse_kinematics(poses)
    frozen = sim.joint_values[k:, branch, joint]
    assert np.all(frozen == frozen[0])
    # its value at the jam: the healthy reading at the pose of the time of the jam
    q_at = model.inverse_kinematics(sim.jam_pose)[branch, joint]
    assert frozen[0] == pytest.approx(q_at, abs=1e-12)
    assert np.all(sim.joint_rates[k:, branch, joint] == 0.0)
    others = [i for i in range(model.n_branches) if i != branch]
    np.testing.assert_array_equal(sim.joint_values[:, others], q_healthy[:, others])
    np.testing.assert_array_equal(sim.joint_values[:k], q_healthy[:k])
    # the jammed branch did move after the jam: its other joints differ from the healthy ones
    assert np.abs(sim.joint_values[k + 5 :, branch] - q_healthy[k + 5 :, branch]).max() > 1e-4


def test_the_jam_between_two_instants_freezes_the_joint_at_the_interpolated_pose():
    model = MODELS["paper-3rrrs"]
    poses, times = line_path(model, n=21)
    at = 0.5 * (times[7] + times[8])
    sim = simulate_jam(model, poses, times, branch=0, joint=2, at=at, location="A")
    assert sim.jam_index == 8 and sim.jam_time == at
    np.testing.assert_allclose(sim.jam_pose, 0.5 * (poses[7] + poses[8]), atol=1e-15)
    q_at = model.inverse_kinematics(sim.jam_pose)[0, 2]
    assert np.all(sim.joint_values[8:, 0, 2] == q_at)
    assert sim.backup_angle[8] != 0.0  # the path has moved on since the jam


@pytest.mark.parametrize(
    ("name", "location", "joint"),
    [("paper-3rrrs", "A", 0), ("gough-stewart", "base_out", 2), ("6-rus", "crank_mid", 0)],
)
def test_rates_agree_with_finite_differences_on_a_fine_path(name, location, joint):
    model = MODELS[name]
    poses, times = circle_path(model, n=2001)
    sim = simulate_jam(model, poses, times, branch=0, joint=joint, at=times[600], location=location)
    assert sim.followed.all(), sim.failures()[:3]
    inner = slice(10, -10)  # away from the ends of the splines (their end conditions)

    def fd(x):
        return np.gradient(x, times, axis=0)[inner]

    scale = np.abs(sim.joint_rates).max()
    jump = [sim.jam_index - 1, sim.jam_index]  # the rates jump at the switch
    keep = np.setdiff1d(np.arange(sim.T)[inner], jump) - 10
    np.testing.assert_allclose(
        fd(sim.joint_values)[keep], sim.joint_rates[inner][keep], atol=1e-5 * scale
    )
    np.testing.assert_allclose(
        fd(sim.backup_angle)[keep], sim.backup_rate[inner][keep], atol=1e-5 * scale
    )
    # the active rates are the actuated joints' rates: the backup in the jammed slot
    rates = sim.joint_rates.copy()
    rates[:, 0, joint] = np.where(
        np.arange(sim.T) >= sim.jam_index, sim.backup_rate, rates[:, 0, joint]
    )
    stacked = np.concatenate([rates[:, i, list(a)] for i, a in enumerate(model.active)], axis=1)
    np.testing.assert_allclose(sim.active_rates, stacked, atol=1e-9 * scale)


@pytest.mark.parametrize(("name", "joint"), [("paper-3rrrs", 0), ("paper-3rrrs", 2), ("6-rus", 0)])
def test_a_backup_on_the_jammed_joints_own_axis_reproduces_the_healthy_motion(name, joint):
    model = MODELS[name]
    branch = 0
    poses, times = circle_path(model, n=41)
    home = model.chains(model.home_pose)
    own = ftjam.BackupLocation("own", joint, tuple(home.points[branch, joint]))
    sim = simulate_jam(
        model,
        poses,
        times,
        branch=branch,
        joint=joint,
        at=times[10],
        location=own,
        axis=home.axes[branch, joint],
    )
    assert sim.followed.all()
    k = sim.jam_index
    assert sim.jam_ratio == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(sim.det_ratio, 1.0, atol=1e-9)
    q = model.inverse_kinematics(poses)
    others = [j for j in range(6) if j != joint]
    np.testing.assert_allclose(
        sim.joint_values[k:, branch, others], q[k:, branch, others], atol=1e-9
    )
    np.testing.assert_allclose(
        sim.backup_angle[k:], q[k:, branch, joint] - q[k, branch, joint], atol=1e-9
    )
    np.testing.assert_allclose(
        sim.backup_rate[k:], sim.healthy_active_rates[k:, sim.slot], atol=1e-9
    )
    np.testing.assert_allclose(sim.active_rates, sim.healthy_active_rates, atol=1e-9)


def test_an_axis_with_f_zero_is_a_singular_reconfiguration_not_solved():
    model = MODELS["paper-3rrrs"]
    poses, times = circle_path(model, n=21)
    B, _ = _jam_case(model, poses[5], 0, 0, _location(model, "A"))
    axis = np.cross(B, [0.3, 0.2, 0.9])  # orthogonal to B: f = |B a| / d = 0
    sim = simulate_jam(model, poses, times, branch=0, joint=0, at=times[5], location="A", axis=axis)
    assert abs(sim.jam_ratio) < 1e-12
    after = np.arange(sim.T) >= 5
    assert np.all(sim.status[after] == RecoveryStatus.SINGULAR_RECONFIGURATION)
    assert np.all(sim.status[~after] == RecoveryStatus.HEALTHY)
    assert not sim.followed[after].any() and sim.followed[~after].all()
    assert np.isnan(sim.det_ratio[after]).all() and np.isnan(sim.backup_angle[after]).all()
    assert "singular reconfiguration" in sim.reason(5) and "f = 0" in sim.reason(5)
    assert sim.reason(4) == ""
    # the other branches still have the healthy values; the jammed one has none after the jam
    assert np.isnan(sim.joint_values[after, 0]).all()
    assert np.isfinite(sim.joint_values[:, 1:]).all()


def test_a_location_on_the_line_of_the_leg_force_cannot_restore_the_jam():
    model = MODELS["gough-stewart"]
    poses, times = circle_path(model, n=11)
    with pytest.raises(ValueError, match="location 'A': no failure case of branch 0"):
        simulate_jam(model, poses, times, branch=0, joint=2, at=5.0, location="A")
    sim = simulate_jam(
        model, poses, times, branch=0, joint=2, at=5.0, location="A", axis=[0.0, 0.0, 1.0]
    )
    assert sim.status[sim.jam_index] == RecoveryStatus.SINGULAR_RECONFIGURATION


def test_an_instant_the_new_chain_cannot_reach_is_reported_with_its_reason():
    model = MODELS["paper-3rrrs"]
    poses, times = circle_path(model, n=101, fraction=1.0)
    axis = [-0.791, 0.549, 0.271]  # a poor axis: the new chain runs out of reach
    sim = simulate_jam(model, poses, times, branch=0, joint=0, at=5.0, location="A", axis=axis)
    lost = [k for k, _, s, _ in sim.failures() if s == RecoveryStatus.UNREACHABLE]
    assert lost and lost[0] > sim.jam_index
    first = lost[0]
    assert sim.reason(first).startswith("unreachable")
    assert np.isnan(sim.det_ratio[first]) and np.isnan(sim.active_rates[first]).all()
    # it did follow up to there, and its own Jacobian was nearing a singularity on the way
    assert sim.followed[sim.jam_index : first].all()
    last = first - 1

    def cond(k):
        return np.linalg.cond(sim.chain.jacobian(sim.backup_angle[k], sim.joint_values[k, 0]))

    assert cond(last) > 3 * cond(sim.jam_index)
    # from the last configuration followed, no continuation reaches the pose
    th = sim.chain.theta(sim.backup_angle[last], sim.joint_values[last, 0])
    assert sim.chain.follow(th, poses[last], poses[first]) is None


def _rows_in_service(model, sim, pose, J_new):
    """``J_a^{-1}`` of the manipulator in service, stacked here from the branch inverses."""
    inv = [np.linalg.inv(J) for J in model.branch_jacobians(pose)]
    inv[sim.branch] = None
    inv_new = np.linalg.inv(J_new)
    rows = []
    for i, act in enumerate(model.active):
        for j in act:
            if i != sim.branch:
                rows.append(inv[i][j])
            else:
                rows.append(inv_new[sim.chain.order.index(-1 if j == sim.joint else j)])
    return np.array(rows)


def test_crossing_an_actuation_singularity_is_reported():
    """The paper's s_opt over a path at A, and a jam of joint 3: J_a in service flips sign."""
    model = MODELS["paper-3rrrs"]
    poses, times = circle_path(model, n=200, fraction=0.3)
    location_A = {loc.name: loc for loc in model.backup_locations}["A"]
    paper_axis = study_location(model, poses, 0, location_A).combined.paper_s_opt
    sim = simulate_jam(
        model, poses, times, branch=0, joint=2, at=5.0, location="A", axis=paper_axis
    )
    crossed = [k for k, _, s, _ in sim.failures() if s == RecoveryStatus.ACTUATION_SINGULAR]
    assert crossed and crossed[0] > sim.jam_index
    first = crossed[0]
    assert "crossed an actuation singularity" in sim.reason(first)
    assert sim.followed[:first].all()
    # an independent computation at the first such instant: continue the new chain there and
    # stack J_a^-1 from the branch inverses; its determinant has the other sign than at the jam
    last = first - 1
    th = sim.chain.theta(sim.backup_angle[last], sim.joint_values[last, 0])
    th_new, J_new = sim.chain.follow(th, poses[last], poses[first])
    J_jam = sim.chain.kinematics(np.zeros((1, 6)))["J"][0]
    sign_jam = np.sign(np.linalg.det(_rows_in_service(model, sim, sim.jam_pose, J_jam)))
    J_new = sim.chain.kinematics(th_new[None])["J"][0]
    assert np.sign(np.linalg.det(_rows_in_service(model, sim, poses[first], J_new))) != sign_jam
    J_last = sim.chain.jacobian(sim.backup_angle[last], sim.joint_values[last, 0])
    assert np.sign(np.linalg.det(_rows_in_service(model, sim, poses[last], J_last))) == sign_jam
    # det_ratio by itself grows before the crossing: a large ratio, not a good one
    assert sim.det_ratio[last] > 10 * sim.det_ratio[sim.jam_index]
    assert sim.condition[last] > 100 * sim.condition[sim.jam_index]


def _flipped(k, make):
    """A stand-in for ``ReconfiguredBranch.follow`` that returns ``make(J)`` from call ``k`` on."""
    follow, calls = ReconfiguredBranch.follow, []

    def fake(chain, theta, start, pose):
        calls.append(1)
        th, J = follow(chain, theta, start, pose)
        return (th, make(J)) if len(calls) > k else (th, J)

    return fake


@pytest.mark.parametrize(
    ("make", "status"),
    [
        (lambda J: J * np.r_[-1, 1, 1, 1, 1, 1], RecoveryStatus.WORKING_MODE),
        (lambda J: np.column_stack([J[:, :5], J[:, 0]]), RecoveryStatus.SINGULAR),
    ],
    ids=["working-mode", "singular"],
)
def test_a_sign_change_or_a_singular_chain_is_reported_not_followed(monkeypatch, make, status):
    model = MODELS["6-rus"]
    poses, times = circle_path(model, n=21)
    monkeypatch.setattr(ReconfiguredBranch, "follow", _flipped(4, make))
    sim = simulate_jam(model, poses, times, branch=0, joint=0, at=times[10], location="A")
    k = sim.jam_index
    assert np.all(sim.status[k : k + 4] == RecoveryStatus.FOLLOWED)
    assert np.all(sim.status[k + 4 :] == status)
    assert sim.reason(k + 4) == REASONS[status] and not sim.followed[k + 4 :].any()


# --------------------------------------------------------------------------------------
# Torques, the path, the result
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize(("name", "joint"), [("paper-3rrrs", 0), ("paper-3rrrs", 2)])
def test_torques_the_backup_carries_f_times_the_jammed_share_plus_the_coupling(name, joint):
    model = MODELS[name]
    poses, times = circle_path(model, n=21)
    sim = simulate_jam(model, poses, times, branch=0, joint=joint, at=times[6], location="A")
    k = sim.jam_index
    w = np.array([0.5, -1.0, 0.2, 3.0, 1.0, -20.0])  # moment about P, then force
    before = sim.active_torques(w, healthy=True)[k]
    after = sim.active_torques(w)[k]
    other = [j for j in model.active[0] if j != joint][0]
    s_j, s_l = sim.slot, model.active[0].index(other)
    J = model.branch_jacobians(poses[k])[0]
    c_r = ftjam.revolute_column(sim.backup_axes[k], poses[k, 3:] - sim.backup_points[k])
    alpha = np.linalg.inv(J)[other] @ c_r
    assert after[s_j] == pytest.approx(sim.jam_ratio * before[s_j] + alpha * before[s_l])
    np.testing.assert_allclose(np.delete(after, s_j), np.delete(before, s_j), atol=1e-9)
    # virtual power: tau . qdot_a = w . xdot in service and before
    for tau, qd in ((after, sim.active_rates[k]), (before, sim.healthy_active_rates[k])):
        assert tau @ qd == pytest.approx(w @ sim.twists[k])


def test_torques_of_a_single_active_branch_are_f_times():
    model = MODELS["gough-stewart"]
    poses, times = circle_path(model, n=21)
    sim = simulate_jam(model, poses, times, branch=3, joint=2, at=times[8], location="base_out")
    w = np.array([1.0, 2.0, -0.5, 10.0, -5.0, -300.0])
    k = sim.jam_index
    tau_h, tau = sim.active_torques(w, healthy=True), sim.active_torques(w)
    assert tau[k, sim.slot] == pytest.approx(sim.jam_ratio * tau_h[k, sim.slot])
    with pytest.raises(ValueError, match=r"wrench must have shape \(6,\) or \(21, 6\)"):
        sim.active_torques(np.ones(5))


def test_path_twists_are_the_derivative_of_a_known_motion():
    t = np.linspace(0.0, 2.0, 401)
    w = np.array([0.3, -0.2, 0.5])  # constant angular velocity (world frame), rad/s
    R0 = Rotation.from_euler("xyz", [10.0, -5.0, 20.0], degrees=True)
    R = Rotation.from_rotvec(t[:, None] * w) * R0
    P = np.column_stack([np.sin(t), 0.1 * t**2, 0.4 + 0 * t])
    poses = np.concatenate([R.as_euler("xyz", degrees=True), P], axis=1)
    tw = path_twists(poses, t)
    inner = slice(5, -5)
    np.testing.assert_allclose(tw[inner, :3], np.broadcast_to(w, (401, 3))[inner], atol=1e-7)
    v = np.column_stack([np.cos(t), 0.2 * t, 0 * t])
    np.testing.assert_allclose(tw[inner, 3:], v[inner], atol=1e-7)
    # the Euler angles agree with the model's rotation convention
    np.testing.assert_allclose(platform_rotation(*poses[:, :3].T), R.as_matrix(), atol=1e-12)


@pytest.mark.parametrize("name", list(MODELS))
@pytest.mark.parametrize("path", [line_path, circle_path])
def test_the_generated_paths_are_reachable_and_followed_after_a_mid_path_jam(name, path):
    model = MODELS[name]
    poses, times = path(model, n=101)
    assert model.reachable(poses).all()
    joint, location = model.active[0][0], RESTORABLE[name]
    default = simulate_jam(model, poses, times, branch=0, joint=joint, at=5.0, location=location)
    assert default.axis_source == "s_opt" and default.jam_index == 50
    assert default.followed[: default.jam_index + 1].all()
    assert all(reason for *_, reason in default.failures())
    # with the max-min axis of the path's cases (every ratio kept high) the whole path is
    # followed; the default s_opt can meet the edge of the new chain's reach (the example's
    # full circle, joint 1: unreachable from t = 7.7 s)
    res = study_location(model, poses, 0, _location(model, location))
    axis = max_min_method(res.cases.B[res.restorable], res.cases.d[res.restorable]).axis
    sim = simulate_jam(
        model, poses, times, branch=0, joint=joint, at=5.0, location=location, axis=axis
    )
    assert sim.jam_index == 50
    assert sim.followed.all(), sim.failures()[:3]
    assert np.all(np.isfinite(sim.det_ratio)) and np.all(sim.det_ratio > 0)


def test_the_default_axis_is_the_combined_optimum_over_the_path():
    model = MODELS["paper-3rrrs"]
    poses, times = circle_path(model, n=15)
    sim = simulate_jam(model, poses, times, branch=2, joint=0, at=3.0, location="base_mid")
    cases = failure_cases(model, poses, 2, _location(model, "base_mid"))
    expected = ftjam.combine(cases.B, cases.d).s_opt
    np.testing.assert_allclose(sim.axis, expected, atol=1e-12)
    assert sim.axis_source == "s_opt"


def test_to_dict_is_json_ready_and_rounded():
    import json

    model = MODELS["6-rus"]
    poses, times = circle_path(model, n=11)
    sim = simulate_jam(model, poses, times, branch=0, joint=0, at=5.0, location="A")
    out = sim.to_dict()
    assert json.loads(json.dumps(out)) == out
    assert out["instants"] == 11 and out["jam_index"] == 5 and out["not_followed"] == []
    assert out["status"][:5] == ["healthy"] * 5 and out["status"][5] == "followed"
    assert all(round(x, 6) == x for x in out["det_ratio"])
    assert isinstance(sim, JamSimulation) and sim.T == 11


def test_branch_polylines_draw_the_backup_on_its_link():
    model = MODELS["paper-3rrrs"]
    poses, times = circle_path(model, n=11)
    sim = simulate_jam(model, poses, times, branch=0, joint=0, at=5.0, location="link1_mid")
    lines = sim.branch_polylines()
    assert [ln.shape for ln in lines] == [(11, 9, 3), (11, 8, 3), (11, 8, 3)]
    k = model.link_index(_location(model, "link1_mid").link)
    np.testing.assert_allclose(lines[0][:, 1 + k], sim.backup_points)
    # the platform end of every branch is its platform corner
    corners = model.platform_points(poses)
    for i, ln in enumerate(lines):
        np.testing.assert_allclose(ln[:, -1], corners[:, i], atol=1e-12)


# --------------------------------------------------------------------------------------
# Bad input
# --------------------------------------------------------------------------------------

_M = MODELS["paper-3rrrs"]
_POSES, _TIMES = circle_path(_M, n=9)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"poses": _POSES[:, :5]}, r"poses must have shape \(n, 6\)"),
        ({"poses": _POSES[:1], "times": _TIMES[:1]}, "poses must hold at least 2 instants"),
        ({"times": _TIMES[:-1]}, "times must give one time per pose"),
        ({"times": _TIMES[::-1]}, "times must increase strictly"),
        ({"poses": np.where(_POSES == _POSES[0, 0], np.nan, _POSES)}, "poses must be finite"),
        ({"at": 11.0}, r"at = 11.0 must lie within the path's times"),
        ({"at": "5"}, "at must be a time in seconds"),
        ({"branch": 3}, "branch = 3 is out of range for 3 branches"),
        ({"joint": 1}, r"joint = 1 is not an active joint of branch 0 .* \(active: \[0, 2\]\)"),
        ({"joint": 6}, "joint = 6 is out of range"),
        ({"location": "Z"}, "location 'Z' is not a backup location of paper-3rrrs"),
        ({"location": 3}, "location must be a BackupLocation or a location name"),
        ({"axis": [0.0, 0.0, 0.0]}, "axis must be a nonzero axis"),
        ({"axis": [1.0, 0.0]}, r"axis must have shape \(3,\)"),
        ({"model": "paper-3rrrs"}, "model must be a ParallelManipulator"),
    ],
)
def test_bad_input_is_refused_with_a_message_naming_the_argument(kwargs, message):
    args = {
        "model": _M,
        "poses": _POSES,
        "times": _TIMES,
        "branch": 0,
        "joint": 0,
        "at": 5.0,
        "location": "A",
    } | kwargs
    model, poses, times = args.pop("model"), args.pop("poses"), args.pop("times")
    with pytest.raises(ValueError, match=message):
        simulate_jam(model, poses, times, **args)


def test_a_path_the_healthy_manipulator_cannot_follow_is_refused():
    poses = _POSES.copy()
    poses[4, 5] = 2.0
    with pytest.raises(
        ValueError,
        match=r"poses: the healthy manipulator cannot follow the path: "
        r"pose 4 of the batch",
    ):
        simulate_jam(_M, poses, _TIMES, branch=0, joint=0, at=5.0, location="A")


def test_path_generators_refuse_bad_arguments():
    with pytest.raises(ValueError, match="n must be at least 2 instants"):
        circle_path(_M, n=1)
    with pytest.raises(ValueError, match=r"fraction must lie in \(0, 1\]"):
        line_path(_M, fraction=1.5)
    with pytest.raises(ValueError, match="duration must be a positive number of seconds"):
        line_path(_M, duration=0.0)
    with pytest.raises(ValueError, match="model must be a ParallelManipulator"):
        circle_path("6-rus")


# --------------------------------------------------------------------------------------
# The planar 3-RRR
# --------------------------------------------------------------------------------------

ROBOT = ftjam.Planar3RRR()
PLANAR_PATH = planar_circle_path(ROBOT, n=25)


@given(
    st.integers(0, 2),
    st.integers(1, 23),
    st.tuples(st.floats(-0.4, 1.6), st.floats(-0.4, 1.4)),
)
def test_planar_det_ratio_at_the_jam_is_a_ratio_of_distances(branch, k, Q):
    poses, times = PLANAR_PATH
    Q = np.array(Q)
    A, E, C = ROBOT.joint_points(poses[k])[branch]
    line = (C - E) / np.linalg.norm(C - E)
    dist_Q, dist_A = abs(ftjam.cross2(Q - E, line)), abs(ftjam.cross2(A - E, line))
    assume(dist_Q > 0.02 and np.linalg.norm(E - Q) > 0.02)
    sim = simulate_planar_jam(ROBOT, poses, times, branch=branch, at=times[k], point=Q)
    assert sim.followed[k]
    assert sim.det_ratio[k] == pytest.approx(dist_Q / dist_A, rel=1e-9)
    w, b, d = ftjam.planar_failure_case(ROBOT.branch_jacobians(poses[k])[branch], 0, poses[k, :2])
    assert sim.det_ratio[k] == pytest.approx(ftjam.planar_ratio(w, b, d, Q), rel=1e-9)
    jammed = sim.healthy_active_rates[k, branch]
    assert sim.backup_rate[k] == pytest.approx(jammed / sim.jam_ratio, abs=1e-9)


def test_planar_chain_keeps_its_links_and_its_rates_agree_with_finite_differences():
    poses, times = planar_circle_path(ROBOT, n=1201)
    Q = np.array([0.25, -0.05])
    sim = simulate_planar_jam(ROBOT, poses, times, at=times[400], point=Q)
    assert sim.followed.all()
    k = sim.jam_index
    A, E, C = (sim.joint_points[:, 0, n] for n in range(3))
    l1 = np.linalg.norm(E[k] - Q)
    np.testing.assert_allclose(np.linalg.norm(E[k:] - Q, axis=1), l1, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(A[k:] - Q, axis=1), np.linalg.norm(A[k] - Q))
    np.testing.assert_allclose(np.linalg.norm(C - E, axis=1), ROBOT.l2, atol=1e-12)
    np.testing.assert_allclose(C, np.array([ROBOT.platform_points(p)[0] for p in poses]))
    np.testing.assert_allclose(sim.joint_points[:, 1:], [ROBOT.joint_points(p)[1:] for p in poses])
    fd = np.gradient(sim.backup_angle, times)
    keep = np.arange(k + 2, sim.T - 2)
    np.testing.assert_allclose(fd[keep], sim.backup_rate[keep], atol=1e-5)


def test_planar_backup_on_the_force_line_is_a_singular_reconfiguration():
    poses, times = PLANAR_PATH
    A, E, C = ROBOT.joint_points(poses[6])[0]
    Q = E + 1.5 * (E - C)  # on the line of the distal link: f = 0
    sim = simulate_planar_jam(ROBOT, poses, times, at=times[6], point=Q)
    assert np.all(sim.status[6:] == RecoveryStatus.SINGULAR_RECONFIGURATION)
    assert np.isnan(sim.det_ratio[6:]).all() and abs(sim.jam_ratio) < 1e-9


def test_planar_bad_input():
    poses, times = PLANAR_PATH
    with pytest.raises(ValueError, match="the planar simulation handles the jam of the active"):
        simulate_planar_jam(ROBOT, poses, times, at=1.0, point=[0, 0], joint=1)
    with pytest.raises(ValueError, match=r"point must have shape \(2,\)"):
        simulate_planar_jam(ROBOT, poses, times, at=1.0, point=[0, 0, 0])
    bad = poses.copy()
    bad[3, 0] = 5.0
    with pytest.raises(ValueError, match="poses: pose 3 of the path: .* is unreachable"):
        simulate_planar_jam(ROBOT, bad, times, at=1.0, point=[0, 0])
    with pytest.raises(ValueError, match="robot must be a Planar3RRR"):
        simulate_planar_jam(_M, poses, times, at=1.0, point=[0, 0])
