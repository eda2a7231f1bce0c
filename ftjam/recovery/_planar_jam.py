"""The planar 3-RRR: the jam of a base joint along a path, the simplest first view.

After the jam the jammed branch of a :class:`~ftjam.planar.Planar3RRR` is an RRR chain from
the backup's point on the base, solved in closed form (:func:`simulate_planar_jam`, a
:class:`PlanarJamSimulation`); :func:`planar_circle_path` makes a path for it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import CubicSpline

from ..checks import TOL, check_array, check_index, check_number
from ..failure import constraint_wrench
from ..jacobians import branch_jacobian
from ..planar import Planar3RRR, cross2
from ..planar._robot import _rot2  # the planar robot's rotation (one definition)
from ..screws import unit_free_inverse
from ._path import _check_instants, _check_path, _jam_instant
from ._status import RecoveryStatus, _actuation_singular, _branch_singular

__all__ = ["planar_circle_path", "PlanarJamSimulation", "simulate_planar_jam"]


def planar_circle_path(robot, n=120, duration=10.0, radius=0.08, centre=None, turn=20.0):
    """A closed path of a :class:`~ftjam.planar.Planar3RRR`: P on a circle, the platform turning.

    Parameters
    ----------
    robot : Planar3RRR
    n : int, optional
        Number of instants (at least 2).
    duration : float, optional
        Seconds for one turn.
    radius : float, optional
        Radius of P's circle, metres.
    centre : array_like, shape (2,), optional
        Centre of the circle (the centroid of the base triangle if omitted).
    turn : float, optional
        Amplitude of the platform's rotation ``phi``, degrees.

    Returns
    -------
    poses : numpy.ndarray, shape (n, 3)
        ``(x, y, phi)``: metres and degrees.
    times : numpy.ndarray, shape (n,)

    Examples
    --------
    >>> from ftjam.planar import Planar3RRR
    >>> poses, times = planar_circle_path(Planar3RRR(), n=5)
    >>> np.round(poses[1], 4).tolist()
    [0.6, 0.4264, 20.0]
    """
    if not isinstance(robot, Planar3RRR):
        raise ValueError(f"robot must be a Planar3RRR, got {type(robot).__name__}")
    n, duration = _check_instants(n, duration)
    radius = check_number(radius, "radius", "non-negative length in metres", minimum=0)
    turn = check_number(turn, "turn", "number of degrees")
    if centre is None:
        c = robot.base_points().mean(axis=0)
    else:
        c = check_array(centre, "centre", shape=(2,))
    times = np.linspace(0.0, duration, n)
    phase = 2.0 * np.pi * times / duration
    poses = np.column_stack(
        [c[0] + radius * np.cos(phase), c[1] + radius * np.sin(phase), turn * np.sin(phase)]
    )
    return poses + 0.0, times


@dataclass(frozen=True, eq=False)
class PlanarJamSimulation:
    """A jam of a base joint of a planar 3-RRR along a path (:func:`simulate_planar_jam`).

    After the jam, the jammed branch is an RRR chain from the backup's point ``Q`` on the base:
    the proximal link, the jammed joint ``A`` and the elbow ``E`` turn as one body about ``Q``,
    with the new proximal length ``|E - Q|``.

    Attributes
    ----------
    times : numpy.ndarray, shape (T,)
    poses : numpy.ndarray, shape (T, 3)
        ``(x, y, phi)``: metres and degrees.
    twists : numpy.ndarray, shape (T, 3)
        ``[omega_z; v_x; v_y]`` (radians per second, metres per second).
    joint_points : numpy.ndarray, shape (T, 3, 3, 2)
        ``[A_i, E_i, C_i]`` of every branch; after the jam ``A`` of the jammed branch is the
        jammed joint moved with the backup's link.
    backup_point : numpy.ndarray, shape (2,)
        ``Q``, on the base.
    backup_angle, backup_rate : numpy.ndarray, shape (T,)
        Radians (0 at the jam), radians per second.
    active_rates, healthy_active_rates : numpy.ndarray, shape (T, 3)
        ``J_a^{-1} xdot`` in service and of the healthy robot (the backup in the jammed slot).
    det_ratio, condition : numpy.ndarray, shape (T,)
        ``|det J_a|`` in service over the healthy one; the condition number of ``J_a``, unit-free
        (the rows of ``J_a^{-1}`` made pure numbers by the platform's radius, as in space).
    followed : numpy.ndarray of bool, shape (T,)
    status : numpy.ndarray of int, shape (T,)
        :class:`RecoveryStatus` values.
    jam_index : int
    jam_time : float
    branch, joint : int
    jam_ratio : float
        The signed ratio ``N^T c_r / N^T c_j`` at the jam.
    robot : Planar3RRR
    """

    times: np.ndarray
    poses: np.ndarray
    twists: np.ndarray
    joint_points: np.ndarray
    backup_point: np.ndarray
    backup_angle: np.ndarray
    backup_rate: np.ndarray
    active_rates: np.ndarray
    healthy_active_rates: np.ndarray
    det_ratio: np.ndarray
    condition: np.ndarray
    followed: np.ndarray
    status: np.ndarray
    jam_index: int
    jam_time: float
    branch: int
    joint: int
    jam_ratio: float
    robot: Planar3RRR = field(repr=False)

    @property
    def T(self):
        """Number of instants."""
        return self.times.shape[0]


def _planar_rows(Js, active):
    """``J_a^{-1}`` (eq. 6) of planar branch Jacobians ``Js`` (3, 3, 3)."""
    return np.vstack([np.linalg.inv(J)[list(a)] for J, a in zip(Js, active, strict=True)])


def simulate_planar_jam(robot, poses, times, *, branch=0, at, point, joint=0):
    r"""Simulate the jam of a base joint of a planar 3-RRR and a backup on the base taking over.

    The jammed branch becomes an RRR chain from the backup's point ``Q``: the body made of the
    proximal link and the frozen joint ``A`` turns about ``Q``, so the new proximal length is
    ``l_1' = |E_{jam} - Q|``, and the elbow is solved in closed form (law of cosines) on the
    side of the line ``Q C`` where it was at the jam (the continuation of the jam
    configuration). In the plane the ratio of eq. (12) is a ratio of distances to the line of
    the constraint force, the line ``E C`` of the distal link:

    .. math::

        f = \frac{\operatorname{dist}(Q, EC)}{\operatorname{dist}(A, EC)} .

    Parameters
    ----------
    robot : Planar3RRR
        With the base joints active (the default).
    poses : array_like, shape (T, 3)
        ``(x, y, phi)``: metres and degrees; the healthy robot must reach each.
    times : array_like, shape (T,)
        Strictly increasing, seconds.
    branch : int, optional
        0-based branch of the jam.
    at : float
        The time of the jam, within the path's times.
    point : array_like, shape (2,)
        The backup's point ``Q`` on the base, metres.
    joint : int, optional
        The jammed joint: the base joint 0 (the only one this simulation handles).

    Returns
    -------
    PlanarJamSimulation

    Raises
    ------
    ValueError
        On malformed input, a joint other than the active base joint, a pose the healthy robot
        cannot reach, or a backup point at the elbow.

    Examples
    --------
    >>> from ftjam.planar import Planar3RRR
    >>> robot = Planar3RRR()
    >>> poses, times = planar_circle_path(robot, n=25)
    >>> sim = simulate_planar_jam(robot, poses, times, at=5.0, point=[0.25, -0.05])
    >>> bool(sim.followed.all()), round(float(sim.det_ratio[sim.jam_index]), 4)
    (True, 0.71)
    """
    if not isinstance(robot, Planar3RRR):
        raise ValueError(f"robot must be a Planar3RRR, got {type(robot).__name__}")
    poses, times = _check_path(poses, times, dim=3)
    T = poses.shape[0]
    branch = check_index(branch, 3, "branch", of="branches")
    joint = check_index(joint, 3, "joint")
    if joint != 0 or tuple(robot.active[branch]) != (0,):
        raise ValueError(
            f"joint = {joint}: the planar simulation handles the jam of the active base joint 0 "
            f"(branch {branch} has active joints {list(robot.active[branch])})"
        )
    Q = check_array(point, "point", shape=(2,))
    jam_index, at, jam_pose = _jam_instant(times, poses, at)
    pts = np.empty((T, 3, 3, 2))
    for k in range(T):
        try:
            pts[k] = robot.joint_points(poses[k])
        except ValueError as exc:
            raise ValueError(f"poses: pose {k} of the path: {exc}") from None
    P = poses[:, :2]
    Js = np.array(
        [[branch_jacobian([1, 1, 1], pts[k, i], P[k]) for i in range(3)] for k in range(T)]
    )
    rows_h = np.stack([_planar_rows(Js[k], robot.active) for k in range(T)])
    # the singularity tests on unit-free matrices: twist [omega; v / L], L the platform radius
    L = float(robot.platform_radius)
    bad = np.flatnonzero(_actuation_singular(rows_h, L, angular=1))
    if bad.size:
        k = int(bad[0])
        raise ValueError(f"poses: pose {k} of the path is an actuation singularity of the robot")
    phi = np.radians(poses[:, 2])
    omega = CubicSpline(times, phi)(times, 1)
    twists = np.column_stack([omega, CubicSpline(times, P, axis=0)(times, 1)])
    active_h = np.einsum("tij,tj->ti", rows_h, twists)
    A0, E0, C0 = robot.joint_points(jam_pose)[branch]
    l1 = float(np.linalg.norm(E0 - Q))
    if l1 <= TOL * robot.base_side:
        raise ValueError(f"point {Q.tolist()} is the elbow at the jam: the backup has no link")
    side = np.sign(cross2(E0 - Q, C0 - Q))
    J_jam = branch_jacobian([1, 1, 1], [A0, E0, C0], jam_pose[:2])
    N = constraint_wrench(J_jam, 0)
    c_r = branch_jacobian([1], [Q], jam_pose[:2])[:, 0]
    jam_ratio = float(N @ c_r) / float(N @ J_jam[:, 0])

    status = np.where(np.arange(T) < jam_index, RecoveryStatus.HEALTHY, 0).astype(np.int8)
    backup_angle = np.zeros(T)
    backup_rate = np.zeros(T)
    active_rates = active_h.copy()
    det_ratio = np.ones(T)
    condition = np.linalg.cond(unit_free_inverse(rows_h, L, angular=1))
    J0 = branch_jacobian([1, 1, 1], [Q, E0, C0], jam_pose[:2])
    angle0 = math.atan2(*(E0 - Q)[::-1])
    pts_jam = robot.joint_points(jam_pose)
    J_all = [branch_jacobian([1, 1, 1], pts_jam[i], jam_pose[:2]) for i in range(3)]
    rows_jam = _planar_rows(J_all, robot.active)
    l2 = float(robot.l2)
    if _branch_singular(J0, L, angular=1):
        status[jam_index:] = RecoveryStatus.SINGULAR_RECONFIGURATION
    else:
        sign0 = np.sign(np.linalg.det(J0))
        rows_jam[branch] = np.linalg.inv(J0)[0]
        sign_a = np.sign(np.linalg.det(rows_jam))
        last = 0.0
        for k in range(jam_index, T):
            C = pts[k, branch, 2]
            D = C - Q
            r = float(np.linalg.norm(D))
            if not abs(l1 - l2) + TOL < r < l1 + l2 - TOL:
                status[k] = RecoveryStatus.UNREACHABLE
                continue
            alpha = math.acos(np.clip((l1**2 + r**2 - l2**2) / (2 * l1 * r), -1.0, 1.0))
            E = Q + l1 * (_rot2(-side * alpha) @ (D / r))
            Jn = branch_jacobian([1, 1, 1], [Q, E, C], P[k])
            if _branch_singular(Jn, L, angular=1):
                status[k] = RecoveryStatus.SINGULAR
                continue
            if np.sign(np.linalg.det(Jn)) != sign0:
                status[k] = RecoveryStatus.WORKING_MODE
                continue
            rows = rows_h[k].copy()
            inv_n = np.linalg.inv(Jn)
            rows[branch] = inv_n[0]
            if _actuation_singular(rows, L, angular=1) or np.sign(np.linalg.det(rows)) != sign_a:
                # a manipulator does not pass an actuation singularity under control: stop here
                status[k:] = RecoveryStatus.ACTUATION_SINGULAR
                break
            status[k] = RecoveryStatus.FOLLOWED
            turn = math.atan2(*(E - Q)[::-1]) - angle0
            last = turn = last + (turn - last + math.pi) % (2 * math.pi) - math.pi
            backup_angle[k] = turn
            pts[k, branch] = [Q + _rot2(turn) @ (A0 - Q), E, C]
            backup_rate[k] = inv_n[0] @ twists[k]
            active_rates[k] = rows @ twists[k]
            det_ratio[k] = abs(np.linalg.det(rows_h[k]) / np.linalg.det(rows))
            condition[k] = np.linalg.cond(unit_free_inverse(rows, L, angular=1))
    lost = np.flatnonzero((np.arange(T) >= jam_index) & (status != RecoveryStatus.FOLLOWED))
    pts[lost, branch] = np.nan
    backup_angle[lost] = backup_rate[lost] = np.nan
    active_rates[lost] = np.nan
    det_ratio[lost] = condition[lost] = np.nan
    return PlanarJamSimulation(
        times=times,
        poses=poses,
        twists=twists,
        joint_points=pts,
        backup_point=Q,
        backup_angle=backup_angle,
        backup_rate=backup_rate,
        active_rates=active_rates,
        healthy_active_rates=active_h,
        det_ratio=det_ratio,
        condition=condition,
        followed=(status == RecoveryStatus.HEALTHY) | (status == RecoveryStatus.FOLLOWED),
        status=status,
        jam_index=jam_index,
        jam_time=at,
        branch=branch,
        joint=joint,
        jam_ratio=jam_ratio,
        robot=robot,
    )
