r"""After the jam: a joint jams along a path, the backup takes over, and the task goes on.

The paper promises that after a jam "the controller switches the actuation from the jammed
joint to the backup joint and updates the kinematics of the manipulator accordingly". This
module simulates that switch along a path of task poses, for any
:class:`~ftjam.kinematics.ParallelManipulator` (:func:`simulate_jam`) and for the planar 3-RRR
of :mod:`ftjam.planar` (:func:`simulate_planar_jam`).

**The path.** Poses ``(T, 6)`` at increasing times ``(T,)``. Between the instants the path is
the cubic spline through the poses (positions: :class:`scipy.interpolate.CubicSpline`;
rotations: :class:`scipy.spatial.transform.RotationSpline`), and its derivative at each
instant is the platform's twist ``[omega; v_P]`` (:func:`path_twists`). Before the jam every
branch follows the path by the model's own inverse kinematics; a path that the healthy
manipulator cannot follow is refused.

**The jam.** Active joint ``joint`` of branch ``branch`` jams at time ``at``; its reading is
frozen at its value at ``at`` (the pose at ``at`` is interpolated between its neighbouring
instants, linearly in the pose coordinates, when ``at`` is not an instant of the path). The
backup of :class:`~ftjam.backups.BackupLocation` ``location``, a revolute joint on link ``k`` of
that branch, is released with angle 0. The branch is now a new serial chain
(:class:`ReconfiguredBranch`): joints ``1..k``, the backup, joints ``k+1..6``, with the jammed
joint rigid. Its forward kinematics is the product of exponentials of
:func:`ftjam.kinematics.products_of_exponentials` with the jam configuration as the reference
(every screw is the joint's screw at the jam, every value ``theta`` is measured from it):

.. math::

    T(\theta) = e^{[\mathcal{S}'_1]\theta_1}\cdots e^{[\mathcal{S}'_6]\theta_6}\,T_{jam},

the six moving joints being the five joints that did not jam and the backup. The backup's axis
``axis`` is given, like the study's ``s_opt``, in the world frame at the model's home pose (the
design pose ``c_0`` of eq. 9); at the jam it is ``R_r(c_0, c) axis`` through the location's
point. By default it is the combined optimum ``s_opt`` of eqs. (13)-(18) of that branch and
location over the path's poses (:func:`ftjam.study.study_location`, through
:func:`ftjam.combination.combine`).

**After the jam** the new chain's inverse kinematics is solved at every later instant by
Newton's method, by continuation from the jam configuration: each instant starts from the
configuration of the last instant that was followed, along the straight line of poses between
them, in steps of at most :data:`~ftjam.kinematics.STEP_ANGLE` degrees and
:data:`~ftjam.kinematics.STEP_LENGTH` times the manipulator's size (four times shorter on a
second try), to a residual below :data:`~ftjam.kinematics.IK_RESIDUAL` followed by one more
step, never by restarting from the home pose. An instant that cannot be followed is reported
with its reason (:class:`RecoveryStatus`): *unreachable* (Newton's method does not converge),
*singular* (the new chain's Jacobian has ``sigma_min <= SINGULAR_RCOND sigma_max``, the model's
criterion), *another working mode* (its determinant changed sign since the jam: the chain
crossed a singularity), *actuation singular* (the stacked rows of ``J_a^{-1}`` of the
manipulator in service are singular, the criterion of
:meth:`~ftjam.kinematics.ParallelManipulator.parallel_jacobian`, or their determinant has
the other sign than at the jam: the path crossed an actuation singularity, where the platform
can move with every actuator locked, between the jam and that instant). A backup whose column is
dependent on the other columns at the jam (ratio ``f = 0`` of eq. 12) is a *singular
reconfiguration*: it is reported at every instant from the jam on, and nothing is solved.

**What is measured.** At every instant: the joint readings, the backup's angle, the rates of
every joint (``iJ^{-1} xdot`` of each branch) and of the six actuated joints
(``J_a^{-1} xdot``; after the jam the backup's rate takes the jammed joint's slot), the ratio
``|det J_a|`` of the manipulator in service over that of the healthy one at the same pose (eq.
12 along the path: 1 before the jam) and the condition number of ``J_a``. At the jam, with the
constraint wrench ``N`` of eq. (7), the signed ratio

.. math::

    f_s = \frac{N^T\mathbf{c}_r}{N^T\mathbf{c}_j},\qquad
    \dot q_r = \frac{\dot q_j}{f_s},\qquad
    \tau_r = f_s\,\tau_j + \alpha\,\tau_l

says that the backup turns at ``1/f`` of the rate the jammed joint had for the same twist, and
carries ``f`` times the jammed joint's share of the load (plus, in a branch with a second active
joint ``l``, a share ``alpha = (iJ^{-1})_l c_r`` of that joint's torque; the chapter "After the
jam" derives both).

Quantities at an instant that is not followed are undefined: the jammed branch's readings, the
backup's angle, the rates, ``det_ratio`` and ``condition`` hold NaN there, and ``status`` and
:meth:`JamSimulation.reason` say why (nothing is silently NaN).
"""

from __future__ import annotations

import enum
import math
import sys
from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.spatial.transform import Rotation, RotationSpline

from .backups import BackupLocation
from .checks import TOL, check_array, check_axis, check_count, check_index, check_number
from .failure import constraint_wrench, ratio_unit
from .jacobians import branch_jacobian
from .kinematics import (
    IK_RESIDUAL,
    SINGULAR_RCOND,
    STEP_ANGLE,
    STEP_LENGTH,
    ParallelManipulator,
    platform_rotation,
    pose_from_platform,
    products_of_exponentials,
    twist_columns,
)
from .planar import Planar3RRR, cross2
from .screws import revolute_column

__all__ = [
    "NEWTON_ITERATIONS",
    "MAX_NEWTON_STEP",
    "RETRY_FACTOR",
    "RecoveryStatus",
    "REASONS",
    "path_twists",
    "line_path",
    "circle_path",
    "ReconfiguredBranch",
    "JamSimulation",
    "simulate_jam",
    "PlanarJamSimulation",
    "simulate_planar_jam",
    "planar_circle_path",
]

#: Newton iterations allowed per continuation step of the new chain (it usually needs 2-4).
NEWTON_ITERATIONS = 30
#: Largest change of a joint value per Newton step (radians or metres), as in the model's IK.
MAX_NEWTON_STEP = 0.5
#: How many times shorter the continuation steps are on the second try of an instant.
RETRY_FACTOR = 4


