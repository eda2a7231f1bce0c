"""Tests of ftjam.verify._cases: the seeded poses and cases, and the sampler's cap."""

from __future__ import annotations

import numpy as np
import pytest

from ftjam import verify as V
from ftjam.verify import _cases as VC


def test_baseline_poses_are_nested_and_reachable():
    from ftjam.model import example_manipulator

    P5 = V.baseline_poses(5)
    assert np.array_equal(V.baseline_poses(2), P5[:2])
    assert example_manipulator().reachable(P5).all()
    B, d = V.baseline_cases(P5[:3])
    assert B.shape == (6, 3) and d.shape == (6,) and (d > 0).all()


def test_pose_sampling_of_the_checks_gives_up_on_an_unreachable_geometry():
    """The checks' pose sampler has a cap: a model that reaches no pose near the example pose
    raises a ValueError instead of drawing for ever."""
    calls = []

    class Unreachable:
        name = "unreachable"

        def reachable(self, poses):
            calls.append(len(poses))
            assert len(calls) < 1000, "the sampler has no cap"
            return np.zeros(len(poses), dtype=bool)

    with pytest.raises(ValueError, match="reachable by unreachable"):
        VC._sample_poses(Unreachable(), 3, np.random.default_rng(0))
    assert sum(calls) <= VC.MAX_DRAWS_PER_POSE * 3
