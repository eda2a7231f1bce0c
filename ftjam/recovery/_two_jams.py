r"""Two jams along a path: two backups take over, at two instants or together.

:func:`simulate_jams` (``simulate_jam(..., jams=[...])``) follows the path with the healthy
manipulator up to the first jam, then with the new chain of its branch (as
:func:`~ftjam.recovery.simulate_jam` does), and from the second jam on with both backups:

* **in two branches**, each branch has its own new chain
  (:class:`~ftjam.recovery.ReconfiguredBranch`), built from the healthy branch at its own jam;
* **in one branch**, the second chain is built at the second jam from the first: its moving
  joints are the first chain's, the second jammed joint frozen and the second backup inserted
  on its link (after the first backup when both sit on one link), every screw the one it has at
  the second jam and every value measured from there.

Each chain's inverse kinematics is continued from its last configuration followed, as for one
jam; the statuses are those of one jam (:class:`RecoveryStatus`): an instant is *unreachable*,
*singular* or in *another working mode* when one chain is, and following stops at the first
actuation singularity of the rows ``J_a^{-1}`` in service (both chains' rows in their slots),
sampled between the instants as for one jam. At the second jam the chains in service are first
continued to its pose (the pose is interpolated between instants when the jam falls between
them); an actuation singularity on that stretch is caught at its end.

``det_ratio`` is ``|det J_a|`` in service over the healthy one's at every instant. At each jam
the signed ratio ``N^T c_r / N^T c_j`` of that jam alone, of the manipulator as it is just before
it (its chains where a branch jammed already), is :attr:`JamEvent.ratio`: at the second jam
``det_ratio`` is the ratio just before it times that ratio's magnitude. When both jam together
(the same ``at``), every chain starts in the healthy configuration and the ratio at the jam is
the one of two jams at once (:func:`ftjam.failure.jams_ratio_det`): the product of the two
single ratios of eq. (12) across branches (the rows of ``J_a^{-1}`` of a branch change by
combinations of that branch's own rows), the ratio of 2 x 2 determinants ``|det N^T C_r| /
|det N^T C_j|`` in one branch. Away from a jam the configurations of the chains differ from the
healthy branches' at the same pose, and neither identity holds there: ``det_ratio`` is then the
ratio of determinants of the two manipulators as they are.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field

import numpy as np

from ..checks import TOL, check_axis, check_index
from ..failure import constraint_wrench
from ..kinematics import ParallelManipulator
from ..screws import prismatic_column, revolute_column, unit_free_inverse
from ._chain import ReconfiguredBranch
from ._crossing import ServiceRows, _stacked_rows, crossed
from ._path import _check_path, _jam_instant, path_twists
from ._status import REASONS, RecoveryStatus, _actuation_singular, _branch_singular

__all__ = ["JamEvent", "JamsSimulation", "simulate_jams"]


@dataclass(frozen=True, eq=False)
class JamEvent:
    """One jam of :func:`simulate_jams`.

    Attributes
    ----------
    branch, joint : int
        0-based branch and jammed joint.
    at : float
        The time of the jam, seconds.
    index : int
        The first instant in service with its backup.
    pose : numpy.ndarray, shape (6,)
        The pose at the jam.
    slot : int
        The jammed joint's index in the six active rates (the backup's after the jam).
    location : BackupLocation
    axis : numpy.ndarray, shape (3,)
        The backup's unit axis in the world frame at the design pose.
    axis_source : str
        ``"given"``, ``"s_opt"`` (the single combination over the path's poses) or ``"pair"``
        (the combination of a pair of backups in one branch, :func:`ftjam.study.branch_pair`).
    ratio : float
        The signed ratio ``N^T c_r / N^T c_j`` of this jam alone, at the jam, of the
        manipulator as it is just before it (eq. 12 with its sign).
    backup_type : str
    """

    branch: int
    joint: int
    at: float
    index: int
    pose: np.ndarray
    slot: int
    location: object
    axis: np.ndarray
    axis_source: str
    ratio: float
    backup_type: str


@dataclass(frozen=True, eq=False)
class JamsSimulation:
    """Two jams along a path and their backups taking over (:func:`simulate_jams`).

    Attributes
    ----------
    times, poses, twists : numpy.ndarray
        As in :class:`JamSimulation`.
    status : numpy.ndarray of int, shape (T,)
        :class:`RecoveryStatus` values.
    followed : numpy.ndarray of bool, shape (T,)
    det_ratio : numpy.ndarray, shape (T,)
        ``|det J_a|`` in service over that of the healthy manipulator (1 before the first jam,
        NaN where not followed).
    condition : numpy.ndarray, shape (T,)
        The unit-free condition number of ``J_a`` in service.
    active_rates, healthy_active_rates : numpy.ndarray, shape (T, 6)
        ``J_a^{-1} xdot`` in service (each backup in its jammed joint's slot) and healthy.
    backup_values, backup_rates : numpy.ndarray, shape (T, 2)
        Each backup's value from its jam (radians, or metres for a slider) and rate; 0 before
        its jam.
    backup_points, backup_axes : numpy.ndarray, shape (T, 2, 3)
        Each backup's point and axis in the world (NaN before its jam and where not followed).
    jams : tuple of JamEvent
        The two jams, in the order they happen.
    stopped_at : int or None
        The first instant at an actuation singularity, or None.
    chains : dict of int to ReconfiguredBranch
        The last chain of each jammed branch.
    model : ParallelManipulator
    """

    times: np.ndarray
    poses: np.ndarray
    twists: np.ndarray
    status: np.ndarray
    followed: np.ndarray
    det_ratio: np.ndarray
    condition: np.ndarray
    active_rates: np.ndarray
    healthy_active_rates: np.ndarray
    backup_values: np.ndarray
    backup_rates: np.ndarray
    backup_points: np.ndarray
    backup_axes: np.ndarray
    jams: tuple
    stopped_at: int | None
    chains: dict = field(repr=False)
    model: ParallelManipulator = field(repr=False)

    @property
    def T(self):
        """Number of instants."""
        return self.times.shape[0]

    @property
    def same_branch(self):
        """Whether both jams are in one branch."""
        return self.jams[0].branch == self.jams[1].branch

    @property
    def exponent(self):
        """The length exponent of ``det_ratio`` after both jams (its unit)."""
        types = self.model.joint_types
        return sum(types[j.branch][j.joint] == "P" for j in self.jams) - sum(
            j.backup_type == "P" for j in self.jams
        )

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
        """The instants that are not followed: ``(index, time, status, reason)`` each."""
        return [
            (int(k), float(self.times[k]), RecoveryStatus(int(self.status[k])), self.reason(k))
            for k in np.flatnonzero(~self.followed)
        ]

    def to_dict(self, arrays=True):
        """A JSON-ready summary (NaN and infinities as None; no negative zeros).

        Parameters
        ----------
        arrays : bool, optional
            Include the series of every instant (times, statuses, ratios, conditions, the
            backups' values and rates).

        Returns
        -------
        dict
        """

        def num(x):
            x = float(x)
            return x + 0.0 if math.isfinite(x) else None

        def series(a):
            return [num(x) for x in np.ravel(a)] if np.ndim(a) == 1 else [series(r) for r in a]

        out = {
            "model": self.model.name,
            "instants": self.T,
            "jams": [
                {
                    "branch": j.branch,
                    "joint": j.joint,
                    "at": num(j.at),
                    "index": j.index,
                    "slot": j.slot,
                    "location": j.location.name,
                    "backup_type": j.backup_type,
                    "axis": series(j.axis),
                    "axis_source": j.axis_source,
                    "ratio_at_jam": num(j.ratio),
                }
                for j in self.jams
            ],
            "same_branch": self.same_branch,
            "followed": int(np.count_nonzero(self.followed)),
            "stopped_at": self.stopped_at,
            "failures": [
                {"index": k, "time": t, "status": s.name, "reason": r}
                for k, t, s, r in self.failures()
            ],
        }
        after = self.followed & (np.arange(self.T) >= self.jams[1].index)
        out["det_ratio_after_both"] = (
            {"min": num(self.det_ratio[after].min()), "max": num(self.det_ratio[after].max())}
            if after.any()
            else None
        )
        if arrays:
            out["times"] = series(self.times)
            out["status"] = [RecoveryStatus(int(s)).name for s in self.status]
            out["det_ratio"] = series(self.det_ratio)
            out["condition"] = series(self.condition)
            out["backup_values"] = series(self.backup_values)
            out["backup_rates"] = series(self.backup_rates)
        return out


def _check_jams(model, jams, resolve):
    """The jams as ``(branch, joint, at, location, axis)``: two, distinct, each active."""
    try:
        jams = list(jams)
    except TypeError as exc:
        raise ValueError(f"jams must be a sequence of (branch, joint, at, location[, axis]), "
                         f"got {jams!r}") from exc  # fmt: skip
    if len(jams) != 2:
        raise ValueError(f"jams must hold two jams, got {len(jams)}")
    out = []
    for n, jam in enumerate(jams):
        try:
            items = list(jam)
        except TypeError:
            items = []
        if len(items) not in (4, 5):
            raise ValueError(
                f"jams[{n}] must be (branch, joint, at, location) or (branch, joint, at, "
                f"location, axis), got {jam!r}"
            )
        branch = check_index(items[0], model.n_branches, f"jams[{n}] branch", of="branches")
        joint = check_index(items[1], model.n_joints, f"jams[{n}] joint")
        if joint not in model.active[branch]:
            raise ValueError(
                f"jams[{n}]: joint = {joint} is not an active joint of branch {branch} of "
                f"{model.name} (active: {list(model.active[branch])})"
            )
        try:
            location = resolve(model, items[3], branch)
        except ValueError as exc:
            raise ValueError(f"jams[{n}]: {exc}") from None
        axis = None
        if len(items) == 5 and items[4] is not None:
            axis = check_axis(items[4], f"jams[{n}] axis")
        out.append((branch, joint, items[2], location, axis))
    if (out[0][0], out[0][1]) == (out[1][0], out[1][1]):
        raise ValueError(f"jams must jam two different joints, got joint {out[0][1]} of branch "
                         f"{out[0][0]} twice")  # fmt: skip
    return out


def _build_chain(model, branch, joint, location, axis, jam_pose, base):
    """The new chain of a jam at ``jam_pose``, on the healthy branch or on ``base``.

    ``base`` is None (the branch is healthy) or ``(chain, theta, serving, first_pose)``: the
    branch's current chain, its values at the jam, which of its columns serves each active
    joint of the branch, and the pose of its own jam. Returns the chain, its ``serving``, the
    Jacobian before the jam, the jammed column's index there, the backup's column at the jam.
    """
    k_link = model.link_index(location.link)
    slider = location.type == "P"
    active = model.active[branch]
    if base is None:
        ch = model.chains(jam_pose)
        axes_b, points_b = ch.axes[branch], ch.points[branch]
        prismatic_b = np.array([t == "P" for t in model.joint_types[branch]])
        q_ref = ch.q[branch].copy()
        jam_R, jam_P = ch.R[branch].copy(), ch.P[branch].copy()
        base_point = model.base_points[branch].copy()
        A_w = location.position(model, jam_pose, branch)
        a_w = location.R_r(model, jam_pose, None, branch) @ axis
        J_before = model.branch_jacobians(jam_pose)[branch]
        idx, p = joint, k_link
        serving_b = list(active)
    else:
        chain, theta, serving_b, first_pose = base
        fk = chain.kinematics(theta[None])
        axes_b = fk.axes[0]
        points_b = np.einsum("kij,kj->ki", fk.link_R[0, :6], chain.points) + fk.link_t[0, :6]
        prismatic_b = np.asarray(chain.prismatic).copy()
        q_ref = np.asarray(theta, dtype=float).copy()
        jam_R, jam_P = fk.R[0], fk.P[0]
        base_point = chain.base_point
        idx = chain.order.index(joint)
        # the link of the new backup among the chain's links: after every moving joint before
        # it on the branch (the first backup too when it sits on a link up to this one's)
        p = sum(1 for e in chain.order if (0 <= e < k_link) or (e == -1 and chain.link <= k_link))
        R_l, t_l = fk.link_R[0, p], fk.link_t[0, p]
        A_w = R_l @ location.position(model, first_pose, branch) + t_l
        a_w = R_l @ (location.R_r(model, first_pose, None, branch) @ axis)
        J_before = fk.J[0]
    order = tuple(k for k in range(p) if k != idx) + (-1,)
    order += tuple(k for k in range(p, 6) if k != idx)
    sel = [k if k >= 0 else 0 for k in order]
    c_axes, c_points, c_prismatic = axes_b[sel].copy(), points_b[sel].copy(), prismatic_b[sel]
    r = order.index(-1)
    c_axes[r], c_points[r], c_prismatic[r] = a_w, A_w, slider
    new = ReconfiguredBranch(
        branch=branch,
        joint=idx,
        link=p,
        order=order,
        axes=c_axes,
        points=c_points,
        prismatic=c_prismatic,
        jam_R=jam_R,
        jam_P=jam_P,
        q_jam=q_ref,
        frozen_point=points_b[idx].copy(),
        base_point=base_point,
        size=model.size,
        length_scale=model.length_scale,
    )
    serving = [r if a == joint else order.index(serving_b[n]) for n, a in enumerate(active)]
    c_r = prismatic_column(a_w) if slider else revolute_column(a_w, jam_pose[3:] - A_w)
    N = constraint_wrench(J_before, idx)
    ratio = float(N @ c_r) / float(N @ J_before[:, idx])
    return new, serving, ratio


class _Service(ServiceRows):
    """``J_a^{-1}`` in service with several new chains, and its measure ``g``.

    ``chains``: a list of ``(chain, serving)``; a configuration is the chains' values side by
    side (6 each), and ``J_new`` a list of their Jacobians.
    """

    def __init__(self, model, chains, prismatic):
        super().__init__(model, None, prismatic)
        self.chains = chains

    def rows(self, poses, J_new, inv_h=None):
        if inv_h is None:
            inv_h = np.linalg.inv(self.model.branch_jacobians(poses))
        rows = _stacked_rows(inv_h, self.model.active)
        for (chain, serving), J in zip(self.chains, J_new, strict=True):
            inv_n = np.linalg.inv(J)
            first = sum(len(a) for a in self.model.active[: chain.branch])
            for n, col in enumerate(serving):
                rows[:, first + n] = inv_n[:, col]
        return rows

    def _probes(self, poses, thetas):
        g = np.full(len(poses), np.inf)
        solved = [self._solve(th, pose) for th, pose in zip(thetas, poses, strict=True)]
        ok = [i for i, out in enumerate(solved) if out is not None]
        if ok:
            J_new = [np.array([solved[i][c] for i in ok]) for c in range(len(self.chains))]
            try:
                g[ok] = self.measure(poses[ok], J_new)
            except ValueError:
                pass
        return g

    def _solve(self, theta, pose):
        """Newton's method of every chain at ``pose`` from ``theta``; their Jacobians or None."""
        Js = []
        for c, (chain, _) in enumerate(self.chains):
            out = chain.solve(theta[6 * c : 6 * c + 6], pose)
            if out is None:
                return None
            Js.append(out[1])
        return Js


def simulate_jams(model, poses, times, jams, progress=False, resolve=None, default_axis=None):
    r"""Simulate two jams along a path and the two backups taking over (module notes).

    Parameters
    ----------
    model : ParallelManipulator
    poses : array_like, shape (T, 6)
    times : array_like, shape (T,)
    jams : sequence of tuple
        Two jams ``(branch, joint, at, location)`` or ``(branch, joint, at, location, axis)``:
        0-based branch and active joint, the time, the backup's location (or its name) and
        axis (world frame at the home pose; by default ``s_opt`` of the branch and location
        over the path's poses for jams in two branches, the pair's combined axes of
        :func:`ftjam.study.branch_pair` for two jams in one branch). The same time twice: both
        jam together.
    progress : bool, optional
        Show a progress bar (on standard error) over the instants after the first jam.
    resolve : callable, optional
        ``resolve(model, location, branch)``: the :class:`~ftjam.backups.BackupLocation` of a
        location or its name (the check of :func:`simulate_jam` if omitted).
    default_axis : callable, optional
        ``default_axis(model, poses, branch, location)``: ``s_opt`` of a single jam (that of
        :func:`simulate_jam` if omitted).

    Returns
    -------
    JamsSimulation

    Raises
    ------
    ValueError
        As :func:`simulate_jam`, and if ``jams`` does not hold two jams of different joints.
    """
    if not isinstance(model, ParallelManipulator):
        raise ValueError(f"model must be a ParallelManipulator, got {type(model).__name__}")
    if resolve is None or default_axis is None:
        from ._choice import _default_axis, _resolve_location

        resolve = _resolve_location if resolve is None else resolve
        default_axis = _default_axis if default_axis is None else default_axis
    poses, times = _check_path(poses, times)
    T = poses.shape[0]
    given = _check_jams(model, jams, resolve)
    instants = [_jam_instant(times, poses, at) for _, _, at, _, _ in given]
    order = sorted(range(2), key=lambda n: (instants[n][1], n))
    given = [given[n] for n in order]
    instants = [instants[n] for n in order]
    try:
        J_h = model.branch_jacobians(poses)
    except ValueError as exc:
        raise ValueError(f"poses: the healthy manipulator cannot follow the path: {exc}") from None
    inv_h = np.linalg.inv(J_h)
    rows_h = _stacked_rows(inv_h, model.active)
    L = model.length_scale
    act_h = model._active_prismatic
    bad = np.flatnonzero(_actuation_singular(rows_h, L, act_h))
    if bad.size:
        raise ValueError(
            f"poses: pose {int(bad[0])} of the path is an actuation singularity of the healthy "
            "manipulator (its stacked rows J_a^-1 are singular)"
        )
    axes, sources = _axes(model, poses, given, default_axis)
    twists = path_twists(poses, times)
    active_h = np.einsum("tij,tj->ti", rows_h, twists)
    slots = [sum(len(a) for a in model.active[:b]) + model.active[b].index(j) for b, j, *_ in given]
    act_n = act_h.copy()

    status = np.zeros(T, dtype=np.int8)
    status[:] = RecoveryStatus.HEALTHY
    det_ratio, condition = np.ones(T), np.linalg.cond(unit_free_inverse(rows_h, L, act_h))
    active_rates = active_h.copy()
    backup_values, backup_rates = np.zeros((T, 2)), np.zeros((T, 2))
    backup_points = np.full((T, 2, 3), np.nan)
    backup_axes = np.full((T, 2, 3), np.nan)
    state = {}  # branch -> dict(chain, serving, theta, sign, first_pose, backups)
    events, ev, stopped, done = [], 0, None, False
    service, trail, start = None, None, None
    for k in _progress(range(instants[0][0], T), progress, T - instants[0][0]):
        while ev < 2 and instants[ev][0] == k:
            b, j, _, loc, _ = given[ev]
            _, at, jam_pose = instants[ev]
            if state and not np.array_equal(start, jam_pose):
                for s in state.values():  # the chains in service, continued to the jam's pose
                    out = s["chain"].follow(s["theta"], start, jam_pose)
                    if out is None:
                        status[k:] = RecoveryStatus.UNREACHABLE
                        done = True
                        break
                    s["theta"] = out[0]
                if done:
                    break
            base = None
            if b in state:
                s = state[b]
                base = (s["chain"], s["theta"], s["serving"], s["first_pose"])
            chain, serving, ratio = _build_chain(model, b, j, loc, axes[ev], jam_pose, base)
            act_n[slots[ev]] = loc.type == "P"
            J0 = chain.kinematics(np.zeros((1, 6))).J[0]
            if _branch_singular(J0, L, chain.prismatic):
                status[k:] = RecoveryStatus.SINGULAR_RECONFIGURATION
                done = True
            # the backups the chain carries: (jam number, column, offset of the value)
            carried = [(ev, chain.order.index(-1), 0.0)]
            if base is not None:
                s = state[b]
                carried += [
                    (n, chain.order.index(col), float(s["theta"][col]) + off)
                    for n, col, off in s["backups"]
                ]
            state[b] = {
                "chain": chain,
                "serving": serving,
                "theta": np.zeros(6),
                "sign": np.sign(np.linalg.det(J0)),
                "first_pose": jam_pose if base is None else state[b]["first_pose"],
                "backups": carried,
            }
            events.append(
                JamEvent(
                    b,
                    j,
                    at,
                    instants[ev][0],
                    jam_pose,
                    slots[ev],
                    loc,
                    axes[ev],
                    sources[ev],
                    ratio,
                    loc.type,
                )  # fmt: skip
            )
            ev += 1
            if done:
                break
            chains = [(s["chain"], s["serving"]) for s in state.values()]
            service = _Service(model, chains, act_n.copy())
            J_now = [s["chain"].kinematics(s["theta"][None]).J for s in state.values()]
            g0 = service.measure(jam_pose[None], J_now)
            service.sign = float(np.sign(g0[0])) or 1.0
            trail = [(jam_pose, _theta(state), abs(float(g0[0])))]
            start = jam_pose
        if done:
            break
        if trail[-1][2] <= TOL:
            stopped = k
            break
        outs = [s["chain"].follow_steps(s["theta"], start, poses[k]) for s in state.values()]
        if any(o is None for o in outs):
            status[k] = RecoveryStatus.UNREACHABLE
            continue
        ends = [o[2][-1] for o in outs]
        chains_now = list(state.values())
        if any(
            _branch_singular(J, L, s["chain"].prismatic)
            for J, s in zip(ends, chains_now, strict=True)
        ):
            status[k] = RecoveryStatus.SINGULAR
            continue
        if any(
            np.sign(np.linalg.det(J)) != s["sign"] for J, s in zip(ends, chains_now, strict=True)
        ):
            status[k] = RecoveryStatus.WORKING_MODE
            continue
        fresh = _fresh(service, state, outs, start, poses[k], inv_h[k])
        if crossed(service, trail, fresh):
            stopped = k
            break
        status[k] = RecoveryStatus.FOLLOWED
        for s, o in zip(state.values(), outs, strict=True):
            s["theta"] = o[1][-1]
        start = poses[k]
        trail = (trail + fresh)[-2:]
        # the measurements at this instant
        rows_n = service.rows(poses[k][None], [J[None] for J in ends], inv_h[k][None])[0]
        det_ratio[k] = abs(np.linalg.det(rows_h[k]) / np.linalg.det(rows_n))
        active_rates[k] = rows_n @ twists[k]
        condition[k] = np.linalg.cond(unit_free_inverse(rows_n[None], L, act_n)[0])
        for s, J in zip(state.values(), ends, strict=True):
            rates = np.linalg.solve(J, twists[k])
            fk = s["chain"].kinematics(s["theta"][None])
            for n, col, off in s["backups"]:
                backup_values[k, n] = off + s["theta"][col]
                backup_rates[k, n] = rates[col]
                backup_axes[k, n] = fk.axes[0, col]
                backup_points[k, n] = fk.link_R[0, col] @ s["chain"].points[col] + fk.link_t[0, col]
    if stopped is not None:
        status[stopped:] = RecoveryStatus.ACTUATION_SINGULAR
    first = instants[0][0]
    lost = (np.arange(T) >= first) & (status != RecoveryStatus.FOLLOWED)
    for arr in (det_ratio, condition, backup_values, backup_rates, active_rates):
        arr[lost] = np.nan
    followed = (status == RecoveryStatus.HEALTHY) | (status == RecoveryStatus.FOLLOWED)
    if len(events) < 2:  # stopped before the second jam: it is stated all the same
        for n in range(len(events), 2):
            b, j, _, loc, _ = given[n]
            _, at, jam_pose = instants[n]
            events.append(JamEvent(b, j, at, instants[n][0], jam_pose, slots[n], loc, axes[n],
                                   sources[n], math.nan, loc.type))  # fmt: skip
    return JamsSimulation(
        times=times,
        poses=poses,
        twists=twists,
        status=status,
        followed=followed,
        det_ratio=det_ratio,
        condition=condition,
        active_rates=active_rates,
        healthy_active_rates=active_h,
        backup_values=backup_values,
        backup_rates=backup_rates,
        backup_points=backup_points,
        backup_axes=backup_axes,
        jams=tuple(events),
        stopped_at=stopped,
        chains={b: s["chain"] for b, s in state.items()},
        model=model,
    )


def _progress(iterable, show, total):
    if not show:
        return iterable
    from tqdm import tqdm

    return tqdm(iterable, total=total, desc="simulate", unit="instant", file=sys.stderr,
                disable=None)  # fmt: skip


def _theta(state):
    """The chains' values side by side."""
    return np.concatenate([s["theta"] for s in state.values()])


def _fresh(service, state, outs, start, pose, inv_end):
    """The points of one interval for the crossing test: every chain's steps, or the end."""
    n = {len(o[0]) for o in outs}
    targets = outs[0][0]
    if len(n) == 1 and len(targets) > 1:
        ths = np.concatenate([o[1] for o in outs], axis=1)
        g = np.full(len(targets), np.inf)
        g[-1] = service.measure(pose[None], [o[2][-1:] for o in outs], inv_end[None])[0]
        try:
            g[:-1] = service.measure(targets[:-1], [o[2][:-1] for o in outs])
        except ValueError:
            pass
        return [(targets[i], ths[i], float(g[i])) for i in range(len(g))]
    theta = _theta(state)
    end = np.concatenate([o[1][-1] for o in outs])
    g_end = service.measure(pose[None], [o[2][-1:] for o in outs], inv_end[None])[0]
    mid = 0.5 * (start + pose)
    solved = service._solve(0.5 * (theta + end), mid)
    g_mid = np.inf
    if solved is not None:
        try:
            g_mid = service.measure(mid[None], [J[None] for J in solved])[0]
        except ValueError:
            pass
    return [(mid, end, g_mid), (pose, end, float(g_end))]


def _axes(model, poses, given, default_axis):
    """Each jam's axis: given, or the default (``s_opt``; the pair's in one branch)."""
    axes = [g[4] for g in given]
    sources = ["given" if a is not None else None for a in axes]
    (b1, j1, _, l1, _), (b2, j2, _, l2, _) = given
    if b1 == b2 and (axes[0] is None or axes[1] is None):
        from ..failure import RestorationRule
        from ..study import branch_pair

        pair = branch_pair(model, poses, b1, (j1, j2), (l1, l2), RestorationRule.for_model(model))
        if pair.axes is None:
            raise ValueError(
                f"jams: no axes help at locations {l1.name!r} and {l2.name!r}: every pair case "
                f"of joints {j1} and {j2} of branch {b1} along the path is zero there"
            )
        for n in range(2):
            if axes[n] is None:
                axes[n], sources[n] = pair.axes[n], "pair"
    for n in range(2):
        if axes[n] is None:
            b, _, _, loc, _ = given[n]
            axes[n], sources[n] = default_axis(model, poses, b, loc), "s_opt"
    return axes, sources