class RecoveryStatus(enum.IntEnum):
    """The state of the manipulator at one instant of the path."""

    #: Before the jam: the healthy manipulator follows the pose.
    HEALTHY = 0
    #: After the jam: the reconfigured branch follows the pose.
    FOLLOWED = 1
    #: Newton's method finds no configuration of the new chain from the last one followed.
    UNREACHABLE = 2
    #: The new chain's Jacobian is singular at the pose.
    SINGULAR = 3
    #: The new chain's Jacobian changed the sign of its determinant since the jam.
    WORKING_MODE = 4
    #: The stacked active rows of the manipulator in service are singular, or their determinant
    #: changed sign since the jam (the path crossed an actuation singularity).
    ACTUATION_SINGULAR = 5
    #: The backup's column depends on the other columns at the jam: f = 0 of eq. (12).
    SINGULAR_RECONFIGURATION = 6


#: The reason of each status, as text.
REASONS = {
    RecoveryStatus.HEALTHY: "",
    RecoveryStatus.FOLLOWED: "",
    RecoveryStatus.UNREACHABLE: "unreachable: Newton's method finds no configuration of the "
    "reconfigured branch from the last configuration it followed",
    RecoveryStatus.SINGULAR: "singular: the reconfigured branch's Jacobian has no inverse "
    "(sigma_min <= SINGULAR_RCOND sigma_max)",
    RecoveryStatus.WORKING_MODE: "another working mode: the reconfigured branch's Jacobian "
    "changed the sign of its determinant since the jam (it crossed a singularity)",
    RecoveryStatus.ACTUATION_SINGULAR: "actuation singular: the stacked active rows J_a^-1 of "
    "the manipulator in service are singular, or their determinant has the other sign than at "
    "the jam (the path crossed an actuation singularity, where the platform can move with every "
    "actuator locked)",
    RecoveryStatus.SINGULAR_RECONFIGURATION: "singular reconfiguration: at the jam the backup's "
    "column depends on the other columns of the branch (f = 0 of eq. 12); nothing is solved",
}


# ------------------------------------------------------------------------------------------
# The path
# ------------------------------------------------------------------------------------------


def _check_path(poses, times, dim=6):
    poses = check_array(poses, "poses", shape=(None, dim))
    times = check_array(times, "times", shape=(None,))
    if poses.shape[0] < 2:
        raise ValueError(f"poses must hold at least 2 instants, got {poses.shape[0]}")
    if times.shape[0] != poses.shape[0]:
        raise ValueError(
            f"times must give one time per pose: {times.shape[0]} times for {poses.shape[0]} poses"
        )
    steps = np.diff(times)
    if np.any(steps <= 0):
        k = int(np.flatnonzero(steps <= 0)[0])
        raise ValueError(
            f"times must increase strictly, but times[{k + 1}] = {times[k + 1]!r} <= "
            f"times[{k}] = {times[k]!r}"
        )
    return poses, times


def path_twists(poses, times):
    r"""The twists ``[omega; v_P]`` of the spline path through the poses at the given times.

    The platform point follows the cubic spline of the positions
    (:class:`scipy.interpolate.CubicSpline`), the rotation the rotation spline of the rotations
    (:class:`scipy.spatial.transform.RotationSpline`, whose rate is in the platform's frame and
    is turned into the world frame here):

    .. math::

        \boldsymbol\omega(t_k) = R(t_k)\,\boldsymbol\omega_{body}(t_k),\qquad
        \mathbf{v}_P(t_k) = \dot{P}(t_k)

    Parameters
    ----------
    poses : array_like, shape (T, 6)
        ``[theta_x, theta_y, theta_z, p_x, p_y, p_z]`` (degrees, metres), ``T >= 2``.
    times : array_like, shape (T,)
        Strictly increasing, seconds.

    Returns
    -------
    numpy.ndarray, shape (T, 6)
        ``omega`` in radians per second (world frame), ``v_P`` in metres per second.

    Examples
    --------
    >>> t = np.linspace(0.0, 1.0, 11)
    >>> poses = np.column_stack([0 * t, 0 * t, 90 * t, 0.2 * t, 0 * t, 0.4 + 0 * t])
    >>> np.round(path_twists(poses, t)[5], 6) + 0.0
    array([0.      , 0.      , 1.570796, 0.2     , 0.      , 0.      ])
    """
    poses, times = _check_path(poses, times)
    R = Rotation.from_euler("xyz", poses[:, :3], degrees=True)
    omega = R.apply(RotationSpline(times, R)(times, 1))
    v = CubicSpline(times, poses[:, 3:], axis=0)(times, 1)
    return np.concatenate([omega, v], axis=1) + 0.0


def _workspace_centre(model):
    low, high = model.workspace
    return (low + high) / 2, (high - low) / 2


def line_path(model, n=200, duration=10.0, fraction=0.6):
    """A straight path of the platform across the workspace, starting and ending at rest.

    The platform point moves along ``x`` through the centre of the model's documented workspace
    box, from ``-fraction`` to ``+fraction`` of its half-width, while the platform turns about
    ``z`` by ``fraction`` of half the box's ``theta_z`` range; the path parameter is
    ``s = (1 - cos(pi t / duration)) / 2`` (zero speed at both ends).

    Parameters
    ----------
    model : ParallelManipulator
    n : int, optional
        Number of instants (at least 2).
    duration : float, optional
        Seconds.
    fraction : float, optional
        Part of the workspace half-widths that the path spans, in ``(0, 1]``.

    Returns
    -------
    poses : numpy.ndarray, shape (n, 6)
    times : numpy.ndarray, shape (n,)

    Examples
    --------
    >>> from ftjam.model import example_manipulator
    >>> poses, times = line_path(example_manipulator(), n=5)
    >>> np.round(poses[[0, -1], 3], 3).tolist(), float(times[-1])
    ([-0.06, 0.06], 10.0)
    """
    n, duration, fraction = _path_args(model, n, duration, fraction)
    centre, half = _workspace_centre(model)
    times = np.linspace(0.0, duration, n)
    s = (1.0 - np.cos(np.pi * times / duration)) / 2.0
    u = fraction * (2.0 * s - 1.0)
    poses = np.tile(centre, (n, 1))
    poses[:, 3] += u * half[3]
    poses[:, 2] += 0.5 * u * half[2]
    return poses, times


