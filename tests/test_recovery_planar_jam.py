"""The planar 3-RRR after the jam (ftjam.recovery._planar_jam), checked by cross-checks."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from recovery_helpers import _M

import ftjam
from ftjam.recovery import RecoveryStatus, planar_circle_path, simulate_planar_jam

ROBOT = ftjam.Planar3RRR()
PLANAR_PATH = planar_circle_path(ROBOT, n=25)


@given(
    st.integers(0, 2),
    st.integers(1, 23),
    st.tuples(st.floats(-0.4, 1.6), st.floats(-0.4, 1.4)),
)
def test_planar_det_ratio_at_the_jam_is_a_ratio_of_distances(branch, k, Q):
    poses, times = PLANAR_PATH
    Q = np.array(Q)
    A, E, C = ROBOT.joint_points(poses[k])[branch]
    line = (C - E) / np.linalg.norm(C - E)
    dist_Q, dist_A = abs(ftjam.cross2(Q - E, line)), abs(ftjam.cross2(A - E, line))
    assume(dist_Q > 0.02 and np.linalg.norm(E - Q) > 0.02)
    sim = simulate_planar_jam(ROBOT, poses, times, branch=branch, at=times[k], point=Q)
    assert sim.followed[k]
    assert sim.det_ratio[k] == pytest.approx(dist_Q / dist_A, rel=1e-9)
    w, b, d = ftjam.planar_failure_case(ROBOT.branch_jacobians(poses[k])[branch], 0, poses[k, :2])
    assert sim.det_ratio[k] == pytest.approx(ftjam.planar_ratio(w, b, d, Q), rel=1e-9)
    jammed = sim.healthy_active_rates[k, branch]
    assert sim.backup_rate[k] == pytest.approx(jammed / sim.jam_ratio, abs=1e-9)


def test_planar_chain_keeps_its_links_and_its_rates_agree_with_finite_differences():
    poses, times = planar_circle_path(ROBOT, n=1201)
    Q = np.array([0.25, -0.05])
    sim = simulate_planar_jam(ROBOT, poses, times, at=times[400], point=Q)
    assert sim.followed.all()
    k = sim.jam_index
    A, E, C = (sim.joint_points[:, 0, n] for n in range(3))
    l1 = np.linalg.norm(E[k] - Q)
    np.testing.assert_allclose(np.linalg.norm(E[k:] - Q, axis=1), l1, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(A[k:] - Q, axis=1), np.linalg.norm(A[k] - Q))
    np.testing.assert_allclose(np.linalg.norm(C - E, axis=1), ROBOT.l2, atol=1e-12)
    np.testing.assert_allclose(C, np.array([ROBOT.platform_points(p)[0] for p in poses]))
    np.testing.assert_allclose(sim.joint_points[:, 1:], [ROBOT.joint_points(p)[1:] for p in poses])
    fd = np.gradient(sim.backup_angle, times)
    keep = np.arange(k + 2, sim.T - 2)
    np.testing.assert_allclose(fd[keep], sim.backup_rate[keep], atol=1e-5)


def test_planar_backup_on_the_force_line_is_a_singular_reconfiguration():
    poses, times = PLANAR_PATH
    A, E, C = ROBOT.joint_points(poses[6])[0]
    Q = E + 1.5 * (E - C)  # on the line of the distal link: f = 0
    sim = simulate_planar_jam(ROBOT, poses, times, at=times[6], point=Q)
    assert np.all(sim.status[6:] == RecoveryStatus.SINGULAR_RECONFIGURATION)
    assert np.isnan(sim.det_ratio[6:]).all() and abs(sim.jam_ratio) < 1e-9


def test_planar_bad_input():
    poses, times = PLANAR_PATH
    with pytest.raises(ValueError, match="the planar simulation handles the jam of the active"):
        simulate_planar_jam(ROBOT, poses, times, at=1.0, point=[0, 0], joint=1)
    with pytest.raises(ValueError, match=r"point must have shape \(2,\)"):
        simulate_planar_jam(ROBOT, poses, times, at=1.0, point=[0, 0, 0])
    bad = poses.copy()
    bad[3, 0] = 5.0
    with pytest.raises(ValueError, match="poses: pose 3 of the path: .* is unreachable"):
        simulate_planar_jam(ROBOT, bad, times, at=1.0, point=[0, 0])
    with pytest.raises(ValueError, match="robot must be a Planar3RRR"):
        simulate_planar_jam(_M, poses, times, at=1.0, point=[0, 0])


def test_the_planar_jam_does_not_depend_on_the_unit_of_length():
    """Every length of the planar 3-RRR, of the path and of the backup's point times a factor:
    the same status at every instant and the same backup angles. The singularity tests use
    ``[omega; v / L]`` with ``L`` the platform radius (without it, ``sigma_min / sigma_max``
    of a branch Jacobian in radians and lengths falls below ``SINGULAR_RCOND`` for a robot
    measured in units a million times smaller than its size)."""
    poses, times = PLANAR_PATH
    Q = np.array([0.25, -0.05])
    ref = simulate_planar_jam(ROBOT, poses, times, at=5.0, point=Q)
    for factor in (1e-3, 1e3, 0.0254, 1e6):
        robot = ftjam.Planar3RRR(
            base_side=factor * ROBOT.base_side,
            platform_radius=factor * ROBOT.platform_radius,
            l1=factor * ROBOT.l1,
            l2=factor * ROBOT.l2,
        )
        scaled = poses.copy()
        scaled[:, :2] *= factor
        sim = simulate_planar_jam(robot, scaled, times, at=5.0, point=factor * Q)
        np.testing.assert_array_equal(sim.status, ref.status, err_msg=f"x {factor:g}")
        np.testing.assert_allclose(sim.backup_angle, ref.backup_angle, atol=1e-9)
