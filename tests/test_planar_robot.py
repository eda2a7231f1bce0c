"""The planar 3-RRR manipulator (ftjam.planar._robot)."""

from __future__ import annotations

import numpy as np
import pytest

import ftjam

POSES = [(0.7, 0.6, 60.0), (0.6, 0.35, 0.0), (0.55, 0.45, 20.0), (0.7, 0.35, -15.0)]


@pytest.mark.parametrize("pose", POSES)
def test_3rrr_inverse_kinematics(pose):
    robot = ftjam.Planar3RRR()
    pts = robot.joint_points(pose)
    np.testing.assert_allclose(np.linalg.norm(pts[:, 1] - pts[:, 0], axis=1), robot.l1)
    np.testing.assert_allclose(np.linalg.norm(pts[:, 2] - pts[:, 1], axis=1), robot.l2)
    # the elbow mode: E_i is to the left of A_i -> C_i
    assert np.all(ftjam.cross2(pts[:, 2] - pts[:, 0], pts[:, 1] - pts[:, 0]) > 0)
    # forward kinematics from the joint angles closes the loop
    q = robot.joint_angles(pose)
    for i in range(3):
        t1, t12 = q[i, 0], q[i, 0] + q[i, 1]
        C = pts[i, 0] + robot.l1 * np.array([np.cos(t1), np.sin(t1)])
        C = C + robot.l2 * np.array([np.cos(t12), np.sin(t12)])
        np.testing.assert_allclose(C, pts[i, 2], atol=1e-12)
        assert np.isclose(np.exp(1j * q[i].sum()), np.exp(1j * np.radians(pose[2])))


@pytest.mark.parametrize("pose", POSES)
def test_3rrr_parallel_jacobian_matches_finite_differences(pose):
    """J_a^-1 maps the platform twist [omega; v_P] to the rates of the base joints."""
    robot = ftjam.Planar3RRR()
    Ja = robot.parallel_jacobian(pose)
    h = 1e-6
    twist = np.array([0.3, -0.2, 0.5])  # [omega_z (rad/s); v_x; v_y]
    step = np.array([twist[1] * h, twist[2] * h, np.degrees(twist[0] * h)])
    q0 = robot.joint_angles(pose)[:, 0]
    q1 = robot.joint_angles(np.array(pose) + step)[:, 0]
    rates = np.angle(np.exp(1j * (q1 - q0))) / h
    np.testing.assert_allclose(rates, np.linalg.solve(Ja, twist), rtol=1e-4, atol=1e-6)


def test_3rrr_rejects_bad_input():
    robot = ftjam.Planar3RRR()
    with pytest.raises(ValueError, match="unreachable for branch"):
        robot.joint_points([5.0, 5.0, 0.0])
    with pytest.raises(ValueError, match=r"pose must have shape \(3,\)"):
        robot.joint_points([0.6, 0.35])
    with pytest.raises(ValueError, match="elbow must be three entries"):
        ftjam.Planar3RRR(elbow=(1, 0, 1))
    with pytest.raises(ValueError, match="l1 must be positive"):
        ftjam.Planar3RRR(l1=-0.5)
    with pytest.raises(ValueError, match="out of range"):
        robot.failure_case(POSES[0], i=3)


def test_3rrr_jam_of_a_base_joint_gives_the_distal_link_line():
    robot = ftjam.Planar3RRR()
    for pose in POSES:
        pts = robot.joint_points(pose)
        w, b, d = robot.failure_case(pose, i=1, j=0)
        assert np.all(np.abs(pts[1, 1:] @ w + b) <= 1e-12)  # zero on E_2 and C_2
        assert abs(abs(pts[1, 0] @ w + b) - d) <= 1e-12  # d is the value at A_2