def circle_path(model, n=200, duration=10.0, fraction=0.5):
    """A closed path: the platform point on a horizontal circle, the platform tilting with it.

    The platform point runs once round the ellipse of half-axes ``fraction`` times the
    workspace box's half-widths in ``x`` and ``y`` about its centre, at constant speed, while
    the platform tilts by ``fraction / 2`` of the box's half-ranges of ``theta_x`` and
    ``theta_y`` (a wobble in phase with the circle).

    Parameters
    ----------
    model : ParallelManipulator
    n : int, optional
        Number of instants (at least 2); the last one closes the circle.
    duration : float, optional
        Seconds for one turn.
    fraction : float, optional
        Part of the workspace half-widths that the path spans, in ``(0, 1]``.

    Returns
    -------
    poses : numpy.ndarray, shape (n, 6)
    times : numpy.ndarray, shape (n,)

    Examples
    --------
    >>> import ftjam
    >>> poses, times = circle_path(ftjam.builtin_manipulator("gough-stewart"), n=9)
    >>> np.round(poses[2, 3:], 3).tolist()
    [0.0, 0.025, 0.5]
    """
    n, duration, fraction = _path_args(model, n, duration, fraction)
    centre, half = _workspace_centre(model)
    times = np.linspace(0.0, duration, n)
    phase = 2.0 * np.pi * times / duration
    poses = np.tile(centre, (n, 1))
    poses[:, 3] += fraction * half[3] * np.cos(phase)
    poses[:, 4] += fraction * half[4] * np.sin(phase)
    poses[:, 0] += 0.5 * fraction * half[0] * np.sin(phase)
    poses[:, 1] -= 0.5 * fraction * half[1] * np.cos(phase)
    return poses + 0.0, times


def _path_args(model, n, duration, fraction):
    if not isinstance(model, ParallelManipulator):
        raise ValueError(f"model must be a ParallelManipulator, got {type(model).__name__}")
    n = check_count(n, "n")
    if n < 2:
        raise ValueError(f"n must be at least 2 instants, got {n}")
    duration = check_number(duration, "duration", "positive number of seconds", minimum=0)
    if duration <= 0:
        raise ValueError(f"duration must be a positive number of seconds, got {duration!r}")
    fraction = check_number(fraction, "fraction", "number in (0, 1]")
    if not 0 < fraction <= 1:
        raise ValueError(f"fraction must lie in (0, 1], got {fraction!r}")
    return n, duration, fraction


def _jam_instant(times, poses, at):
    """The first instant in service with the backup, and the pose at the time of the jam."""
    at = check_number(at, "at", "time in seconds")
    if not times[0] <= at <= times[-1]:
        raise ValueError(
            f"at = {at!r} must lie within the path's times [{times[0]!r}, {times[-1]!r}]"
        )
    k = int(np.searchsorted(times, at, side="left"))
    if times[k] == at:
        return k, at, poses[k].copy()
    w = (at - times[k - 1]) / (times[k] - times[k - 1])
    return k, at, (1.0 - w) * poses[k - 1] + w * poses[k]


def _stacked_rows(inv, active):
    """The rows of ``J_a^{-1}`` (eq. 6) from the branch inverses ``inv`` (T, nb, 6, 6)."""
    return np.concatenate([inv[:, i, list(a), :] for i, a in enumerate(active)], axis=1)


def _actuation_singular(rows):
    s = np.linalg.svd(rows, compute_uv=False)
    return s[..., -1] <= TOL * np.maximum(s[..., 0], 1.0)


def _service_rows(inv_h, inv_n, active, branch, joint, order):
    """``J_a^{-1}`` in service: the healthy rows, with the jammed branch's from its new chain.

    ``inv_h`` (n, nb, 6, 6) are the healthy branch inverses, ``inv_n`` (n, 6, 6) the new
    chain's (rows in chain ``order``); the branch's other active joints keep their slots and
    the backup (``-1`` in ``order``) takes the jammed joint's.
    """
    rows = _stacked_rows(inv_h, active)
    first = sum(len(a) for a in active[:branch])
    for a_idx, j in enumerate(active[branch]):
        src = order.index(-1) if j == joint else order.index(j)
        rows[:, first + a_idx] = inv_n[:, src]
    return rows


def _branch_singular(J):
    s = np.linalg.svd(J, compute_uv=False)
    return s[..., -1] <= SINGULAR_RCOND * s[..., 0]


def _progress(iterable, show, total, desc):
    if not show:
        return iterable
    from tqdm import tqdm

    return tqdm(iterable, total=total, desc=desc, unit="instant", file=sys.stderr, disable=None)


