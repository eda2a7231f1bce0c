"""The example manipulator: inverse and forward kinematics, Jacobians, backup locations."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

import ftjam
from ftjam.model import (
    ACTIVE,
    EXAMPLE_POSE,
    LOCATION_A,
    BackupLocation,
    Geometry,
    default_backup_locations,
    example_manipulator,
    platform_rotation,
    pose_from_platform,
)
from ftjam.screws import skew

MODEL = example_manipulator()

# Poses around the example pose: angles in degrees, position in metres.
poses = st.tuples(
    st.floats(-20, 20),
    st.floats(-20, 20),
    st.floats(-30, 30),
    st.floats(-0.1, 0.1),
    st.floats(-0.1, 0.1),
    st.floats(0.3, 0.55),
).map(np.array)
elbows = st.sampled_from(["outward", "inward"])


def _rotation_about(axis, angle):
    """Rodrigues' formula: rotation by ``angle`` radians about the unit ``axis``."""
    K = skew(axis)
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def _reachable_pose(pose, model=MODEL):
    assume(bool(model.reachable(pose)))
    return pose


# ------------------------------------------------------------------------------------------
# Rotations and poses
# ------------------------------------------------------------------------------------------


@given(st.floats(-80, 80), st.floats(-80, 80), st.floats(-179, 179))
def test_platform_rotation_order_and_inverse(tx, ty, tz):
    R = platform_rotation(tx, ty, tz)
    Rx = _rotation_about([1, 0, 0], np.radians(tx))
    Ry = _rotation_about([0, 1, 0], np.radians(ty))
    Rz = _rotation_about([0, 0, 1], np.radians(tz))
    np.testing.assert_allclose(R, Rz @ Ry @ Rx, atol=1e-12)
    np.testing.assert_allclose(pose_from_platform(R, [0, 0, 0])[:3], [tx, ty, tz], atol=1e-8)


def test_platform_rotation_broadcasts_over_batches():
    angles = np.array([[0, 0, 0], [10, 20, 30], [-5, 3, 90]], float)
    R = platform_rotation(*angles.T)
    assert R.shape == (3, 3, 3)
    for k in range(3):
        np.testing.assert_allclose(R[k], platform_rotation(*angles[k]), atol=0)


# ------------------------------------------------------------------------------------------
# Inverse and forward kinematics
# ------------------------------------------------------------------------------------------


@given(poses, elbows)
def test_ik_round_trips_through_fk(pose, elbow):
    model = example_manipulator(Geometry(elbow=elbow))
    pose = _reachable_pose(pose, model)
    q = model.inverse_kinematics(pose)
    assert q.shape == (3, 6)
    sign = 1 if elbow == "outward" else -1
    assert np.all(sign * q[:, 1] > 0)
    assert np.all(np.abs(q[:, 2]) <= np.pi / 2)
    assert np.all((q[:, 4] > 0) & (q[:, 4] < np.pi))
    R = platform_rotation(*pose[:3])
    corners = model.spherical_centres(pose)
    for i in range(3):
        ch = model.branch_forward_kinematics(i, q[i])
        np.testing.assert_allclose(ch.P, pose[3:], atol=1e-12)
        np.testing.assert_allclose(ch.R, R, atol=1e-12)
        np.testing.assert_allclose(ch.pose, pose, atol=1e-9)
        np.testing.assert_allclose(ch.centre, corners[i], atol=1e-12)


