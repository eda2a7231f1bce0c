"""The simulation of a jam along a path (ftjam.recovery._simulation), checked by cross-checks.

Every check compares the simulation with something it does not compute itself: eq. (12) by the
branch identity (``fault_tolerance_ratio``, the study's ``(B, d)``), the model's own inverse
kinematics, and finite differences.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given
from recovery_helpers import (
    _M,
    _POSES,
    _TIMES,
    MODELS,
    PATHS,
    RESTORABLE,
    _location,
    backup_column,
    independent_columns,
    independent_pose,
    jams,
    unit_free,
)

import ftjam
from ftjam.failure import CASE_CLASSES, RestorationRule, torque_ratios, unit_free_ratios
from ftjam.recovery import RecoveryStatus, circle_path, line_path, simulate_jam
from ftjam.study import failure_cases

# --------------------------------------------------------------------------------------
# Item 2: the checks that can fail
# --------------------------------------------------------------------------------------


@given(jams())
def test_det_ratio_at_the_jam_is_the_studys_ratio_of_that_location_and_type(jam):
    """Every model (a description with sliders among them), branch, joint, restorable location
    (on the base or a moving link, revolute or prismatic) and pose: the ratio of determinants at
    the jam is the study's ``|B a| / d`` and eq. (12) with ``c_r`` built from the location's
    link frame and the design axis, in the study's unit."""
    name, branch, joint, location, axis, k = jam
    model = MODELS[name]
    poses, times = PATHS[name]
    cases = failure_cases(model, poses[k][None], branch, location)
    i = list(model.active[branch]).index(joint)
    f = abs(cases.B[i] @ axis) / cases.d[i]
    c_r = backup_column(model, poses[k], branch, location, axis)
    J = model.branch_jacobians(poses[k])[branch]
    f_c = ftjam.fault_tolerance_ratio(J, joint, c_r)
    assert f_c == pytest.approx(f, rel=1e-9, abs=1e-12)
    assume(unit_free(f, cases.unit[i], model) > 0.05)
    sim = simulate_jam(
        model, poses, times, branch=branch, joint=joint, at=times[k], location=location, axis=axis
    )
    assert sim.jam_index == k and sim.followed[k]
    assert sim.backup_type == location.type and sim.unit == cases.unit[i]
    # by two determinants of J_a (the simulation) against the identity |B a| / d (the study)
    assert sim.det_ratio[k] == pytest.approx(f, rel=1e-9)
    assert sim.det_ratio[k] == pytest.approx(f_c, rel=1e-9)
    assert abs(sim.jam_ratio) == pytest.approx(f, rel=1e-9)
    np.testing.assert_array_equal(sim.det_ratio[:k], 1.0)
    # the backup's point and axis at the jam: the location's, carried by its link
    np.testing.assert_allclose(
        sim.backup_points[k], location.position(model, poses[k], branch), atol=1e-12
    )
    # the class of the case at the jam is the study's rule on the study's cases of that pose at
    # that axis, with the default band and with a narrow one that makes some cases marginal
    for band in ((10.0, 10.0), (1.5, 2.5)):
        rule = RestorationRule.for_model(model, *band)
        f_all = rule.ratios(cases.B, cases.d, rule.floors(cases.force, location.type), axis)
        codes = rule.classify(f_all, cases.unit, cases.pose_index, cases.n_active)
        free = unit_free_ratios(f_all, cases.unit, rule.length)
        got = sim.restoration(rule)
        assert got["class"] == CASE_CLASSES[int(codes[i])]
        assert got["speed_ratio"] == pytest.approx(1.0 / free[i], rel=1e-9)
        torque = torque_ratios(free, cases.pose_index, cases.n_active)[i]
        assert got["torque_ratio"] == pytest.approx(torque, rel=1e-9)


@given(jams())
def test_the_backup_moves_at_the_jammed_rate_over_the_signed_ratio(jam):
    name, branch, joint, location, axis, k = jam
    model = MODELS[name]
    poses, times = PATHS[name]
    J = model.branch_jacobians(poses[k])[branch]
    N = ftjam.constraint_wrench(J, joint)
    c_r = backup_column(model, poses[k], branch, location, axis)
    f_s = (N @ c_r) / (N @ J[:, joint])
    unit = ftjam.failure.ratio_unit(model.joint_types[branch][joint], location.type)
    assume(unit_free(abs(f_s), unit, model) > 0.05)
    sim = simulate_jam(
        model, poses, times, branch=branch, joint=joint, at=times[k], location=location, axis=axis
    )
    assert sim.jam_ratio == pytest.approx(f_s, rel=1e-9)
    jammed = sim.healthy_active_rates[k, sim.slot]
    assert sim.backup_rate[k] == pytest.approx(jammed / f_s, rel=1e-7, abs=1e-9)
    assert sim.active_rates[k, sim.slot] == sim.backup_rate[k]