# ------------------------------------------------------------------------------------------
# The reconfigured branch
# ------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class ReconfiguredBranch:
    r"""A branch after the jam: the jammed joint rigid, the backup a new active revolute joint.

    The chain runs from the base through the joints of the branch in order, with the backup
    inserted on link ``link`` (after joint ``link``, 1-based) and the jammed joint frozen. Its
    six moving joints (the five that did not jam and the backup) have the screws they have at
    the jam; their values ``theta`` are measured from the jam, so that ``theta = 0`` is the jam
    configuration, and

    .. math::

        T(\theta) = e^{[\mathcal{S}'_1]\theta_1}\cdots e^{[\mathcal{S}'_6]\theta_6}\,T_{jam}

    (:func:`ftjam.kinematics.products_of_exponentials`).

    Attributes
    ----------
    branch : int
        0-based branch.
    joint : int
        0-based jammed joint.
    link : int
        The link carrying the backup (0: the base).
    order : tuple of int
        The moving joints from base to platform: original joint indices, ``-1`` for the backup.
    axes, points : numpy.ndarray, shape (6, 3)
        Their axes and points at the jam (world frame).
    prismatic : numpy.ndarray of bool, shape (6,)
    jam_R : numpy.ndarray, shape (3, 3)
        The platform's rotation at the jam.
    jam_P : numpy.ndarray, shape (3,)
        The platform point at the jam.
    q_jam : numpy.ndarray, shape (6,)
        The branch's joint readings at the jam (the jammed joint keeps its reading).
    frozen_point : numpy.ndarray, shape (3,)
        The jammed joint's point at the jam.
    base_point : numpy.ndarray, shape (3,)
        The branch's base point.
    size : float
        The manipulator's size (the largest extent of its joints), metres.
    """

    branch: int
    joint: int
    link: int
    order: tuple
    axes: np.ndarray
    points: np.ndarray
    prismatic: np.ndarray
    jam_R: np.ndarray
    jam_P: np.ndarray
    q_jam: np.ndarray
    frozen_point: np.ndarray
    base_point: np.ndarray
    size: float

    @property
    def backup_position(self):
        """Index of the backup among the moving joints, int."""
        return self.order.index(-1)

    def theta(self, backup_angle, joint_values):
        """The moving joints' values from the jam, in chain order, from readings and angle.

        Parameters
        ----------
        backup_angle : array_like, shape (...)
            The backup's angle (radians, 0 at the jam).
        joint_values : array_like, shape (..., 6)
            The branch's joint readings (the jammed joint's entry is ignored: it is frozen).

        Returns
        -------
        numpy.ndarray, shape (..., 6)
        """
        phi = check_array(backup_angle, "backup_angle")
        q = check_array(joint_values, "joint_values")
        if q.shape[-1:] != (6,) or q.shape[:-1] != phi.shape:
            raise ValueError(
                f"joint_values must have shape (..., 6) matching backup_angle {phi.shape}, got "
                f"{q.shape}"
            )
        idx = [k if k >= 0 else 0 for k in self.order]
        th = q[..., idx] - self.q_jam[idx]
        th[..., self.backup_position] = phi
        return th

    def kinematics(self, theta):
        """Forward kinematics of the new chain at values ``theta`` from the jam (chain order).

        Parameters
        ----------
        theta : array_like, shape (N, 6)

        Returns
        -------
        dict of str to numpy.ndarray
            That of :func:`ftjam.kinematics.products_of_exponentials` (``axes``, ``points``,
            ``R``, ``P``, ``link_R``, ``link_t``), with ``J`` (N, 6, 6): the twist columns of
            the moving joints in chain order, and ``frozen`` (N, 3): the jammed joint's point.
        """
        theta = check_array(theta, "theta", shape=(None, 6))
        n = theta.shape[0]
        fk = products_of_exponentials(
            theta,
            np.broadcast_to(self.axes, (n, 6, 3)),
            np.broadcast_to(self.points, (n, 6, 3)),
            np.broadcast_to(self.prismatic, (n, 6)),
            self.jam_R,
            self.jam_P,
            np.broadcast_to(self.base_point, (n, 3)),
        )
        prismatic = np.broadcast_to(self.prismatic, (n, 6))
        fk["J"] = twist_columns(fk["axes"], fk["points"], fk["P"], prismatic)
        # the frozen joint moves with the link after the moving joints before it (the backup
        # is before it when it sits on a link up to the jammed joint's)
        before = sum(1 for k in self.order if 0 <= k < self.joint)
        before += int(self.link <= self.joint)
        fk["frozen"] = (
            np.einsum("nij,j->ni", fk["link_R"][:, before], self.frozen_point)
            + fk["link_t"][:, before]
        )
        return fk

    def pose(self, backup_angle, joint_values):
        """The platform pose that the new chain reaches at a backup angle and joint readings.

        Parameters
        ----------
        backup_angle : array_like, shape () or (M,)
            Radians, 0 at the jam.
        joint_values : array_like, shape (6,) or (M, 6)
            The branch's readings.

        Returns
        -------
        numpy.ndarray, shape (6,) or (M, 6)
            ``[theta_x, theta_y, theta_z, p_x, p_y, p_z]`` (degrees, metres).
        """
        th = self.theta(backup_angle, joint_values)
        single = th.ndim == 1
        fk = self.kinematics(th.reshape(-1, 6))
        out = pose_from_platform(fk["R"], fk["P"])
        return out[0] if single else out

    def jacobian(self, backup_angle, joint_values):
        """The new chain's branch Jacobian, columns in chain order (``order``).

        Parameters
        ----------
        backup_angle : array_like, shape () or (M,)
        joint_values : array_like, shape (6,) or (M, 6)

        Returns
        -------
        numpy.ndarray, shape (6, 6) or (M, 6, 6)
        """
        th = self.theta(backup_angle, joint_values)
        single = th.ndim == 1
        J = self.kinematics(th.reshape(-1, 6))["J"]
        return J[0] if single else J

    def _newton(self, theta, R_t, p_t):
        """Newton's method from ``theta`` to the pose ``(R_t, p_t)``; None if it fails."""
        theta = theta.copy()
        for _ in range(NEWTON_ITERATIONS + 1):
            fk = self.kinematics(theta[None])
            rot = Rotation.from_matrix(R_t @ fk["R"][0].T).as_rotvec()
            err = np.concatenate([rot, p_t - fk["P"][0]])
            res = float(np.abs(err).max())
            if not math.isfinite(res):
                return None
            J = fk["J"][0]
            try:
                step = np.linalg.solve(J, err)
            except np.linalg.LinAlgError:
                step = np.linalg.lstsq(J, err, rcond=None)[0]
            big = float(np.abs(step).max())
            if big > MAX_NEWTON_STEP:
                step *= MAX_NEWTON_STEP / big
            theta += step  # a converged solve takes one more step: the error squares
            if res < IK_RESIDUAL:
                return theta, J
        return None

    def follow(self, theta, start_pose, pose):
        """Continuation of the new chain from ``theta`` at ``start_pose`` to ``pose``.

        Along the straight line of poses between them, in steps of at most
        :data:`~ftjam.kinematics.STEP_ANGLE` degrees and :data:`~ftjam.kinematics.STEP_LENGTH`
        times :attr:`size`, each solved by Newton's method; a failure is retried once with
        steps :data:`RETRY_FACTOR` times shorter.

        Parameters
        ----------
        theta : array_like, shape (6,)
            The new chain's values at ``start_pose``.
        start_pose, pose : array_like, shape (6,)

        Returns
        -------
        tuple of (numpy.ndarray, numpy.ndarray) or None
            The values ``theta`` (6,) at ``pose`` and the Jacobian (6, 6) there, or None if
            Newton's method does not converge.
        """
        theta = check_array(theta, "theta", shape=(6,))
        start = check_array(start_pose, "start_pose", shape=(6,))
        pose = check_array(pose, "pose", shape=(6,))
        delta = pose - start
        n = max(
            float(np.abs(delta[:3]).max()) / STEP_ANGLE,
            float(np.linalg.norm(delta[3:])) / (STEP_LENGTH * self.size),
        )
        n = max(1, math.ceil(n - 1e-12))
        for steps in (n, RETRY_FACTOR * n):
            th, out = theta, None
            for s in range(1, steps + 1):
                target = start + (s / steps) * delta
                R_t = platform_rotation(*target[:3])
                out = self._newton(th, R_t, target[3:])
                if out is None:
                    break
                th = out[0]
            if out is not None:
                return out
        return None


