"""The general model: products of exponentials, Newton inverse kinematics, Jacobians.

For every catalogue entry and for random descriptions: FK(IK(pose)) = pose, branch Jacobians
against finite differences of forward kinematics, the parallel Jacobian against finite
differences of the active joint values from inverse kinematics.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import ftjam
from conftest import fewer_examples
from ftjam.kinematics import ParallelManipulator, platform_rotation, pose_from_platform

CATALOGUE = {name: ftjam.builtin_manipulator(name) for name in ftjam.builtin_manipulators()}


def _rotvec(R):
    return Rotation.from_matrix(R).as_rotvec()


def _fd_branch_jacobians(model, q, h=1e-6):
    """Central differences of forward kinematics: columns [omega; dP/dq], (nb, 6, 6)."""
    J = np.empty((model.n_branches, 6, 6))
    for k in range(6):
        qp, qm = q.copy(), q.copy()
        qp[:, k] += h
        qm[:, k] -= h
        cp, cm = model.forward_kinematics(qp), model.forward_kinematics(qm)
        for i in range(model.n_branches):
            omega = _rotvec(cp.R[i] @ cm.R[i].T) / (2 * h)
            J[i, :, k] = np.concatenate([omega, (cp.P[i] - cm.P[i]) / (2 * h)])
    return J


def _moved(pose, twist, h):
    """The pose after the platform moves by ``h`` times a twist [omega; v_P]."""
    R = platform_rotation(*pose[:3])
    R2 = Rotation.from_rotvec(h * twist[:3]).as_matrix() @ R
    return pose_from_platform(R2, pose[3:] + h * twist[3:])


def _fd_parallel_inverse(model, pose, h=1e-6):
    """Central differences of the active joint values from IK: J_a^-1, (6, 6)."""
    cols = []
    for j in range(6):
        e = np.eye(6)[j]
        qp = model.inverse_kinematics(_moved(pose, e, h))
        qm = model.inverse_kinematics(_moved(pose, e, -h))
        rates = [(qp[i, list(a)] - qm[i, list(a)]) / (2 * h) for i, a in enumerate(model.active)]
        cols.append(np.concatenate(rates))
    return np.column_stack(cols)


def _check_model(model, poses):
    q = model.inverse_kinematics(poses)
    ch = model.forward_kinematics(q)
    for i in range(model.n_branches):  # every branch reaches the same pose
        np.testing.assert_allclose(ch.pose[:, i], poses, rtol=0, atol=1e-9)
    for m in range(min(len(poses), 3)):
        J = model.branch_jacobians(poses[m])
        np.testing.assert_allclose(J, _fd_branch_jacobians(model, q[m]), rtol=0, atol=2e-7)
        Jinv = np.linalg.inv(model.parallel_jacobian(poses[m]))
        scale = np.abs(Jinv).max()
        np.testing.assert_allclose(_fd_parallel_inverse(model, poses[m]), Jinv,
                                   rtol=0, atol=2e-6 * scale)  # fmt: skip


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_catalogue_entry_kinematics(name):
    model = CATALOGUE[name]
    _check_model(model, model.sample_poses(40, seed=3))


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_home_is_the_home_configuration(name):
    model = CATALOGUE[name]
    q = model.inverse_kinematics(model.home_pose)
    np.testing.assert_allclose(q, model._home_q, atol=1e-12)
    np.testing.assert_allclose(model.forward_kinematics(q).P, [model.home_pose[3:]] * len(q),
                               atol=1e-12)  # fmt: skip


def test_gough_stewart_leg_readings_are_lengths():
    model = CATALOGUE["gough-stewart"]
    pose = model.home_pose + [4.0, -3.0, 6.0, 0.02, -0.01, 0.03]
    q = model.inverse_kinematics(pose)
    ch = model.chains(pose)
    legs = np.linalg.norm(ch.points[:, 3] - ch.points[:, 0], axis=1)  # S centre - U centre
    np.testing.assert_allclose(q[:, 2], legs, atol=1e-12)


def test_inverse_kinematics_is_the_same_in_a_batch_and_alone():
    model = CATALOGUE["6-rus"]
    poses = model.sample_poses(6, seed=1)
    q = model.inverse_kinematics(poses)
    for m in range(len(poses)):
        np.testing.assert_allclose(model.inverse_kinematics(poses[m]), q[m], atol=1e-12)


def test_unreachable_poses_are_reported_per_branch():
    model = CATALOGUE["6-rus"]  # cranks and rods of fixed length (the UPS legs have no limits)
    far = model.home_pose + [0, 0, 0, 0, 0, 2.0]
    assert not model.reachable(far)
    assert model.reachable([model.home_pose, far]).tolist() == [True, False]
    assert model.reachable(far, per_branch=True).shape == (6,)
    assert "unreachable" in model.branch_status(far)[0]
    with pytest.raises(ValueError, match=r"pose 1 of the batch: branch \d .*unreachable"):
        model.inverse_kinematics([model.home_pose, far])


def test_model_input_errors():
    model = CATALOGUE["6-rus"]
    with pytest.raises(ValueError, match="description must be a ManipulatorDescription"):
        ParallelManipulator({"name": "x"})
    with pytest.raises(ValueError, match=r"q must have shape \(\.\.\., 6, 6\)"):
        model.forward_kinematics(np.zeros((3, 6)))
    with pytest.raises(ValueError, match="link = 9 is out of range"):
        model.link_frame(model.home_pose, 9)
    with pytest.raises(ValueError, match="n must be a positive integer"):
        model.sample_poses(0)


def test_link_frames_move_rigidly_with_their_links():
    model = CATALOGUE["6-rus"]
    pose = model.home_pose + [3.0, 2.0, -4.0, 0.01, 0.02, -0.01]
    axes, points = model.joint_axes_points(pose)
    for k in range(1, 7):
        origin, R = model.link_frame(pose, k, branch=2)
        np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
    # joint k's axis is its home axis carried by link k (the link before it moves it)
    for k in range(6):
        origin, R = model.link_frame(pose, k, branch=2)
        home = model.description.branches[2]
        np.testing.assert_allclose(axes[2, k], R @ home.axes[k], atol=1e-12)
        np.testing.assert_allclose(points[2, k], origin + R @ home.points[k], atol=1e-12)


# ------------------------------------------------------------------------------------------
# Random descriptions
# ------------------------------------------------------------------------------------------


def _unit(v):
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


def _polar(r, deg, z=0.0):
    t = np.radians(deg)
    return [r * np.cos(t), r * np.sin(t), z]


def random_hexapod(kind, rb, rp, height, spread, shift, crank):
    """A symmetric-ish 6-UPS or 6-RUS description with the given dimensions."""
    P = np.array([0.0, 0.0, height])
    branches = []
    for m in range(6):
        centre = 120.0 * (m // 2)
        side = -1 if m % 2 == 0 else 1
        B = np.array(_polar(rb, centre + side * spread))
        S = P + _polar(rp, centre + side * (spread + shift))
        backups = [{"name": "A", "link": 0, "point": B.tolist()}]
        if kind == "UPS":
            u = _unit(S - B)
            a1 = _unit(np.cross([0, 0, 1], u))
            joints = [
                {"type": "U", "point": B.tolist(), "axes": [a1.tolist(),
                                                            _unit(np.cross(u, a1)).tolist()]},
                {"type": "P", "axis": u.tolist(), "active": True},
                {"type": "S", "point": S.tolist()},
            ]  # fmt: skip
        else:
            tangent = np.array(_polar(1.0, centre + side * spread + 90.0))
            C = B + crank * _unit([B[0], B[1], 0.0])
            rod = _unit(S - C)
            joints = [
                {"type": "R", "axis": tangent.tolist(), "point": B.tolist(), "active": True},
                {"type": "U", "point": C.tolist(),
                 "axes": [tangent.tolist(), _unit(np.cross(rod, tangent)).tolist()]},
                {"type": "S", "point": S.tolist(), "axes": [[0, 0, 1], [0, 1, 0], [1, 0, 0]]},
            ]  # fmt: skip
        branches.append({"joints": joints, "backups": backups})
    return {
        "name": f"random-{kind}",
        "home_pose": [0, 0, 0, 0, 0, height],
        "workspace": {
            "low": [-3, -3, -3, -0.01, -0.01, -0.01],
            "high": [3, 3, 3, 0.01, 0.01, 0.01],
        },
        "branches": branches,
    }


hexapods = st.builds(
    random_hexapod,
    st.sampled_from(["UPS", "RUS"]),
    st.floats(0.3, 0.8),
    st.floats(0.15, 0.4),
    st.floats(0.3, 0.8),
    st.floats(5.0, 25.0),
    st.floats(15.0, 40.0),
    st.floats(0.05, 0.15),
)
offsets = st.lists(
    st.tuples(*[st.floats(-3, 3)] * 3, *[st.floats(-0.01, 0.01)] * 3), min_size=2, max_size=4
)


@fewer_examples(5)
@given(hexapods, offsets)
def test_random_descriptions(data, offs):
    try:
        model = ftjam.manipulator_from_dict(data)
    except ValueError as exc:  # a random design singular at home is rejected, never used
        assert "singular at the home pose" in str(exc)
        assume(False)
    poses = model.home_pose + np.array(offs)
    assume(bool(model.reachable(poses).all()))
    try:
        model.parallel_jacobian(poses)
    except ValueError:
        assume(False)  # an actuation singularity of the random design
    _check_model(model, poses)


def test_rotation_error_of_a_half_turn_is_pi_not_zero():
    """Newton's method must see a platform turned by 180 degrees as far from its target: the
    skew part of ``R_target R^T`` vanishes at a half turn, the rotation vector does not."""
    from ftjam.kinematics import _rotation_error

    for axis in ("x", "y", "z"):
        R = Rotation.from_euler(axis, 180, degrees=True).as_matrix()
        assert np.linalg.norm(_rotation_error(R, np.eye(3))) == pytest.approx(np.pi)
    R = Rotation.from_rotvec([0.3, -0.2, 0.1]).as_matrix()
    np.testing.assert_allclose(_rotation_error(R, np.eye(3)), [0.3, -0.2, 0.1], atol=1e-12)
    np.testing.assert_allclose(_rotation_error(R, R), 0.0, atol=1e-15)


def test_sampling_an_unreachable_box_fails_fast():
    """A box that misses the workspace is refused after 1,000 draws, not ten thousand."""
    model = ftjam.example_manipulator()
    calls = []
    real = model.reachable

    def counting(poses, per_branch=False):
        calls.append(len(poses))
        return real(poses, per_branch)

    model.reachable = counting
    low = model.home_pose + [0, 0, 0, 0, 0, 1.6]
    with pytest.raises(ValueError, match="only 0 of 1000 sampled poses"):
        ftjam.kinematics.sample_reachable(model, low, low + 1.0, 5, seed=0)
    assert sum(calls) == 1000


def test_ik_status_codes_are_an_enum_with_the_old_values():
    from ftjam.kinematics import REASONS, IKStatus

    assert [int(s) for s in IKStatus] == [0, 1, 2, 3]
    assert set(REASONS) == {IKStatus.UNREACHABLE, IKStatus.SINGULAR, IKStatus.OTHER_MODE}
    assert REASONS[1] == REASONS[IKStatus.UNREACHABLE]  # the int8 codes of a status array
    m = ftjam.example_manipulator()
    far = np.array([0, 0, 0, 0, 0, 2.0])
    status = m._solve(np.array([m.home_pose, far]))[1]
    assert status.dtype == np.int8
    assert (status[0] == IKStatus.OK).all() and (status[1] == IKStatus.UNREACHABLE).all()
    assert m.branch_status(far)[0] == REASONS[status[1, 0]]
