"""Backup locations: generic data on a link, evaluated on any model, batched over poses."""

from __future__ import annotations

import numpy as np
import pytest

from ftjam.backups import BackupLocation
from ftjam.catalogue import builtin_manipulator
from ftjam.model import EXAMPLE_POSE, LOCATION_A, example_manipulator

MODEL = example_manipulator()


def test_a_location_is_validated_naming_the_field():
    with pytest.raises(ValueError, match="name must be a non-empty string"):
        BackupLocation("", 0)
    with pytest.raises(ValueError, match="type must be a backup joint type"):
        BackupLocation("X", 0, type="S")
    with pytest.raises(ValueError, match="link must be a link index >= 0"):
        BackupLocation("X", True)
    with pytest.raises(ValueError, match="point"):
        BackupLocation("X", 0, (0.0, 0.0))


def test_batched_over_poses_equals_pose_by_pose():
    poses = np.array([EXAMPLE_POSE, (5.0, -3.0, 2.0, 0.02, -0.01, 0.42)])
    loc = BackupLocation("mid", "link1", (0.0, 0.0, 0.2))
    for branch in range(3):
        batch = loc.p_r(MODEL, poses, branch), loc.R_r(MODEL, poses, branch=branch)
        for k, pose in enumerate(poses):
            np.testing.assert_array_equal(batch[0][k], loc.p_r(MODEL, pose, branch))
            np.testing.assert_array_equal(batch[1][k], loc.R_r(MODEL, pose, branch=branch))


def test_a_description_builds_its_locations_here():
    model = builtin_manipulator("gough-stewart")
    assert len(model.backup_locations) > 0
    assert all(isinstance(loc, BackupLocation) for loc in model.backup_locations)
    assert isinstance(LOCATION_A, BackupLocation)


@pytest.mark.parametrize("name", ["paper-3rrrs", "gough-stewart"])
def test_p_r_and_r_r_of_a_batch_are_the_two_methods_exactly(name):
    """One evaluation of the link frame gives the same ``p_r`` and ``R_r`` as the two methods,
    bit for bit, on the base (``R_r`` None: the identity) and on every moving link."""
    model = builtin_manipulator(name)
    poses = model.sample_poses(4, seed=7)
    for loc in model.backup_locations:
        for branch in (0, model.n_branches - 1):
            p, R = loc.p_r_and_R_r(model, poses, branch=branch)
            np.testing.assert_array_equal(p, loc.p_r(model, poses, branch))
            if loc.on_base(model):
                assert R is None
                np.testing.assert_array_equal(
                    loc.R_r(model, poses, branch=branch), np.tile(np.eye(3), (4, 1, 1))
                )
            else:
                np.testing.assert_array_equal(R, loc.R_r(model, poses, branch=branch))