@given(jams(moving=True))
def test_a_backup_on_a_moving_link_moves_with_it_and_turns_its_axis(jam):
    """Locations on moving links only: ``R_r != I``, the backup's point moves with its link
    before the jam (the location's link frame) and after it (the new chain reaches every pose,
    checked by the model's forward kinematics and a SciPy rotation or translation)."""
    name, branch, joint, location, axis, k = jam
    model = MODELS[name]
    poses, times = PATHS[name]
    c_r = backup_column(model, poses[k], branch, location, axis)
    J = model.branch_jacobians(poses[k])[branch]
    unit = ftjam.failure.ratio_unit(model.joint_types[branch][joint], location.type)
    assume(unit_free(ftjam.fault_tolerance_ratio(J, joint, c_r), unit, model) > 0.05)
    sim = simulate_jam(
        model, poses, times, branch=branch, joint=joint, at=times[k], location=location, axis=axis
    )
    R = location.R_r(model, poses, None, branch)
    assert np.abs(R - np.eye(3)).max() > 1e-6  # the link turns along the path
    np.testing.assert_allclose(
        sim.backup_points[:k], location.position(model, poses[:k], branch), atol=1e-12
    )
    np.testing.assert_allclose(sim.backup_axes[:k], R[:k] @ axis, atol=1e-12)
    for i in np.flatnonzero(sim.followed & (np.arange(sim.T) >= k)):
        assert np.abs(independent_pose(model, sim, i) - poses[i]).max() < 1e-8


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


