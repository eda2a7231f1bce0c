"""The path of a jam (ftjam.recovery._path): its twists and the generated paths."""

from __future__ import annotations

import numpy as np
import pytest
from recovery_helpers import _M, MODELS, RESTORABLE, _location
from scipy.spatial.transform import Rotation

from ftjam.kinematics import platform_rotation
from ftjam.methods import max_min_method
from ftjam.recovery import REASONS, circle_path, line_path, path_twists, simulate_jam
from ftjam.study import study_location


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
    failures = default.failures()  # every instant not followed, each with its own reason
    assert len(failures) == int((~default.followed).sum())
    for _, _, status, reason in failures:
        assert reason and reason == REASONS[status]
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


def test_path_generators_refuse_bad_arguments():
    with pytest.raises(ValueError, match="n must be at least 2 instants"):
        circle_path(_M, n=1)
    with pytest.raises(ValueError, match=r"fraction must lie in \(0, 1\]"):
        line_path(_M, fraction=1.5)
    with pytest.raises(ValueError, match="duration must be a positive number of seconds"):
        line_path(_M, duration=0.0)
    with pytest.raises(ValueError, match="model must be a ParallelManipulator"):
        circle_path("6-rus")