# ------------------------------------------------------------------------------------------
# The simulation
# ------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class JamSimulation:
    """A jam along a path and the backup taking over (:func:`simulate_jam`).

    ``T`` instants; arrays hold NaN where the manipulator does not follow the pose
    (``followed`` False after the jam): :attr:`status` and :meth:`reason` give the reason.

    Attributes
    ----------
    times : numpy.ndarray, shape (T,)
        Seconds.
    poses : numpy.ndarray, shape (T, 6)
        The path.
    twists : numpy.ndarray, shape (T, 6)
        ``[omega; v_P]`` of the path (:func:`path_twists`).
    joint_values : numpy.ndarray, shape (T, n_branches, 6)
        Joint readings; the jammed joint keeps its reading at the jam from ``jam_index`` on.
    backup_angle : numpy.ndarray, shape (T,)
        The backup's angle, radians: 0 before and at the jam.
    joint_rates : numpy.ndarray, shape (T, n_branches, 6)
        ``iJ^{-1} xdot`` of every branch (the jammed joint's rate is 0 after the jam).
    backup_rate : numpy.ndarray, shape (T,)
        Radians per second, 0 before the jam.
    active_rates : numpy.ndarray, shape (T, 6)
        ``J_a^{-1} xdot`` of the manipulator in service, branch by branch in the order of the
        model's ``active``; after the jam the backup's rate is in slot :attr:`slot`.
    healthy_active_rates : numpy.ndarray, shape (T, 6)
        The same for the healthy manipulator at every instant.
    det_ratio : numpy.ndarray, shape (T,)
        ``|det J_a|`` in service over ``|det J_a|`` of the healthy manipulator (1 before the
        jam): eq. (12) along the path, by determinants.
    condition : numpy.ndarray, shape (T,)
        2-norm condition number of ``J_a`` in service.
    followed : numpy.ndarray of bool, shape (T,)
    status : numpy.ndarray of int, shape (T,)
        :class:`RecoveryStatus` values.
    jam_index : int
        The first instant in service with the backup (the first time at or after ``jam_time``).
    jam_time : float
    jam_pose : numpy.ndarray, shape (6,)
        The pose at the jam.
    branch, joint : int
        0-based jammed branch and joint.
    slot : int
        The jammed joint's index in the six active rates.
    location : BackupLocation
    axis : numpy.ndarray, shape (3,)
        The backup's unit axis in the world frame at the design pose (the model's home pose).
    axis_source : str
        ``"given"`` or ``"s_opt"`` (the default: the combined optimum over the path's poses).
    backup_axes, backup_points : numpy.ndarray, shape (T, 3)
        The backup's axis and point in the world at every instant (on its link before the jam).
    jam_ratio : float
        The signed ratio ``f_s = N^T c_r / N^T c_j`` at the jam (``|f_s|`` is eq. 12).
    unit : str
        Unit of the ratio: ``"1"``, or ``"m"`` for a jammed prismatic joint.
    parallel_jacobians : numpy.ndarray, shape (T, 6, 6)
        ``J_a`` of the manipulator in service.
    healthy_parallel_jacobians : numpy.ndarray, shape (T, 6, 6)
        ``J_a`` of the healthy manipulator.
    chain : ReconfiguredBranch
        The new chain.
    model : ParallelManipulator
    """

    times: np.ndarray
    poses: np.ndarray
    twists: np.ndarray
    joint_values: np.ndarray
    backup_angle: np.ndarray
    joint_rates: np.ndarray
    backup_rate: np.ndarray
    active_rates: np.ndarray
    healthy_active_rates: np.ndarray
    det_ratio: np.ndarray
    condition: np.ndarray
    followed: np.ndarray
    status: np.ndarray
    jam_index: int
    jam_time: float
    jam_pose: np.ndarray
    branch: int
    joint: int
    slot: int
    location: BackupLocation
    axis: np.ndarray
    axis_source: str
    backup_axes: np.ndarray
    backup_points: np.ndarray
    jam_ratio: float
    unit: str
    parallel_jacobians: np.ndarray = field(repr=False)
    healthy_parallel_jacobians: np.ndarray = field(repr=False)
    chain: ReconfiguredBranch = field(repr=False)
    model: ParallelManipulator = field(repr=False)

    @property
    def T(self):
        """Number of instants."""
        return self.times.shape[0]

    def reason(self, k):
        """Why instant ``k`` is not followed, as text (``""`` when it is).

        Parameters
        ----------
        k : int
            0-based instant.

        Returns
        -------
        str
        """
        k = check_index(k, self.T, "k", of="instants")
        return REASONS[RecoveryStatus(int(self.status[k]))]

    def failures(self):
        """The instants that are not followed: ``(index, time, status, reason)`` each.

        Returns
        -------
        list of tuple
        """
        return [
            (int(k), float(self.times[k]), RecoveryStatus(int(self.status[k])), self.reason(k))
            for k in np.flatnonzero(~self.followed)
        ]

    def active_torques(self, wrench, healthy=False):
        r"""Actuator torques (forces) that balance a platform wrench, ``tau = J_a^T w``.

        .. math::

            \boldsymbol\tau = J_a^T\,\mathbf{w},\qquad \mathbf{w} = [\mathbf{m}_P;\ \mathbf{F}]

        with ``w`` the wrench the actuators exert on the platform together (moment about P,
        then force: ``w^T [omega; v_P]`` is the power), by the principle of virtual power.

        Parameters
        ----------
        wrench : array_like, shape (6,) or (T, 6)
        healthy : bool, optional
            The healthy manipulator's torques instead of those in service.

        Returns
        -------
        numpy.ndarray, shape (T, 6)
            In the order of :attr:`active_rates` (N m for revolute joints, N for prismatic).
        """
        w = check_array(wrench, "wrench")
        if w.shape not in ((6,), (self.T, 6)):
            raise ValueError(f"wrench must have shape (6,) or ({self.T}, 6), got {w.shape}")
        Ja = self.healthy_parallel_jacobians if healthy else self.parallel_jacobians
        return np.einsum("tji,...tj->...ti", Ja, np.broadcast_to(w, (self.T, 6)))

    def branch_polylines(self):
        """Points to draw every branch at every instant: base, joints, platform attachment.

        The jammed branch has its backup's point inserted where the backup sits in the chain
        (after joint ``link``), before and after the jam; its joints are NaN at an instant
        that is not followed (there is no configuration to draw).

        Returns
        -------
        list of numpy.ndarray
            One array (T, n_points, 3) per branch.
        """
        m = self.model
        q = np.where(np.isnan(self.joint_values), 0.0, self.joint_values)
        healthy = m.forward_kinematics(q).points  # (T, nb, 6, 3)
        corners = m.platform_points(self.poses)
        base = m.base_corners()
        out = []
        for i in range(m.n_branches):
            pts = healthy[:, i]
            if i == self.branch:
                after = np.arange(self.T) >= self.jam_index
                if np.any(after & self.followed):
                    pts = pts.copy()
                    th = self.chain.theta(
                        np.nan_to_num(self.backup_angle), np.nan_to_num(self.joint_values[:, i])
                    )
                    fk = self.chain.kinematics(th)
                    rows = after & self.followed
                    moving = [k for k in self.chain.order if k >= 0]
                    where = [self.chain.order.index(k) for k in moving]
                    pts[np.ix_(rows, moving)] = fk["points"][rows][:, where]
                    pts[rows, self.joint] = fk["frozen"][rows]
                k = self.chain.link
                pts = np.concatenate([pts[:, :k], self.backup_points[:, None], pts[:, k:]], 1)
            line = np.concatenate(
                [np.broadcast_to(base[i], (self.T, 1, 3)), pts, corners[:, i, None]], axis=1
            )
            if i == self.branch:  # no configuration where the branch does not follow
                line[~self.followed, 1:-1] = np.nan
            out.append(line)
        return out

    def to_dict(self, arrays=True):
        """A JSON-ready summary, numbers rounded to 6 decimals (NaN as ``None``).

        Parameters
        ----------
        arrays : bool, optional
            Include the per-instant series (times, status, det_ratio, condition, backup angle
            and rate).

        Returns
        -------
        dict
        """
        after = np.arange(self.T) >= self.jam_index
        ok = after & self.followed

        def r(x):
            x = float(x)
            return round(x, 6) + 0.0 if math.isfinite(x) else None

        def series(a):
            return [r(x) for x in a]

        def extreme(func, a, mask):
            return r(func(a[mask])) if mask.any() else None

        out = {
            "model": self.model.name,
            "branch": self.branch,
            "joint": self.joint,
            "location": self.location.name,
            "axis": series(self.axis),
            "axis_source": self.axis_source,
            "instants": self.T,
            "jam_time": r(self.jam_time),
            "jam_index": self.jam_index,
            "jam_ratio": r(self.jam_ratio),
            "unit": self.unit,
            "followed_after_jam": int(ok.sum()),
            "not_followed": [
                {"index": k, "time": r(t), "status": s.name.lower(), "reason": why}
                for k, t, s, why in self.failures()
            ],
            "det_ratio_min_after_jam": extreme(np.min, self.det_ratio, ok),
            "det_ratio_max_after_jam": extreme(np.max, self.det_ratio, ok),
            "condition_max_after_jam": extreme(np.max, self.condition, ok),
            "condition_max_before_jam": extreme(np.max, self.condition, ~after),
            "backup_angle_min": extreme(np.min, self.backup_angle, ok),
            "backup_angle_max": extreme(np.max, self.backup_angle, ok),
        }
        if arrays:
            out["times"] = series(self.times)
            out["status"] = [RecoveryStatus(int(s)).name.lower() for s in self.status]
            out["det_ratio"] = series(self.det_ratio)
            out["condition"] = series(self.condition)
            out["backup_angle"] = series(self.backup_angle)
            out["backup_rate"] = series(self.backup_rate)
        return out