@pytest.mark.parametrize("name", list(MODELS))
def test_the_jammed_joint_does_not_move_and_the_others_are_healthy(name):
    """The frozen reading is checked by forward kinematics, not by the IK that gave it: the
    readings at the jam reach the jam pose, and with the frozen reading (and the backup's
    motion) every later reading reaches its pose; the rates, with the jammed one's 0, give the
    path's twist through the columns of the configuration reached."""
    model = MODELS[name]
    poses, times = line_path(model, n=41)
    branch, joint = 1, model.active[1][-1]
    location = _location(model, RESTORABLE[name])
    sim = simulate_jam(model, poses, times, branch=branch, joint=joint, at=4.0, location=location)
    k = sim.jam_index
    q_healthy = model.inverse_kinematics(poses)
    frozen = sim.joint_values[k:, branch, joint]
    assert np.all(frozen == frozen[0])
    # the readings the branch had at the jam reach the jam pose (forward kinematics)
    reached = model.branch_forward_kinematics(branch, sim.chain.q_jam).pose
    assert np.abs(reached - sim.jam_pose).max() < 1e-9
    assert sim.chain.q_jam[joint] == frozen[0]
    # a reading off by a little would not: the check can fail
    off = sim.chain.q_jam.copy()
    off[joint] += 1e-6
    assert np.abs(model.branch_forward_kinematics(branch, off).pose - sim.jam_pose).max() > 1e-8
    # every followed instant after the jam: the frozen reading and the backup reach the pose
    after = np.flatnonzero(sim.followed & (np.arange(sim.T) >= k))
    assert after.size > 20
    for i in after:
        assert np.abs(independent_pose(model, sim, i) - poses[i]).max() < 1e-8
    # the rates: the columns of the configuration reached, the jammed one's rate 0 included
    for i in after[::5]:
        cols, c_r = independent_columns(model, sim, i)
        twist = cols @ sim.joint_rates[i, branch] + c_r * sim.backup_rate[i]
        scale = np.abs(sim.twists[i]).max()
        np.testing.assert_allclose(twist, sim.twists[i], atol=1e-9 * max(scale, 1.0))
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
    """The joint and backup rates are the derivatives of the joint values and the backup's
    angle: fourth-order central differences on a path of 501 uniform instants, which err by
    about 1e-7 of the largest rate (second-order ones on 2001 instants err by about 1e-5)."""
    model = MODELS[name]
    poses, times = circle_path(model, n=501)
    sim = simulate_jam(model, poses, times, branch=0, joint=joint, at=times[150], location=location)
    assert sim.followed.all(), sim.failures()[:3]
    h = times[1] - times[0]
    np.testing.assert_allclose(np.diff(times), h, rtol=1e-9)  # the stencil needs a uniform step

    def fd(x):
        """(x[i-2] - 8 x[i-1] + 8 x[i+1] - x[i+2]) / 12 h at every instant i (NaN at the ends)."""
        out = np.full_like(x, np.nan)
        out[2:-2] = (x[:-4] - 8.0 * x[1:-3] + 8.0 * x[3:-1] - x[4:]) / (12.0 * h)
        return out

    scale = np.abs(sim.joint_rates).max()
    # away from the ends of the splines (their end conditions) and from the switch, where the
    # rates jump: no stencil may reach across it
    jump = np.arange(sim.jam_index - 2, sim.jam_index + 2)
    keep = np.setdiff1d(np.arange(sim.T)[10:-10], jump)
    np.testing.assert_allclose(
        fd(sim.joint_values)[keep], sim.joint_rates[keep], rtol=0, atol=1e-6 * scale
    )
    np.testing.assert_allclose(
        fd(sim.backup_angle)[keep], sim.backup_rate[keep], rtol=0, atol=1e-6 * scale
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


# --------------------------------------------------------------------------------------
# The default axis
# --------------------------------------------------------------------------------------


def test_the_default_axis_is_the_combined_optimum_over_the_path():
    """The default axis is ``combine`` of the path's cases, with the cases built here from the
    branch Jacobians by an SVD (eq. 7) and eq. (9)-(10) by hand, not by the study's cases."""
    model = MODELS["paper-3rrrs"]
    poses, times = circle_path(model, n=15)
    sim = simulate_jam(model, poses, times, branch=2, joint=0, at=3.0, location="base_mid")
    loc = _location(model, "base_mid")
    B, d = [], []
    for pose in poses:
        J = model.branch_jacobians(pose)[2]
        for j in model.active[2]:
            others = np.delete(J, j, axis=1)
            N = np.linalg.svd(others.T)[2][-1]  # the wrench reciprocal to the other columns
            p = model.platform_origin(pose) - loc.position(model, pose, 2)
            B.append(N[:3] + np.cross(p, N[3:]))  # a backup on the base: R_r = I
            d.append(abs(N @ J[:, j]))
    B, d = np.array(B), np.array(d)
    expected = ftjam.combine(B, d).s_opt  # N's sign is free: the combination realigns it
    np.testing.assert_allclose(sim.axis, expected, atol=1e-9)
    assert sim.axis_source == "s_opt"
    # and another location's optimum is another axis: the check can fail
    other = simulate_jam(model, poses, times, branch=2, joint=0, at=3.0, location="A")
    assert np.abs(other.axis - sim.axis).max() > 1e-3


# --------------------------------------------------------------------------------------
# Bad input
# --------------------------------------------------------------------------------------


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


# -- the unit of length ---------------------------------------------------------------------


@pytest.mark.parametrize("name", sorted(ftjam.builtin_manipulators()))
def test_the_jam_does_not_depend_on_the_unit_of_length(name):
    """Every length times 1e-3, 1e3 or 0.0254 (the description, the path, the backup): the same
    status at every instant, the same backup angles and revolute joint values, prismatic
    values scaled. The new chain's Newton stop and its singularity tests are unit-free."""
    from units_helpers import FACTORS, scaled_model, scaled_poses

    model = ftjam.builtin_manipulator(name)  # the catalogue's description, scaled below
    poses, times = circle_path(model, n=13)
    axis = np.array([0.6, 0.0, 0.8])
    kw = dict(branch=0, joint=model.active[0][0], at=float(times[4]), axis=axis)
    ref = simulate_jam(model, poses, times, location=RESTORABLE[name], **kw)
    prismatic = model._prismatic[0]
    for factor in FACTORS:
        scaled = scaled_model(name, factor)
        sim = simulate_jam(
            scaled, scaled_poses(poses, factor), times, location=RESTORABLE[name], **kw
        )
        np.testing.assert_array_equal(sim.status, ref.status, err_msg=f"{name} x {factor:g}")
        np.testing.assert_allclose(sim.backup_angle, ref.backup_angle, atol=1e-9)
        # the condition numbers of J_a along the path are unit-free: the same in every unit
        np.testing.assert_allclose(sim.condition, ref.condition, rtol=1e-7)
        q, q_ref = sim.joint_values[:, 0], ref.joint_values[:, 0]
        np.testing.assert_allclose(
            np.where(prismatic, q / factor, q), q_ref, atol=1e-9 * max(1.0, 1 / factor)
        )