@given(poses)
def test_joint_axes_satisfy_the_reading_of_figure_2(pose):
    pose = _reachable_pose(pose)
    g = MODEL.geometry
    axes, points = MODEL.joint_axes_points(pose)
    np.testing.assert_allclose(np.linalg.norm(axes, axis=-1), 1.0, atol=1e-12)
    base = MODEL.base_points
    centres = MODEL.spherical_centres(pose)
    for i in range(3):
        a, A = axes[i], points[i]
        psi = np.radians(120.0 * i)
        y_i = np.array([-np.sin(psi), np.cos(psi), 0.0])
        # joints 1 and 2 parallel to the base plane, along the branch's y axis
        np.testing.assert_allclose(a[0], y_i, atol=1e-12)
        np.testing.assert_allclose(a[1], y_i, atol=1e-12)
        np.testing.assert_allclose(A[0], base[i] + [0, 0, g.L0], atol=1e-12)
        # parallel axes L1 apart; joint 3 perpendicular to joint 2 and meeting it
        gap = A[1] - A[0]
        assert np.linalg.norm(gap - (gap @ a[0]) * a[0]) == pytest.approx(g.L1, abs=1e-12)
        assert abs(a[2] @ a[1]) < 1e-12
        np.testing.assert_allclose(A[2], A[1], atol=1e-12)
        # the forearm: perpendicular to joint 3, ending at the spherical centre
        forearm = centres[i] - A[2]
        assert np.linalg.norm(forearm) == pytest.approx(g.forearm, abs=1e-12)
        assert abs(forearm @ a[2]) < 1e-12
        np.testing.assert_allclose(A[3:], np.broadcast_to(centres[i], (3, 3)), atol=1e-12)
        # joint 4 along the forearm, joint 6 along the platform normal
        np.testing.assert_allclose(a[3], forearm / g.forearm, atol=1e-12)
        np.testing.assert_allclose(a[5], platform_rotation(*pose[:3])[:, 2], atol=1e-12)
        assert abs(np.linalg.det(a[3:])) > 1e-6


@given(poses, st.integers(0, 2))
def test_branch_jacobian_is_the_derivative_of_fk(pose, i):
    pose = _reachable_pose(pose)
    q = MODEL.inverse_kinematics(pose)[i]
    J = MODEL.branch_jacobians(pose)[i]
    base = MODEL.branch_forward_kinematics(i, q)
    h = 1e-6
    for k in range(6):
        dq = np.zeros(6)
        dq[k] = h
        plus = MODEL.branch_forward_kinematics(i, q + dq)
        minus = MODEL.branch_forward_kinematics(i, q - dq)
        v = (plus.P - minus.P) / (2 * h)
        W = (plus.R - minus.R) / (2 * h) @ base.R.T
        omega = np.array([W[2, 1], W[0, 2], W[1, 0]])
        np.testing.assert_allclose(J[:, k], np.concatenate([omega, v]), atol=1e-7)


@given(poses, st.integers(0, 2))
def test_ik_derivative_matches_the_inverse_branch_jacobian(pose, i):
    pose = _reachable_pose(pose)
    rng = np.random.default_rng(int(abs(pose[5]) * 1e6))
    twist = rng.normal(size=6)
    h = 1e-7
    R = platform_rotation(*pose[:3])
    moved = []
    for s in (1, -1):
        R_s = _rotation_about(
            twist[:3] / np.linalg.norm(twist[:3]), s * h * np.linalg.norm(twist[:3])
        )
        moved.append(pose_from_platform(R_s @ R, pose[3:] + s * h * twist[3:]))
    dq = MODEL.inverse_kinematics(moved[0])[i] - MODEL.inverse_kinematics(moved[1])[i]
    qdot = np.angle(np.exp(1j * dq)) / (2 * h)  # q4, q6 may wrap at +-pi
    J = MODEL.branch_jacobians(pose)[i]
    np.testing.assert_allclose(qdot, np.linalg.solve(J, twist), rtol=1e-5, atol=1e-5)


@given(poses)
def test_turning_the_whole_manipulator_by_120_degrees_permutes_the_branches(pose):
    pose = _reachable_pose(pose)
    Rz = platform_rotation(0, 0, 120)
    R = platform_rotation(*pose[:3])
    # the turned copy: base and platform (with its corner labels) turned by 120 degrees
    turned = pose_from_platform(Rz @ R @ Rz.T, Rz @ pose[3:])
    assume(bool(MODEL.reachable(turned)))
    q, q_turned = MODEL.inverse_kinematics(pose), MODEL.inverse_kinematics(turned)
    change = np.angle(np.exp(1j * (q_turned[[1, 2, 0]] - q)))  # angles modulo 2 pi
    np.testing.assert_allclose(change[:, :5], 0.0, atol=1e-9)
    # the platform frame turned with it, so the last wrist angle is offset by -120 degrees
    np.testing.assert_allclose(change[:, 5], -np.radians(120.0), atol=1e-9)
    dets = [np.linalg.det(MODEL.parallel_jacobian(p)) for p in (pose, turned)]
    assert dets[1] == pytest.approx(dets[0], rel=1e-8)


