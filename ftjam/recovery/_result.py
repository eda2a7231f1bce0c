"""The result of a jam along a path: :class:`JamSimulation`, its torques, drawing and summary."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..backups import BackupLocation
from ..checks import check_array, check_index
from ..failure import (
    CASE_CLASSES,
    RestorationRule,
    batched_backup_rows,
    constraint_wrench,
    ratio_unit,
    torque_ratios,
    unit_free_ratios,
)
from ..kinematics import ParallelManipulator
from ._chain import ReconfiguredBranch
from ._status import REASONS, RecoveryStatus

__all__ = ["JamSimulation"]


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
    backup_value : numpy.ndarray, shape (T,)
        The backup's joint value from the jam: its angle in radians (a revolute backup) or its
        displacement in metres along its axis (a slider, ``backup_type == "P"``); 0 before and
        at the jam (:attr:`backup_units`). :attr:`backup_angle` is the same for a revolute one.
    joint_rates : numpy.ndarray, shape (T, n_branches, 6)
        ``iJ^{-1} xdot`` of every branch (the jammed joint's rate is 0 after the jam).
    backup_rate : numpy.ndarray, shape (T,)
        Radians per second (metres per second for a slider), 0 before the jam.
    active_rates : numpy.ndarray, shape (T, 6)
        ``J_a^{-1} xdot`` of the manipulator in service, branch by branch in the order of the
        model's ``active``; after the jam the backup's rate is in slot :attr:`slot`.
    healthy_active_rates : numpy.ndarray, shape (T, 6)
        The same for the healthy manipulator at every instant.
    det_ratio : numpy.ndarray, shape (T,)
        ``|det J_a|`` in service over ``|det J_a|`` of the healthy manipulator (1 before the
        jam): eq. (12) along the path, by determinants.
    condition : numpy.ndarray, shape (T,)
        2-norm condition number of ``J_a`` in service, unit-free: of
        ``D_t J_a D_a`` with the model's ``length_scale`` (:func:`ftjam.screws.unit_free_inverse`
        of ``J_a^{-1}``: the same in any unit of length).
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
        Unit of the ratio (:func:`ftjam.failure.ratio_unit` of the jammed and backup types):
        ``"1"``, ``"m"`` (a revolute backup for a jammed prismatic joint) or ``"1/m"`` (a slider
        for a jammed revolute joint).
    backup_type : str
        ``"R"`` (revolute) or ``"P"`` (prismatic: a slider along the design direction).
    stopped_at : int or None
        The first instant at which the continuation reached or crossed an actuation
        singularity (reported ``ACTUATION_SINGULAR`` with every later instant), or None.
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
    backup_value: np.ndarray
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
    backup_type: str
    stopped_at: int | None
    parallel_jacobians: np.ndarray = field(repr=False)
    healthy_parallel_jacobians: np.ndarray = field(repr=False)
    chain: ReconfiguredBranch = field(repr=False)
    model: ParallelManipulator = field(repr=False)

    @property
    def T(self):
        """Number of instants."""
        return self.times.shape[0]

    @property
    def backup_angle(self):
        """The revolute backup's angle, radians, shape (T,) (:attr:`backup_value`).

        Raises
        ------
        ValueError
            For a prismatic backup, whose value is a displacement in metres.
        """
        if self.backup_type == "P":
            raise ValueError(
                "backup_angle: the backup is prismatic (a slider); its value is a displacement "
                "in metres, backup_value"
            )
        return self.backup_value

    @property
    def backup_units(self):
        """Units of the backup's value, rate and effort, tuple of str.

        ``("rad", "rad/s", "N m")`` for a revolute backup, ``("m", "m/s", "N")`` for a slider.
        """
        return ("m", "m/s", "N") if self.backup_type == "P" else ("rad", "rad/s", "N m")

    @property
    def unit_free_det_ratio(self):
        r"""``det_ratio`` made a pure number by the model's length ``L``, shape (T,).

        The ratio of the determinants of the unit-free ``J~_a``
        (:func:`ftjam.screws.unit_free_inverse` of the stacked rows, in service over healthy):
        after the jam ``f / L`` for a ratio in metres, ``f L`` for one in inverse metres, ``f``
        itself when it is a pure number; 1 before the jam. One axis can show it before and
        after the jam, whatever the joints' kinds.
        """
        power = {"1": 0, "m": 1, "1/m": -1}[self.unit]
        after = np.arange(self.T) >= self.jam_index
        return np.where(after, self.det_ratio / self.model.length_scale**power, self.det_ratio)

    @property
    def jammed_units(self):
        """Units of the jammed joint's value, rate and effort, tuple of str."""
        prismatic = self.model.joint_types[self.branch][self.joint] == "P"
        return ("m", "m/s", "N") if prismatic else ("rad", "rad/s", "N m")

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

    def restoration(self, rule=None):
        r"""The class of the jam's case by the study's restoration rule, at the jam.

        The case "joint ``j`` of this branch jams" at the jam's pose, with the backup at its
        location and axis, classified as the study classifies it
        (:class:`ftjam.failure.RestorationRule`): its ratio of eq. (12) against the zero rule
        within the description's precision, its speed ratio ``1 / f`` and its torque ratio
        ``sum_l |f_l|`` (eq. 23 of "After the jam": the ratios at the same axis of every active
        joint ``l`` of the branch, unit-free by the model's length scale) against the band.

        .. math::

            f_l = \frac{|N_l^T\mathbf{c}_r|}{|N_l^T\mathbf{c}_l|},\qquad
            \text{restored} \iff f_j > 0,\ \frac{1}{\tilde f_j} \le s_{max},\
            \sum_l \tilde f_l \le t_{max}

        Parameters
        ----------
        rule : RestorationRule, optional
            The model's rule (``RestorationRule.for_model``) if omitted.

        Returns
        -------
        dict
            ``class`` (``"restored"``, ``"marginal"`` or ``"unrestorable"``), ``speed_ratio``
            and ``torque_ratio`` (unit-free; ``inf`` for an unrestorable case) and ``rule``.
        """
        model, b = self.model, self.branch
        rule = RestorationRule.for_model(model) if rule is None else rule
        if not isinstance(rule, RestorationRule):
            raise ValueError(f"rule must be a RestorationRule, got {type(rule).__name__}")
        J = model.branch_jacobians(self.jam_pose)[b]
        A = self.location.position(model, self.jam_pose, b)
        a = self.location.R_r(model, self.jam_pose, None, b) @ self.axis
        p = self.jam_pose[3:] - A
        active = model.active[b]
        types = model.joint_types[b]
        N = np.stack([constraint_wrench(J, joint) for joint in active])
        # the rows of eq. (10) in the world frame at the jam (R_r = I there): B a = N^T c_r
        B = batched_backup_rows(N, np.broadcast_to(p, (len(active), 3)), None, self.backup_type)
        proj = np.abs(B @ a)
        norms = np.linalg.norm(B, axis=1)
        forces = np.linalg.norm(N[:, 3:], axis=1)
        f = proj / np.abs(np.einsum("ki,ik->k", N, J[:, list(active)]))
        floors = rule.floors(forces, self.backup_type)
        f = np.where(rule.zero_ratios(proj, norms, floors), 0.0, f)
        units = [ratio_unit(types[joint], self.backup_type) for joint in active]
        one_pose = np.zeros(len(active), dtype=int)
        codes = rule.classify(f, units, one_pose, len(active))
        free = unit_free_ratios(f, units, rule.length)
        k = active.index(self.joint)
        torque = torque_ratios(free, one_pose, len(active))[k]
        speed = 1.0 / free[k] if free[k] > 0 else math.inf
        return {
            "class": CASE_CLASSES[int(codes[k])],
            "speed_ratio": float(speed),
            "torque_ratio": float(torque) if free[k] > 0 else math.inf,
            "rule": rule,
        }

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
        (between joints ``link - 1`` and ``link``, counted from 0), before and after the jam;
        its joints are NaN at an instant that is not followed (there is no configuration to
        draw).

        Returns
        -------
        list of numpy.ndarray
            One array (T, n_points, 3) per branch.
        """
        m = self.model
        q = np.where(np.isnan(self.joint_values), 0.0, self.joint_values)
        healthy = m.forward_kinematics(q).points  # (T, nb, 6, 3)
        corners = m.platform_points(self.poses)
        base = m.base_points
        out = []
        for i in range(m.n_branches):
            pts = healthy[:, i]
            if i == self.branch:
                after = np.arange(self.T) >= self.jam_index
                if np.any(after & self.followed):
                    pts = pts.copy()
                    th = self.chain.theta(
                        np.nan_to_num(self.backup_value), np.nan_to_num(self.joint_values[:, i])
                    )
                    fk = self.chain.kinematics(th)
                    rows = after & self.followed
                    moving = [k for k in self.chain.order if k >= 0]
                    where = [self.chain.order.index(k) for k in moving]
                    pts[np.ix_(rows, moving)] = fk.points[rows][:, where]
                    pts[rows, self.joint] = fk.frozen[rows]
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
            "backup_type": self.backup_type,
            "backup_units": dict(zip(("value", "rate", "effort"), self.backup_units, strict=True)),
            "stopped_at": self.stopped_at,
            "followed_after_jam": int(ok.sum()),
            "not_followed": [
                {"index": k, "time": r(t), "status": s.name.lower(), "reason": why}
                for k, t, s, why in self.failures()
            ],
            "det_ratio_min_after_jam": extreme(np.min, self.det_ratio, ok),
            "det_ratio_max_after_jam": extreme(np.max, self.det_ratio, ok),
            "condition_max_after_jam": extreme(np.max, self.condition, ok),
            "condition_max_before_jam": extreme(np.max, self.condition, ~after),
            "backup_value_min": extreme(np.min, self.backup_value, ok),
            "backup_value_max": extreme(np.max, self.backup_value, ok),
        }
        if arrays:
            out["times"] = series(self.times)
            out["status"] = [RecoveryStatus(int(s)).name.lower() for s in self.status]
            out["det_ratio"] = series(self.det_ratio)
            out["condition"] = series(self.condition)
            out["backup_value"] = series(self.backup_value)
            out["backup_rate"] = series(self.backup_rate)
        return out
