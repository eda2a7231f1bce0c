"""The model as a whole: FK(IK(pose)) = pose, Jacobians against finite differences.

For every catalogue entry and for random descriptions: FK(IK(pose)) = pose, branch Jacobians
against finite differences of forward kinematics, the parallel Jacobian against finite
differences of the active joint values from inverse kinematics; the model's input errors.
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


@pytest.mark.parametrize("name", ["paper-3rrrs", "gough-stewart", "6-rus"])
def test_a_link_frame_is_its_branch_of_the_chains_bit_for_bit(name):
    """``link_frame`` runs the forward kinematics of one branch only; row by row it is the
    same computation as :meth:`chains` of every branch, so the frames are equal exactly, for a
    batch and for one pose, on every numbered and named link."""
    m = ftjam.builtin_manipulator(name)
    poses = m.sample_poses(12, seed=1)
    ch = m.chains(poses)
    for b in range(m.n_branches):
        for link in [*m.link_frames, *range(m.n_joints + 1)]:
            origin, R = m.link_frame(poses, link, b)
            np.testing.assert_array_equal(origin, ch.link_origins[link][:, b])
            np.testing.assert_array_equal(R, ch.link_rotations[link][:, b])
            one = m.link_frame(poses[3], link, b)
            np.testing.assert_array_equal(one[0], ch.link_origins[link][3, b])
            np.testing.assert_array_equal(one[1], ch.link_rotations[link][3, b])


@pytest.mark.parametrize(
    "old, new, takes_pose",
    [
        ("joint_angles", "inverse_kinematics", True),
        ("platform_point", "platform_origin", True),
        ("base_corners", None, False),
    ],
)
def test_the_old_names_warn_and_give_the_new_ones(old, new, takes_pose):
    model = CATALOGUE["gough-stewart"]
    poses = model.sample_poses(3, seed=1) if takes_pose else None
    with pytest.warns(DeprecationWarning, match=old):
        value = getattr(model, old)(poses) if takes_pose else getattr(model, old)()
    expected = getattr(model, new)(poses) if takes_pose else model.base_points
    np.testing.assert_array_equal(value, expected)


def test_the_platform_origin_is_the_position_of_the_pose_not_an_attachment_point():
    model = CATALOGUE["paper-3rrrs"]
    poses = model.sample_poses(4, seed=2)
    np.testing.assert_array_equal(model.platform_origin(poses), poses[:, 3:])
    assert model.platform_points(poses).shape == (4, model.n_branches, 3)


# -- the unit of length ---------------------------------------------------------------------


@pytest.mark.parametrize("name", ftjam.builtin_manipulators())
def test_the_length_scale_is_the_platform_radius_and_scales_with_the_unit(name):
    from units_helpers import FACTORS, scaled_model

    from ftjam.regions import characteristic_length

    model = ftjam.builtin_manipulator(name)
    assert model.length_scale == pytest.approx(characteristic_length(model), rel=1e-15)
    assert model.length_scale == pytest.approx(model.description.length_scale, rel=1e-15)
    for factor in FACTORS:
        scaled = scaled_model(name, factor)
        assert scaled.length_scale == pytest.approx(factor * model.length_scale, rel=1e-12)


def test_the_parallel_jacobian_in_another_unit():
    """``J_a`` of each catalogue model with every length times ``c``:
    ``diag(1, c) J_a diag(1 or 1/c)`` (velocities scale, prismatic rates scale), alone and in
    a batch, and no pose becomes singular or an actuation singularity."""
    from units_helpers import FACTORS, scaled_model, scaled_poses

    for name in ftjam.builtin_manipulators():
        model = ftjam.builtin_manipulator(name)
        poses = model.sample_poses(5, seed=2)
        Ja = model.parallel_jacobian(poses)
        act = np.concatenate([model._prismatic[i, list(a)] for i, a in enumerate(model.active)])
        for factor in FACTORS:
            scaled = scaled_model(name, factor)
            expected = Ja * np.array([1, 1, 1, factor, factor, factor])[:, None]
            expected = expected / np.where(act, factor, 1)
            got = scaled.parallel_jacobian(scaled_poses(poses, factor))
            np.testing.assert_allclose(got, expected, rtol=1e-9, atol=0)
            got = scaled.parallel_jacobian(scaled_poses(poses[0], factor))
            np.testing.assert_allclose(got, expected[0], rtol=1e-9, atol=0)