def test_batches_equal_single_poses_and_use_the_core():
    rng = np.random.default_rng(7)
    batch = np.column_stack(
        [
            rng.uniform(-10, 10, (40, 3)),
            rng.uniform(-0.05, 0.05, (40, 2)),
            rng.uniform(0.38, 0.46, 40),
        ]
    )
    batch = batch[MODEL.reachable(batch)]
    assert len(batch) > 30
    q = MODEL.inverse_kinematics(batch)
    Js = MODEL.branch_jacobians(batch)
    Ja = MODEL.parallel_jacobian(batch)
    axes, points = MODEL.joint_axes_points(batch)
    assert q.shape == (len(batch), 3, 6) and Js.shape == (len(batch), 3, 6, 6)
    assert axes.shape == points.shape == (len(batch), 3, 6, 3) and Ja.shape == (len(batch), 6, 6)
    for m in range(0, len(batch), 7):
        np.testing.assert_allclose(q[m], MODEL.inverse_kinematics(batch[m]), atol=1e-12)
        np.testing.assert_allclose(Ja[m], MODEL.parallel_jacobian(batch[m]), atol=1e-9)
        for i in range(3):
            core = ftjam.branch_jacobian(axes[m, i], points[m, i], batch[m, 3:])
            np.testing.assert_allclose(Js[m, i], core, atol=1e-12)
        Jinv = np.linalg.inv(Ja[m])
        twist = rng.normal(size=6)
        rates = [np.linalg.solve(Js[m, i], twist)[list(ACTIVE[i])] for i in range(3)]
        np.testing.assert_allclose(Jinv @ twist, np.concatenate(rates), atol=1e-9)
    qb = MODEL.branch_forward_kinematics(2, q[:, 2])
    np.testing.assert_allclose(qb.pose, batch, atol=1e-9)


def test_example_pose_values_of_the_reading():
    q = MODEL.inverse_kinematics(EXAMPLE_POSE)
    _, points = MODEL.joint_axes_points(EXAMPLE_POSE)
    # READING.md: joint 2 at about (-0.443, 0, 0.473); spherical centre 1 mm above P's plane
    np.testing.assert_allclose(points[0, 1], [-0.443, 0.0, 0.473], atol=1e-3)
    np.testing.assert_allclose(points[0, 3], [-0.2, 0.0, 0.417], atol=1e-12)
    assert q[0, 2] == 0.0
    inward = example_manipulator(Geometry(elbow="inward"))
    assert inward.joint_axes_points(EXAMPLE_POSE)[1][0, 1, 0] > -0.3  # the elbow turns in


# ------------------------------------------------------------------------------------------
# Errors
# ------------------------------------------------------------------------------------------


def test_unreachable_pose_names_the_branch_and_the_reason():
    with pytest.raises(ValueError, match=r"branch 0 .*unreachable: Newton's method"):
        MODEL.inverse_kinematics([0, 0, 0, 0, 0, 2.0])
    with pytest.raises(ValueError, match=r"^pose 1 of the batch: branch 0 .*unreachable"):
        MODEL.branch_jacobians([EXAMPLE_POSE, [0, 0, 0, 0, 0, 2.0]])
    # the spherical centre of branch 1 pushed sideways beyond the forearm length
    assert MODEL.reachable([0, 0, 0, 0, 0.3, 0.416], per_branch=True).tolist() == [
        False,
        True,
        True,
    ]
    far = [0, 0, 0, 0.9, 0, 0.3]
    assert not MODEL.reachable(far)
    assert MODEL.reachable([EXAMPLE_POSE, far]).tolist() == [True, False]
    assert MODEL.reachable(far, per_branch=True).shape == (3,)
    assert "unreachable" in MODEL.branch_status(far)[0]
    assert MODEL.branch_status(EXAMPLE_POSE).tolist() == ["", "", ""]


def _pose_of_branch0(q):
    """A pose built by forward kinematics of branch 0 from (nearly singular) joint angles."""
    return MODEL.branch_forward_kinematics(0, np.asarray(q, float)).pose