def _resolve_location(model, location, branch):
    if isinstance(location, str):
        names = {loc.name: loc for loc in model.backup_locations}
        if location not in names:
            raise ValueError(
                f"location {location!r} is not a backup location of {model.name}; choose from "
                f"{list(names)}"
            )
        location = names[location]
    if not isinstance(location, BackupLocation):
        raise ValueError(
            f"location must be a BackupLocation or a location name, got {type(location).__name__}"
        )
    try:
        location.local_point(branch)
    except ValueError as exc:
        raise ValueError(f"location: {exc}") from None
    return location


def _default_axis(model, poses, branch, location):
    """``s_opt`` of eqs. (13)-(18) over the path's poses (the study's combination)."""
    from .study import study_location

    res = study_location(model, poses, branch, location)
    if res.combined is None:
        raise ValueError(
            f"location {location.name!r}: no failure case of branch {branch} along the path is "
            "restorable there (every row B is zero), so it has no s_opt; give an axis"
        )
    return res.combined.s_opt


def simulate_jam(model, poses, times, *, branch, joint, at, location, axis=None, progress=False):
    r"""Simulate the jam of an active joint along a path and the backup taking over.

    See the module notes for the model of the jam and the reconfigured chain. At the jam
    (``jam_index``, when ``at`` is an instant of the path) the ratio of determinants equals
    eq. (12):

    .. math::

        \frac{|\det {}^{i}_{-j+r}J_a|}{|\det J_a|} = \left|\frac{N^T\mathbf{c}_r}
        {N^T\mathbf{c}_j}\right| = f, \qquad \dot q_r = \frac{N^T\dot{\mathbf{x}}}
        {N^T\mathbf{c}_r} = \frac{\dot q_j}{f_s}.

    Parameters
    ----------
    model : ParallelManipulator
        A catalogue entry (:func:`ftjam.builtin_manipulator`) or a description's model.
    poses : array_like, shape (T, 6)
        The path: ``[theta_x, theta_y, theta_z, p_x, p_y, p_z]`` (degrees, metres), ``T >= 2``;
        the healthy manipulator must reach every pose.
    times : array_like, shape (T,)
        Strictly increasing, seconds.
    branch : int
        0-based branch of the jam.
    joint : int
        0-based active joint of that branch that jams.
    at : float
        The time of the jam, within ``[times[0], times[-1]]``.
    location : BackupLocation or str
        The backup's location (or its name among the model's ``backup_locations``).
    axis : array_like, shape (3,), optional
        The backup's axis in the world frame at the model's home pose (the design pose of eq.
        9; normalized here). Default: ``s_opt`` of eqs. (13)-(18) of the branch and location
        over the path's poses.
    progress : bool, optional
        Show a progress bar (on standard error) over the instants after the jam.

    Returns
    -------
    JamSimulation

    Raises
    ------
    ValueError
        On malformed input (shapes, non-finite values, times not increasing, ``at`` outside the
        path, a branch or joint out of range, a passive ``joint``, an unknown location or one
        without a point on the branch, a zero axis, a location where no case is restorable
        when no axis is given), or a path that the healthy manipulator cannot follow (the
        message names the pose).

    Examples
    --------
    >>> from ftjam.model import example_manipulator
    >>> m = example_manipulator()
    >>> poses, times = circle_path(m, n=41)
    >>> sim = simulate_jam(m, poses, times, branch=0, joint=2, at=5.0, location="A")
    >>> sim.jam_index, bool(sim.followed.all()), round(float(sim.det_ratio[sim.jam_index]), 4)
    (20, True, 1.2185)
    """
    if not isinstance(model, ParallelManipulator):
        raise ValueError(f"model must be a ParallelManipulator, got {type(model).__name__}")
    poses, times = _check_path(poses, times)
    T = poses.shape[0]
    branch = check_index(branch, model.n_branches, "branch", of="branches")
    joint = check_index(joint, model.n_joints, "joint")
    if joint not in model.active[branch]:
        raise ValueError(
            f"joint = {joint} is not an active joint of branch {branch} of {model.name} "
            f"(active: {list(model.active[branch])})"
        )
    location = _resolve_location(model, location, branch)
    k_link = model.link_index(location.link)
    jam_index, at, jam_pose = _jam_instant(times, poses, at)
    if axis is not None:
        axis, source = check_axis(axis, "axis"), "given"

    # -- the healthy manipulator along the path
    try:
        q_h = model.inverse_kinematics(poses)
        J_h = model.branch_jacobians(poses)
    except ValueError as exc:
        raise ValueError(f"poses: the healthy manipulator cannot follow the path: {exc}") from None
    inv_h = np.linalg.inv(J_h)
    rows_h = _stacked_rows(inv_h, model.active)
    bad = np.flatnonzero(_actuation_singular(rows_h))
    if bad.size:
        raise ValueError(
            f"poses: pose {int(bad[0])} of the path is an actuation singularity of the healthy "
            "manipulator (its stacked rows J_a^-1 are singular)"
        )
    if axis is None:
        axis, source = _default_axis(model, poses, branch, location), "s_opt"
    twists = path_twists(poses, times)
    rates_h = np.einsum("tbij,tj->tbi", inv_h, twists)
    active_h = np.einsum("tij,tj->ti", rows_h, twists)
    Ja_h = np.linalg.inv(rows_h)
    slot = sum(len(a) for a in model.active[:branch]) + model.active[branch].index(joint)

    # -- the jam and the new chain
    ch = model.chains(jam_pose)
    axes_b, points_b = ch.axes[branch], ch.points[branch]
    q_jam = ch.q[branch].copy()
    A_w = location.position(model, jam_pose, branch)
    a_w = location.R_r(model, jam_pose, None, branch) @ axis
    order = tuple(k for k in range(k_link) if k != joint) + (-1,)
    order += tuple(k for k in range(k_link, model.n_joints) if k != joint)
    prismatic_b = np.array([t == "P" for t in model.joint_types[branch]])
    sel = [k if k >= 0 else 0 for k in order]
    c_axes = axes_b[sel].copy()
    c_points = points_b[sel].copy()
    c_prismatic = prismatic_b[sel].copy()
    pos_r = order.index(-1)
    c_axes[pos_r], c_points[pos_r], c_prismatic[pos_r] = a_w, A_w, False
    chain = ReconfiguredBranch(
        branch=branch,
        joint=joint,
        link=k_link,
        order=order,
        axes=c_axes,
        points=c_points,
        prismatic=c_prismatic,
        jam_R=ch.R[branch].copy(),
        jam_P=ch.P[branch].copy(),
        q_jam=q_jam,
        frozen_point=points_b[joint].copy(),
        base_point=model.base_points[branch].copy(),
        size=model.size,
    )
    J_jam = model.branch_jacobians(jam_pose)[branch]
    N = constraint_wrench(J_jam, joint)
    c_r = revolute_column(a_w, jam_pose[3:] - A_w)
    jam_ratio = float(N @ c_r) / float(N @ J_jam[:, joint])

    # -- continuation after the jam
    status = np.where(np.arange(T) < jam_index, RecoveryStatus.HEALTHY, 0).astype(np.int8)
    thetas = np.zeros((T, 6))
    J0 = chain.kinematics(np.zeros((1, 6)))["J"][0]
    if _branch_singular(J0):
        status[jam_index:] = RecoveryStatus.SINGULAR_RECONFIGURATION
    else:
        sign0 = np.sign(np.linalg.det(J0))
        theta, start = np.zeros(6), jam_pose
        steps = _progress(range(jam_index, T), progress, T - jam_index, "simulate")
        for k in steps:
            out = chain.follow(theta, start, poses[k])
            if out is None:
                status[k] = RecoveryStatus.UNREACHABLE
                continue
            th, J = out
            if _branch_singular(J):
                status[k] = RecoveryStatus.SINGULAR
            elif np.sign(np.linalg.det(J)) != sign0:
                status[k] = RecoveryStatus.WORKING_MODE
            else:
                status[k] = RecoveryStatus.FOLLOWED
                thetas[k], theta, start = th, th, poses[k]

    # -- everything measured at the followed instants, at once
    joint_values = q_h.copy()
    joint_rates = rates_h.copy()
    backup_angle = np.zeros(T)
    backup_rate = np.zeros(T)
    active_rates = active_h.copy()
    det_ratio = np.ones(T)
    Ja = Ja_h.copy()
    condition = np.linalg.cond(rows_h)
    if location.on_base(model):
        backup_axes, backup_points = np.tile(a_w, (T, 1)), np.tile(A_w, (T, 1))
    else:  # on its link, carried by the healthy branch
        backup_axes = location.R_r(model, poses, None, branch) @ axis
        backup_points = location.position(model, poses, branch)
    after = np.arange(T) >= jam_index
    done = np.flatnonzero(after & (status == RecoveryStatus.FOLLOWED))
    lost = np.flatnonzero(after & (status != RecoveryStatus.FOLLOWED))
    if done.size:
        fk = chain.kinematics(thetas[done])
        Jn = fk["J"]
        inv_n = np.linalg.inv(Jn)
        r_n = np.einsum("tij,tj->ti", inv_n, twists[done])
        moving = [k for k in order if k >= 0]
        where = [order.index(k) for k in moving]
        values = q_jam[moving] + thetas[done][:, where]
        joint_values[np.ix_(done, [branch], moving)] = values[:, None]
        joint_values[done, branch, joint] = q_jam[joint]
        joint_rates[np.ix_(done, [branch], moving)] = r_n[:, None, where]
        joint_rates[done, branch, joint] = 0.0
        backup_angle[done] = thetas[done, pos_r]
        backup_rate[done] = r_n[:, pos_r]
        backup_axes[done] = fk["axes"][:, pos_r]
        backup_points[done] = fk["points"][:, pos_r]
        rows_n = _service_rows(inv_h[done], inv_n, model.active, branch, joint, order)
        # the sign of det J_a^-1 in service at the jam itself (theta = 0, the pose at `at`)
        inv_jam = np.linalg.inv(model.branch_jacobians(jam_pose))[None]
        inv_r = np.linalg.inv(J0)[None]
        rows_jam = _service_rows(inv_jam, inv_r, model.active, branch, joint, order)
        crossed = np.sign(np.linalg.det(rows_n)) != np.sign(np.linalg.det(rows_jam[0]))
        singular = _actuation_singular(rows_n) | crossed
        status[done[singular]] = RecoveryStatus.ACTUATION_SINGULAR
        keep = ~singular
        d_ok = done[keep]
        rows_ok = rows_n[keep]
        det_ratio[d_ok] = np.abs(np.linalg.det(rows_h[d_ok]) / np.linalg.det(rows_ok))
        active_rates[d_ok] = np.einsum("tij,tj->ti", rows_ok, twists[d_ok])
        Ja[d_ok] = np.linalg.inv(rows_ok)
        condition[d_ok] = np.linalg.cond(rows_ok)
        lost = np.concatenate([lost, done[singular]])
    if lost.size:
        joint_values[lost, branch] = np.nan
        joint_rates[lost, branch] = np.nan
        backup_angle[lost] = backup_rate[lost] = np.nan
        active_rates[lost] = np.nan
        det_ratio[lost] = condition[lost] = np.nan
        Ja[lost] = np.nan
        backup_axes[lost] = backup_points[lost] = np.nan
    followed = (status == RecoveryStatus.HEALTHY) | (status == RecoveryStatus.FOLLOWED)
    return JamSimulation(
        times=times,
        poses=poses,
        twists=twists,
        joint_values=joint_values,
        backup_angle=backup_angle,
        joint_rates=joint_rates,
        backup_rate=backup_rate,
        active_rates=active_rates,
        healthy_active_rates=active_h,
        det_ratio=det_ratio,
        condition=condition,
        followed=followed,
        status=status,
        jam_index=jam_index,
        jam_time=at,
        jam_pose=jam_pose,
        branch=branch,
        joint=joint,
        slot=slot,
        location=location,
        axis=axis,
        axis_source=source,
        backup_axes=backup_axes,
        backup_points=backup_points,
        jam_ratio=jam_ratio,
        unit=ratio_unit(model.joint_types[branch][joint]),
        parallel_jacobians=Ja,
        healthy_parallel_jacobians=Ja_h,
        chain=chain,
        model=model,
    )


