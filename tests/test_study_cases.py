"""The failure cases of a branch and location over many poses, and what a nearly singular pose
does to them (the claims of COND_MAX's documentation).

The room ``ftjam.study._cases``.
"""

import numpy as np
import pytest
from study_helpers import (
    LOCATIONS,
    MODEL,
    _nearly_singular_pose,
    poses_fixture,  # noqa: F401 (the fixture ``poses``)
)

import ftjam
from ftjam.study import failure_cases, run_study


@pytest.mark.parametrize("location", LOCATIONS, ids=lambda loc: loc.name)
def test_batched_cases_equal_failure_case_pose_by_pose(poses, location):
    J = MODEL.branch_jacobians(poses)
    for branch in range(3):
        cases = failure_cases(MODEL, poses, branch, location, J=J)
        assert cases.K == 2 * len(poses)
        for k in range(cases.K):
            m, j = int(cases.pose_index[k]), int(cases.joint[k])
            pose = poses[m]
            p = location.p_r(MODEL, pose, branch)
            R = None if location.link == "base" else location.R_r(MODEL, pose, branch=branch)
            B, d = ftjam.failure_case(J[m, branch], j, p, R)
            np.testing.assert_allclose(cases.B[k], B, atol=1e-10)
            assert cases.d[k] == pytest.approx(d, rel=1e-10)


def test_cases_are_ordered_pose_by_pose_with_the_active_joints(poses):
    cases = failure_cases(MODEL, poses, 1)
    np.testing.assert_array_equal(cases.pose_index, np.repeat(np.arange(len(poses)), 2))
    np.testing.assert_array_equal(cases.joint, np.tile([0, 2], len(poses)))


def test_failure_cases_reject_bad_input(poses):
    with pytest.raises(ValueError, match="branch = 3 is out of range"):
        failure_cases(MODEL, poses, 3)
    with pytest.raises(ValueError, match="location must be a BackupLocation"):
        failure_cases(MODEL, poses, 0, "A")
    with pytest.raises(ValueError, match="poses must have shape"):
        failure_cases(MODEL, poses[:, :5], 0)
    with pytest.raises(ValueError, match="unreachable"):
        failure_cases(MODEL, [[0, 0, 0, 0, 0, 2.0]], 0)


def test_a_nearly_singular_pose_shifts_every_log_weight_alike_and_steers_nothing(poses):
    """What COND_MAX's documentation says a nearly singular pose does: its d is tiny, but d is
    common to every candidate axis and every location, so every log w_k and every location's
    log w_opt move by one constant; s_opt, the ranking and the max-min axis's worst ratio do
    not move. Only the score does."""
    from ftjam.methods import max_min_method
    from ftjam.study import COND_MAX

    bad, kappa = _nearly_singular_pose(MODEL, 2 * COND_MAX)
    kept = run_study(np.vstack([poses, bad]), branches=[0], keep_near_singular=True)
    cases = kept.results[0, "A"].cases
    at_bad = cases.pose_index == len(poses)
    assert cases.d[at_bad].min() < 0.01 * cases.d[~at_bad].min()
    assert np.linalg.norm(cases.B[at_bad], axis=1).max() < 10  # N and B stay bounded
    d_calm = np.where(at_bad, np.median(cases.d[~at_bad]), cases.d)  # as if healthy there
    near, calm = ftjam.combine(cases.B, cases.d), ftjam.combine(cases.B, d_calm)
    finite = np.isfinite(near.log_w)
    shift = near.log_w[finite] - calm.log_w[finite]
    assert np.ptp(shift) < 1e-9 * max(1.0, float(np.abs(shift).max()))
    assert shift[0] == pytest.approx(np.sum(np.log(d_calm / cases.d)), rel=1e-9)
    np.testing.assert_allclose(near.s_opt, calm.s_opt, atol=1e-12)
    assert near.log_w_opt - calm.log_w_opt > np.log(10)  # the score is what moves
    shifts = []
    # the pose's huge ratios lie outside the actuator band: restored in the paper's sense
    for name in [n for n in kept.ranking(0) if kept.results[0, n].restores_all_paper]:
        r = kept.results[0, name]
        shifts.append(r.log_w_opt - ftjam.combine(r.cases.B, d_calm).log_w_opt)
    assert len(shifts) >= 2 and np.ptp(shifts) < 1e-9 * max(1.0, abs(shifts[0]))
    with_pose = max_min_method(cases.B, cases.d)
    without_pose = max_min_method(cases.B[~at_bad], cases.d[~at_bad])
    assert with_pose.min_f == pytest.approx(without_pose.min_f, rel=1e-5)