@pytest.mark.parametrize(
    "pose",
    [
        _pose_of_branch0((-0.3, 1e-6, 0.2, 3.0, 1.5, 3.0)),  # upper arm and forearm aligned
        _pose_of_branch0((-0.3, 2.0, np.pi / 2 - 1e-6, 3.0, 1.5, 3.0)),  # forearm along joint 2
    ],
)
def test_singular_branch_names_the_branch_and_the_reason(pose):
    with pytest.raises(ValueError, match=r"branch 0 \(1-based: 1\) of paper-3rrrs is singular: "):
        MODEL.branch_jacobians(pose)
    assert not MODEL.reachable(pose)
    assert not MODEL.reachable(pose, per_branch=True)[0]
    assert "singular" in MODEL.branch_status(pose)[0]
    with pytest.raises(ValueError, match="pose 1 of the batch: branch 0"):
        MODEL.inverse_kinematics(np.array([EXAMPLE_POSE, pose]))


def test_a_branch_that_crosses_a_singularity_is_reported_not_solved():
    # the wrist (joints 4 and 6 nearly aligned) after a half turn of the platform: reaching it
    # from the home pose takes the branch through a singularity into another working mode
    pose = _pose_of_branch0((-0.37, 2.17, 0.0, np.pi, 1e-6, 0.0))
    assert not MODEL.reachable(pose, per_branch=True)[0]
    assert MODEL.branch_status(pose)[0].startswith("another working mode")


@pytest.mark.parametrize(
    ("pose", "match"),
    [
        ([0, 0, 0, 0, 0], r"pose must have shape \(6,\)"),
        ([[0, 0, 0, 0, 0, 0.4, 1]], r"pose must have shape \(n, 6\)"),
        ([0, 0, 0, 0, np.nan, 0.4], "pose must be finite"),
        (np.zeros((0, 6)), "at least one pose"),
        ("pose", "pose must be a numeric array"),
        (np.zeros((2, 2, 6)), "pose must have shape"),
    ],
)
def test_bad_pose_shapes(pose, match):
    with pytest.raises(ValueError, match=match):
        MODEL.inverse_kinematics(pose)


def test_bad_branch_index_joint_values_link_and_geometry():
    q = MODEL.inverse_kinematics(EXAMPLE_POSE)[0]
    for bad in (3, -1, 1.5, True):
        with pytest.raises(ValueError, match="branch"):
            MODEL.branch_forward_kinematics(bad, q)
    with pytest.raises(ValueError, match=r"q must have shape \(6,\)"):
        MODEL.branch_forward_kinematics(0, q[:5])
    with pytest.raises(ValueError, match="link must be an index 0..6 or one of"):
        MODEL.link_frame(EXAMPLE_POSE, "link2")
    with pytest.raises(ValueError, match="branch = 3 is out of range"):
        LOCATION_A.p_r(MODEL, EXAMPLE_POSE, branch=3)
    with pytest.raises(ValueError, match="forearm must be a positive length"):
        Geometry(forearm=0.0)
    with pytest.raises(ValueError, match="elbow must be one of"):
        Geometry(elbow="up")
    with pytest.raises(ValueError, match="L0 must be finite"):
        Geometry(L0=np.inf)
    with pytest.raises(ValueError, match="geometry must be a Geometry"):
        example_manipulator({"b": 0.3})
    with pytest.raises(ValueError, match="link must be an index 0..6 or one of"):
        BackupLocation("X", "platform", (0, 0, 0)).p_r(MODEL, EXAMPLE_POSE)
    with pytest.raises(ValueError, match="link must be a link index >= 0"):
        BackupLocation("X", -1, (0, 0, 0))
    with pytest.raises(ValueError, match="axis_frame must be a rotation"):
        BackupLocation("X", "base", (0, 0, 0), np.diag([1.0, 1.0, -1.0]))


# ------------------------------------------------------------------------------------------
# Backup locations
# ------------------------------------------------------------------------------------------


def test_location_a_is_the_base_corner_of_each_branch():
    corners = MODEL.base_points
    np.testing.assert_allclose(corners[0], [-0.3, 0, 0], atol=1e-15)
    for i in range(3):
        np.testing.assert_allclose(LOCATION_A.position(MODEL, EXAMPLE_POSE, i), corners[i])
        np.testing.assert_allclose(
            LOCATION_A.p_r(MODEL, EXAMPLE_POSE, i), np.array(EXAMPLE_POSE[3:]) - corners[i]
        )
        np.testing.assert_allclose(LOCATION_A.R_r(MODEL, EXAMPLE_POSE, branch=i), np.eye(3))


