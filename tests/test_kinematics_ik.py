"""The inverse kinematics: batches, unreachable poses, the pose error, the sampler, statuses."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import ftjam
import ftjam.workers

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
    assert ftjam.workers._POOL.get("size") == 2  # the blocks went to the pool
    np.testing.assert_array_equal(parallel[1], serial[1])
    np.testing.assert_allclose(parallel[0], serial[0], rtol=0, atol=1e-13)
