"""The inverse kinematics: batches, unreachable poses, the pose error, the sampler, statuses."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import ftjam
import ftjam.workers
from conftest import fewer_examples
from ftjam.kinematics import IKStatus

CATALOGUE = {name: ftjam.builtin_manipulator(name) for name in ftjam.builtin_manipulators()}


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


def test_branch_singular_is_the_inverse_kinematics_test_at_its_bound():
    """sigma_min <= SINGULAR_RCOND sigma_max of the unit-free Jacobian, one or a stack (1% either
    side of the bound); the solved branches of reachable poses pass it, a branch with two equal
    columns does not."""
    from ftjam.kinematics import SINGULAR_RCOND, branch_singular

    def diag(s_max, s_min):
        return np.diag([s_max] * 5 + [s_min])

    assert branch_singular(diag(3.0, 0.99 * 3 * SINGULAR_RCOND))
    assert not branch_singular(diag(3.0, 1.01 * 3 * SINGULAR_RCOND))
    assert branch_singular(diag(1e-3, 0.99e-3 * SINGULAR_RCOND))  # relative at every scale
    assert not branch_singular(diag(1e-3, 1.01e-3 * SINGULAR_RCOND))
    model = CATALOGUE["gough-stewart"]
    poses = model.sample_poses(8, seed=3)
    Ju = ftjam.screws.unit_free_jacobian(
        model.branch_jacobians(poses), model.length_scale, model._prismatic
    )
    assert branch_singular(Ju).shape == (8, 6)
    assert not branch_singular(Ju).any()
    twin = Ju[0, 0].copy()
    twin[:, 5] = twin[:, 4]
    assert branch_singular(twin)
    assert branch_singular(np.stack([Ju[0, 0], twin])).tolist() == [False, True]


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


def test_the_blocks_of_a_large_batch_solved_in_worker_processes_equal_the_serial_solve(
    monkeypatch,
):
    """Above ``PARALLEL_IK_FROM`` poses the blocks of the inverse kinematics run in the shared
    worker processes; the joint values and statuses are those of the serial solve (the same
    function on the same blocks), and the model that travels leaves its cache behind."""
    import pickle

    import ftjam.kinematics._ik as ik

    model = ftjam.builtin_manipulator("gough-stewart")
    rng = np.random.default_rng(3)
    poses = model.home_pose + rng.uniform(-1, 1, size=(2500, 6)) * [3, 3, 3, 0.01, 0.01, 0.01]
    serial = ik.solve(model, poses)
    assert pickle.loads(pickle.dumps(model))._cache == {}
    fresh = ftjam.builtin_manipulator("gough-stewart")
    monkeypatch.setattr(ik, "PARALLEL_IK_FROM", 1000)
    monkeypatch.setattr(ik, "usable_cpus", lambda: 2)  # two workers even on one processor
    ftjam.workers.shutdown_workers()
    parallel = ik.solve(fresh, poses)
    assert ftjam.workers._STATE["size"] == 2  # the blocks went to the pool
    np.testing.assert_array_equal(parallel[1], serial[1])
    np.testing.assert_allclose(parallel[0], serial[0], rtol=0, atol=1e-13)


# -- the unit of length ---------------------------------------------------------------------


def _same_ik_in_another_unit(name, factor, poses):
    """The model in metres and with every length times ``factor``: the same decisions."""
    from units_helpers import scaled_model, scaled_poses

    model = CATALOGUE[name]
    scaled = scaled_model(name, factor)
    theta, status = model._solve(poses)
    theta_c, status_c = scaled._solve(scaled_poses(poses, factor))
    np.testing.assert_array_equal(status_c, status, err_msg=f"{name} x {factor:g}: status")
    np.testing.assert_array_equal(
        scaled.reachable(scaled_poses(poses, factor)), model.reachable(poses)
    )
    ok = status == IKStatus.OK
    prismatic = np.broadcast_to(model._prismatic, theta.shape[:-1] + (6,))[ok]
    # revolute values equal, prismatic values (lengths) scaled, to the Newton stop's rounding
    expected = np.where(prismatic, factor * theta[ok], theta[ok])
    L = scaled.length_scale
    np.testing.assert_allclose(
        np.where(prismatic, theta_c[ok] / L, theta_c[ok]),
        np.where(prismatic, expected / L, expected),
        rtol=0,
        atol=1e-9,
        err_msg=f"{name} x {factor:g}: joint values",
    )


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_the_inverse_kinematics_does_not_depend_on_the_unit_of_length(name):
    """Every length times 1e-3, 1e3 or 0.0254 (description, workspace box, poses): the same
    status per branch and pose, the same reachable mask, revolute values equal and prismatic
    values scaled. Newton's stop and the singularity test compare radians with lengths of the
    model's ``length_scale``, never with metres."""
    from units_helpers import FACTORS, box_poses

    poses = box_poses(CATALOGUE[name], 400, seed=3)  # reachable or not
    for factor in FACTORS:
        _same_ik_in_another_unit(name, factor, poses)


@fewer_examples(8)
@example(name="6-rus", exponent=-4.0)
@given(name=st.sampled_from(sorted(CATALOGUE)), exponent=st.floats(-4.0, 4.0))
def test_the_inverse_kinematics_in_any_unit(name, exponent):
    """The same for a drawn factor ``10**exponent`` of every length."""
    from units_helpers import box_poses

    _same_ik_in_another_unit(name, 10.0**exponent, box_poses(CATALOGUE[name], 60, seed=4))


def test_the_pose_error_is_a_pure_number():
    """The translation part of Newton's error is divided by the length scale: the same pose
    error in metres and in millimetres."""
    from ftjam.kinematics import pose_error

    R = Rotation.from_euler("z", 3, degrees=True).as_matrix()
    P_t, P = np.array([0.1, 0.2, 0.5]), np.array([0.1, 0.19, 0.52])
    e_m = pose_error(R, P_t, np.eye(3), P, 0.2)
    e_mm = pose_error(R, 1e3 * P_t, np.eye(3), 1e3 * P, 200.0)
    np.testing.assert_allclose(e_mm, e_m, rtol=1e-12)
    np.testing.assert_allclose(e_m[3:], (P_t - P) / 0.2, rtol=1e-12)