@given(poses, st.integers(0, 2))
def test_backup_on_a_moving_link_moves_with_it(pose, i):
    pose = _reachable_pose(pose)
    g = MODEL.geometry
    locations = {loc.name: loc for loc in default_backup_locations(g)}
    _, points = MODEL.joint_axes_points(pose)
    # the far end of the upper arm is joint 2; the forearm frame's origin is joint 2 too
    np.testing.assert_allclose(locations["link1_end"].position(MODEL, pose, i), points[i, 1])
    mid = locations["forearm_mid"].position(MODEL, pose, i)
    np.testing.assert_allclose(mid, (points[i, 2] + points[i, 3]) / 2, atol=1e-12)
    for loc in locations.values():
        R = loc.R_r(MODEL, pose, branch=i)
        np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
        np.testing.assert_allclose(loc.R_r(MODEL, EXAMPLE_POSE, branch=i), np.eye(3), atol=1e-12)
    # a link-fixed direction turns by R_r: the joint-3 axis is fixed on the forearm frame
    axes0, _ = MODEL.joint_axes_points(EXAMPLE_POSE)
    axes, _ = MODEL.joint_axes_points(pose)
    R = locations["forearm_mid"].R_r(MODEL, pose, branch=i)
    np.testing.assert_allclose(R @ axes0[i, 2], axes[i, 2], atol=1e-12)
    # a batch gives the same as one pose at a time
    batch = np.array([pose, EXAMPLE_POSE])
    np.testing.assert_allclose(
        locations["link1_mid"].p_r(MODEL, batch, i)[0], locations["link1_mid"].p_r(MODEL, pose, i)
    )
    assert locations["link1_mid"].R_r(MODEL, batch, branch=i).shape == (2, 3, 3)


def test_axis_frame_expresses_axes_in_the_backup_frame():
    frame = platform_rotation(0, 0, 90)
    loc = BackupLocation("A_turned", "base", (0, 0, 0), frame)
    np.testing.assert_allclose(loc.axis_in_frame(MODEL, [0, 1, 0]), [1, 0, 0], atol=1e-15)
    np.testing.assert_allclose(loc.R_r(MODEL, [5, 0, 0, 0, 0, 0.42]), np.eye(3), atol=1e-15)


def test_default_locations_have_unique_names_on_every_link():
    locs = default_backup_locations()
    assert len({loc.name for loc in locs}) == len(locs)
    assert {loc.link for loc in locs} == {"base", "link1", "forearm"}
    assert locs[0] is LOCATION_A


@pytest.mark.parametrize("bad", [{"a": 1}, "x", np.nan])
def test_platform_rotation_rejects_bad_angles(bad):
    with pytest.raises(ValueError, match="theta_y"):
        platform_rotation(0.0, bad, 0.0)


# ------------------------------------------------------------------------------------------
# The general model against the hand-coded model it replaced
# ------------------------------------------------------------------------------------------

# Made by the hand-coded ThreeBranchManipulator at commit f4598ba, before it was removed, with
# scripts/make_model_reference.py: 1,000 seeded poses of the study's default workspace and 200
# of a wider box, the old reachability and, at the reachable poses, the old kinematics.
REFERENCE = np.load(Path(__file__).parent / "data" / "example_model_reference.npz")


def test_reachability_matches_the_old_model_on_the_workspace():
    poses, old = REFERENCE["poses"], REFERENCE["reachable"]
    new = MODEL.reachable(poses)
    inner = slice(0, 1000)  # the default workspace: the same poses are reachable
    assert np.array_equal(new[inner], old[inner])
    np.testing.assert_array_equal(
        MODEL.reachable(poses[inner], per_branch=True), REFERENCE["branch_reachable"][inner]
    )
    # the wider box: never reachable where the old model was not; where the old closed form
    # switched wrist solutions (q5 kept in (0, pi)) the new model reports another working mode
    assert not (new & ~old).any()
    for m in np.flatnonzero(old & ~new):
        assert any(s.startswith("another working mode") for s in MODEL.branch_status(poses[m]))