# ------------------------------------------------------------------------------------------
# The planar 3-RRR: the simplest first view
# ------------------------------------------------------------------------------------------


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
    n = check_count(n, "n")
    if n < 2:
        raise ValueError(f"n must be at least 2 instants, got {n}")
    duration = check_number(duration, "duration", "positive number of seconds", minimum=0)
    radius = check_number(radius, "radius", "non-negative length in metres", minimum=0)
    turn = check_number(turn, "turn", "number of degrees")
    if duration <= 0:
        raise ValueError(f"duration must be a positive number of seconds, got {duration!r}")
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
        ``|det J_a|`` in service over the healthy one; the condition number of ``J_a``.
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


def _rot2(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])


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
    if np.any(_actuation_singular(rows_h)):
        k = int(np.flatnonzero(_actuation_singular(rows_h))[0])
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
    condition = np.linalg.cond(rows_h)
    J0 = branch_jacobian([1, 1, 1], [Q, E0, C0], jam_pose[:2])
    angle0 = math.atan2(*(E0 - Q)[::-1])
    pts_jam = robot.joint_points(jam_pose)
    J_all = [branch_jacobian([1, 1, 1], pts_jam[i], jam_pose[:2]) for i in range(3)]
    rows_jam = _planar_rows(J_all, robot.active)
    l2 = float(robot.l2)
    if _branch_singular(J0):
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
            if _branch_singular(Jn):
                status[k] = RecoveryStatus.SINGULAR
                continue
            if np.sign(np.linalg.det(Jn)) != sign0:
                status[k] = RecoveryStatus.WORKING_MODE
                continue
            rows = rows_h[k].copy()
            inv_n = np.linalg.inv(Jn)
            rows[branch] = inv_n[0]
            if _actuation_singular(rows) or np.sign(np.linalg.det(rows)) != sign_a:
                status[k] = RecoveryStatus.ACTUATION_SINGULAR
                continue
            status[k] = RecoveryStatus.FOLLOWED
            turn = math.atan2(*(E - Q)[::-1]) - angle0
            last = turn = last + (turn - last + math.pi) % (2 * math.pi) - math.pi
            backup_angle[k] = turn
            pts[k, branch] = [Q + _rot2(turn) @ (A0 - Q), E, C]
            backup_rate[k] = inv_n[0] @ twists[k]
            active_rates[k] = rows @ twists[k]
            det_ratio[k] = abs(np.linalg.det(rows_h[k]) / np.linalg.det(rows))
            condition[k] = np.linalg.cond(rows)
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
