"""The reconfigured branch: the chain after the jam as a product of exponentials from the jam.

The jammed joint is rigid and the backup a new joint on its link (revolute, or prismatic: a
slider along the design direction); every screw is the
joint's screw at the jam and every value is measured from it. Its inverse kinematics is
Newton's method by continuation from the jam configuration (:meth:`ReconfiguredBranch.follow`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from ..checks import check_array
from ..kinematics import (
    IK_RESIDUAL,
    MAX_NEWTON_STEP,
    STEP_ANGLE,
    STEP_LENGTH,
    ChainKinematics,
    platform_rotation,
    pose_error,
    pose_from_platform,
    products_of_exponentials,
    twist_columns,
)
from ..screws import unit_free_jacobian

__all__ = [
    "NEWTON_ITERATIONS",
    "RETRY_FACTOR",
    "ReconfiguredBranch",
    "ReconfiguredKinematics",
]

#: Newton iterations allowed per continuation step of the new chain (it usually needs 2-4).
NEWTON_ITERATIONS = 30
#: How many times shorter the continuation steps are on the second try of an instant.
RETRY_FACTOR = 4


@dataclass(frozen=True, kw_only=True)
class ReconfiguredKinematics(ChainKinematics):
    """The forward kinematics of a branch after the jam (:meth:`ReconfiguredBranch.kinematics`).

    The :class:`~ftjam.kinematics.ChainKinematics` of the new chain, with its twist columns
    and the jammed joint's point.

    Attributes
    ----------
    axes, points, R, P, link_R, link_t : numpy.ndarray
        Those of :class:`~ftjam.kinematics.ChainKinematics`, for the new chain.
    J : numpy.ndarray, shape (N, 6, 6)
        The twist columns of the moving joints in chain order (the new branch Jacobian).
    frozen : numpy.ndarray, shape (N, 3)
        The jammed joint's point, carried by its link.
    """

    J: np.ndarray
    frozen: np.ndarray


@dataclass(frozen=True, eq=False)
class ReconfiguredBranch:
    r"""A branch after the jam: the jammed joint rigid, the backup a new active joint.

    The chain runs from the base through the joints of the branch in order, with the backup
    inserted on link ``link`` (between joints ``link - 1`` and ``link``, counted from 0; before
    joint 0 on the base) and the jammed joint frozen. Its
    six moving joints (the five that did not jam and the backup) have the screws they have at
    the jam (a revolute backup ``[a; a x (P - A)]``, a prismatic one ``[0; a]``); their values
    ``theta`` are measured from the jam (radians, or metres for a prismatic joint), so that
    ``theta = 0`` is the jam configuration, and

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
        Which moving joints are prismatic (the backup's entry: a slider, ``type = "P"``).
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
    length_scale : float
        The model's :attr:`~ftjam.kinematics.ParallelManipulator.length_scale` ``L``: Newton's
        method works on the unit-free error ``[e_R; (P_t - P) / L]`` and Jacobian
        (:func:`ftjam.screws.unit_free_jacobian`), so its stop (``IK_RESIDUAL``) and its
        steps do not depend on the unit of length.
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
    length_scale: float

    @property
    def backup_position(self):
        """Index of the backup among the moving joints, int."""
        return self.order.index(-1)

    @property
    def backup_type(self):
        """The backup's joint type, ``"R"`` (revolute) or ``"P"`` (prismatic, a slider), str."""
        return "P" if bool(self.prismatic[self.backup_position]) else "R"

    def backup_frame(self, theta):
        """The backup's point and axis in the world at values ``theta`` of the new chain.

        The point is fixed on the link that carries the backup (it moves with the joints before
        it in the chain); for a slider, the carriage is at ``point + theta_r axis``.

        Parameters
        ----------
        theta : array_like, shape (N, 6)

        Returns
        -------
        point, axis : numpy.ndarray, shape (N, 3)
        """
        fk = self.kinematics(theta)
        r = self.backup_position
        point = np.einsum("nij,j->ni", fk.link_R[:, r], self.points[r]) + fk.link_t[:, r]
        return point, fk.axes[:, r]

    def theta(self, backup_angle, joint_values):
        """The moving joints' values from the jam, in chain order, from readings and angle.

        Parameters
        ----------
        backup_angle : array_like, shape (...)
            The backup's value (radians, or metres for a slider; 0 at the jam).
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
        ReconfiguredKinematics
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
        # the frozen joint moves with the link after the moving joints before it (the backup
        # is before it when it sits on a link up to the jammed joint's)
        before = sum(1 for k in self.order if 0 <= k < self.joint)
        before += int(self.link <= self.joint)
        return ReconfiguredKinematics(
            **{f.name: getattr(fk, f.name) for f in fields(fk)},
            J=twist_columns(fk.axes, fk.points, fk.P, prismatic),
            frozen=np.einsum("nij,j->ni", fk.link_R[:, before], self.frozen_point)
            + fk.link_t[:, before],
        )

    def pose(self, backup_angle, joint_values):
        """The platform pose that the new chain reaches at a backup angle and joint readings.

        Parameters
        ----------
        backup_angle : array_like, shape () or (M,)
            Radians (metres for a slider), 0 at the jam.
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
        out = pose_from_platform(fk.R, fk.P)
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
        J = self.kinematics(th.reshape(-1, 6)).J
        return J[0] if single else J

    def _newton(self, theta, R_t, p_t):
        r"""Newton's method from ``theta`` to the pose ``(R_t, p_t)``; None if it fails.

        Unit-free, as the model's (:func:`ftjam.kinematics.pose_error`): with
        ``L = length_scale``, ``e = [rotvec(R_t R^T); (p_t - P) / L]``,
        ``J~ = D_t J D_q`` and the step ``D_q J~^{-1} e`` (at most
        :data:`ftjam.kinematics.MAX_NEWTON_STEP` in every unit-free component); it stops when
        ``max |e| < IK_RESIDUAL``. Returns the values and the Jacobian ``J`` (in the model's
        units) there. The step, its cap and the stop are the model's, so that the new chain
        and the model's inverse kinematics decide alike; ``scipy.optimize.root`` has neither
        this cap nor this stop.
        """
        theta = theta.copy()
        L = float(self.length_scale)
        col = np.where(self.prismatic, L, 1.0)
        for _ in range(NEWTON_ITERATIONS + 1):
            fk = self.kinematics(theta[None])
            err = pose_error(R_t, p_t, fk.R[0], fk.P[0], L)
            res = float(np.abs(err).max())
            if not math.isfinite(res):
                return None
            J = fk.J[0]
            Ju = unit_free_jacobian(J, L, self.prismatic)
            try:
                step = np.linalg.solve(Ju, err)
            except np.linalg.LinAlgError:
                step = np.linalg.lstsq(Ju, err, rcond=None)[0]
            big = float(np.abs(step).max())
            if big > MAX_NEWTON_STEP:
                step *= MAX_NEWTON_STEP / big
            theta += step * col  # a converged solve takes one more step: the error squares
            if res < IK_RESIDUAL:
                return theta, J
        return None

    def follow(self, theta, start_pose, pose):
        """Continuation of the new chain from ``theta`` at ``start_pose`` to ``pose``.

        Along the straight line of poses between them, in steps of at most
        :data:`~ftjam.kinematics.STEP_ANGLE` degrees and :data:`~ftjam.kinematics.STEP_LENGTH`
        times :attr:`size`, each solved by Newton's method; a failure is retried once with
        steps :data:`RETRY_FACTOR` times shorter (:meth:`follow_steps` gives every step).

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
        out = self.follow_steps(theta, start_pose, pose)
        return None if out is None else (out[1][-1], out[2][-1])

    def follow_steps(self, theta, start_pose, pose):
        """:meth:`follow`, with the poses, values and Jacobians of every continuation step.

        Parameters
        ----------
        theta : array_like, shape (6,)
            The new chain's values at ``start_pose``.
        start_pose, pose : array_like, shape (6,)

        Returns
        -------
        tuple of numpy.ndarray or None
            ``targets`` (n, 6), the poses of the steps (the last one ``pose``), ``thetas``
            (n, 6) and ``jacobians`` (n, 6, 6) there; None if Newton's method does not
            converge.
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
            th, targets, thetas, jacobians = theta, [], [], []
            for s in range(1, steps + 1):
                target = start + (s / steps) * delta
                out = self.solve(th, target)
                if out is None:
                    break
                th = out[0]
                targets.append(target)
                thetas.append(out[0])
                jacobians.append(out[1])
            else:
                return np.array(targets), np.array(thetas), np.array(jacobians)
        return None

    def solve(self, theta, pose):
        """Newton's method of the new chain from ``theta`` to ``pose`` (one continuation step).

        Parameters
        ----------
        theta : array_like, shape (6,)
            A starting configuration close to the solution.
        pose : array_like, shape (6,)

        Returns
        -------
        tuple of (numpy.ndarray, numpy.ndarray) or None
            The values (6,) and the Jacobian (6, 6) there, or None if it does not converge.
        """
        pose = np.asarray(pose, dtype=float)
        return self._newton(np.asarray(theta, dtype=float), platform_rotation(*pose[:3]), pose[3:])