def test_jacobians_match_the_old_model_at_a_thousand_poses():
    ok = REFERENCE["reachable"]
    poses = REFERENCE["poses"][ok]
    same = MODEL.reachable(poses)  # all but the wrist switches of the wider box
    assert same[: int(ok[:1000].sum())].all() and same.sum() >= 1000
    J = MODEL.branch_jacobians(poses[same])
    np.testing.assert_allclose(J, REFERENCE["branch_jacobians"][same], rtol=0, atol=1e-9)
    q = MODEL.inverse_kinematics(poses[same])
    dq = (q - REFERENCE["joint_angles"][same] + np.pi) % (2 * np.pi) - np.pi
    np.testing.assert_allclose(dq, 0.0, atol=1e-9)
    # J_a inherits the branch Jacobians' agreement times its condition number
    Ja, Ja_old = MODEL.parallel_jacobian(poses[same]), REFERENCE["parallel_jacobian"][same]
    scale = np.linalg.cond(Ja_old) * np.abs(Ja_old).max(axis=(1, 2))
    assert (np.abs(Ja - Ja_old).max(axis=(1, 2)) <= 1e-12 * scale).all()


@pytest.mark.parametrize("source", ["named", "description"])
def test_backup_locations_match_the_old_model(source):
    poses = REFERENCE["poses"][REFERENCE["reachable"]][:100]
    if source == "named":
        model, locations = MODEL, default_backup_locations()
    else:  # the description's per-branch world points at home, on integer links
        model = ftjam.builtin_manipulator("paper-3rrrs")
        locations = model.backup_locations
    names = [str(n) for n in REFERENCE["location_names"]]
    assert [loc.name for loc in locations] == names
    for li, loc in enumerate(locations):
        for b in range(3):
            np.testing.assert_allclose(loc.p_r(model, poses, b), REFERENCE["p_r"][:, li, b],
                                       atol=1e-9)  # fmt: skip
            R = loc.R_r(model, poses, branch=b)
            np.testing.assert_allclose(R, REFERENCE["R_r"][:, li, b], atol=1e-9)


def test_the_workspace_is_described_once_as_the_square_it_samples():
    """One text says what the example's box samples: it is written from the box's numbers, the
    study's default workspace is that box, the catalogue's description is the text, and sampled
    poses fill the square's corners (farther from the axis than its half-side)."""
    import ftjam.catalogue
    from ftjam.model import EXAMPLE_POSE, EXAMPLE_WORKSPACE, EXAMPLE_WORKSPACE_TEXT
    from ftjam.study import DEFAULT_WORKSPACE, sample_poses

    low = np.add(EXAMPLE_POSE, EXAMPLE_WORKSPACE[0])
    high = np.add(EXAMPLE_POSE, EXAMPLE_WORKSPACE[1])
    np.testing.assert_allclose(DEFAULT_WORKSPACE.low, low, atol=1e-12)
    np.testing.assert_allclose(DEFAULT_WORKSPACE.high, high, atol=1e-12)
    xy = DEFAULT_WORKSPACE.xy
    assert f"|p_x| <= {xy:g} m, |p_y| <= {xy:g} m" in EXAMPLE_WORKSPACE_TEXT
    assert f"from -{DEFAULT_WORKSPACE.angle:g} to {DEFAULT_WORKSPACE.angle:g} degrees" in (
        EXAMPLE_WORKSPACE_TEXT
    )
    assert f"p_z from {DEFAULT_WORKSPACE.z[0]:g} m to {DEFAULT_WORKSPACE.z[1]:g} m" in (
        EXAMPLE_WORKSPACE_TEXT
    )
    model = ftjam.catalogue.builtin_manipulator("paper-3rrrs")
    assert model.description.workspace_description == EXAMPLE_WORKSPACE_TEXT
    p = sample_poses(400, seed=0)[:, 3:5]
    assert np.all(np.abs(p) <= xy) and np.hypot(p[:, 0], p[:, 1]).max() > xy
    root = Path(ftjam.__file__).resolve().parent
    sources = [root / "model.py", root / "poses.py", root / "study" / "__init__.py"]
    for path in sources:
        assert "within 0.1 m of the central axis" not in path.read_text(), path
