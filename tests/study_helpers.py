"""Shared model, locations, poses and a nearly singular pose of the tests of ftjam.study
(tests/test_study_*.py and tests/test_cli_study.py)."""

import numpy as np
import pytest

from ftjam.model import default_backup_locations, example_manipulator
from ftjam.study import sample_poses

MODEL = example_manipulator()
LOCATIONS = default_backup_locations()


@pytest.fixture(scope="module", name="poses")
def poses_fixture():
    """Six poses of the example's workspace box (a test module imports ``poses_fixture`` and
    asks for ``poses``)."""
    return sample_poses(6, seed=3)


def _nearly_singular_pose(model, target):
    """A reachable pose of the example whose branch condition number exceeds ``target``.

    Raising the platform along the central axis stretches the three arms: the branches become
    singular at the edge of the reachable height. Bisection on the condition number finds a
    reachable pose just past ``target``.
    """
    from ftjam.study import pose_conditions

    def kappa(z):
        return float(pose_conditions(model, [[0, 0, 0, 0, 0, z]])[0])

    lo, hi = 0.70, 0.70
    while model.reachable([0, 0, 0, 0, 0, hi + 0.01]):
        hi += 0.01
    hi += 0.01  # unreachable; lo is reachable with a modest condition number
    assert kappa(lo) < 100
    for _ in range(60):
        z = 0.5 * (lo + hi)
        if model.reachable([0, 0, 0, 0, 0, z]) and kappa(z) <= target:
            lo = z
        else:
            hi = z
    z = hi
    while not (model.reachable([0, 0, 0, 0, 0, z]) and kappa(z) > target):
        z = 0.5 * (lo + z)  # step back into the reachable side past the target
    return np.array([0, 0, 0, 0, 0, z]), kappa(z)
