"""Tests of ftjam.verify._cases: the seeded poses and cases, and the sampler's cap."""

from __future__ import annotations

import numpy as np
import pytest

from ftjam import verify as V


def test_baseline_poses_are_nested_and_reachable():
    from ftjam.model import example_manipulator

    P5 = V.baseline_poses(5)
    assert np.array_equal(V.baseline_poses(2), P5[:2])
    assert example_manipulator().reachable(P5).all()
    B, d = V.baseline_cases(P5[:3])
    assert B.shape == (6, 3) and d.shape == (6,) and (d > 0).all()


def test_pose_sampling_of_the_checks_gives_up_on_an_unreachable_geometry():
    """The checks draw their poses with the package's one sampler, which has a cap: a model
    that reaches no pose near the example pose raises a ValueError instead of drawing for ever."""
    from ftjam.kinematics import DRAWS_PER_REACHABLE
    from ftjam.model import example_manipulator

    model = example_manipulator()
    calls = []

    def reachable(poses):
        calls.append(len(poses))
        assert len(calls) < 1000, "the sampler has no cap"
        return np.zeros(len(poses), dtype=bool)

    model.reachable = reachable
    with pytest.raises(ValueError, match="near the example pose reachable by paper-3rrrs"):
        V.baseline_poses(3, model=model)
    assert 0 < sum(calls) <= DRAWS_PER_REACHABLE


def test_the_checks_poses_are_the_one_samplers_poses_of_the_box_around_the_example_pose():
    from ftjam.kinematics import sample_reachable
    from ftjam.model import EXAMPLE_POSE, example_manipulator

    model = example_manipulator()
    spread = np.array([10.0] * 3 + [0.03] * 3)
    box = np.add(EXAMPLE_POSE, -spread), np.add(EXAMPLE_POSE, spread)
    np.testing.assert_array_equal(
        V.baseline_poses(4, seed=3), sample_reachable(model, *box, 4, seed=3)
    )
