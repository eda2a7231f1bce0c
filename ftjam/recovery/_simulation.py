"""The simulation of a jam along a path of a :class:`~ftjam.kinematics.ParallelManipulator`.

:func:`simulate_jam` follows the path with the healthy manipulator up to the jam, builds the
reconfigured branch there, follows the rest of the path by continuation, and measures the
rates, ``J_a`` and its ratio and condition at every instant (a :class:`JamSimulation`).
"""

from __future__ import annotations

import sys

import numpy as np

from ..checks import TOL, check_axis, check_index
from ..failure import constraint_wrench, ratio_unit
from ..kinematics import ParallelManipulator
from ..screws import prismatic_column, revolute_column, unit_free_inverse
from ._chain import ReconfiguredBranch
from ._choice import _default_axis, _resolve_location
from ._crossing import ServiceRows, _service_rows, _stacked_rows, crossed
from ._path import (
    _check_path,
    _jam_instant,
    circle_path,  # noqa: F401 (the example of simulate_jam draws its path)
    path_twists,
)
from ._result import JamSimulation
from ._status import RecoveryStatus, _actuation_singular, _branch_singular
from ._two_jams import simulate_jams

__all__ = ["simulate_jam"]


def _sample_interval(chain, service, theta, start, pose, out, inv_mid, inv_end):
    """``g`` along one interval of the continuation ``out`` from ``start`` to ``pose``.

    Returns the points of the interval in order (the continuation's steps; for a single step,
    the interval's midpoint first, solved by Newton's method from the mean of its ends'
    values, so that the smallest singular value is sampled between the instants): their poses,
    values and ``g``. ``inv_mid``, ``inv_end``: the healthy branch inverses at the midpoint
    (None: computed here) and at ``pose``. A point the healthy branches or Newton's method miss
    gives no evidence there (``g = inf``); the instant itself, on the path, is always measured.
    """
    targets, ths, Js = out
    g = np.full(len(targets), np.inf)
    g[-1] = service.measure(targets[-1:], Js[-1:], inv_end[None])[0]
    if len(targets) > 1:  # several steps already sample the interval
        try:
            g[:-1] = service.measure(targets[:-1], Js[:-1])
        except ValueError:  # an intermediate pose out of the healthy branches' reach
            pass
        return targets, ths, g
    mid = 0.5 * (start + pose)
    solved = chain.solve(0.5 * (theta + ths[0]), mid)
    g_mid = np.inf
    if solved is not None:
        try:
            known = None if inv_mid is None else inv_mid[None]
            g_mid = service.measure(mid[None], solved[1][None], known)[0]
        except ValueError:  # the midpoint is out of the healthy branches' reach
            pass
    theta_mid = ths[0] if solved is None else solved[0]
    return np.stack([mid, targets[0]]), np.stack([theta_mid, ths[0]]), np.array([g_mid, g[0]])


def _progress(iterable, show, total, desc):
    if not show:
        return iterable
    from tqdm import tqdm

    return tqdm(iterable, total=total, desc=desc, unit="instant", file=sys.stderr, disable=None)


def simulate_jam(
    model,
    poses,
    times,
    *,
    branch=None,
    joint=None,
    at=None,
    location=None,
    axis=None,
    progress=False,
    jams=None,
):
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
        9; normalized here). Default: the ``s_opt`` of :func:`ftjam.combination.combine` for
        the branch and location over the path's poses (eqs. 13-18, with the robust
        realignment where the paper's sense choice is fragile), as the study computes it.
    progress : bool, optional
        Show a progress bar (on standard error) over the instants after the jam.
    jams : sequence of tuple, optional
        **Two jams** instead of one (then ``branch``, ``joint``, ``at``, ``location`` and
        ``axis`` are not given): ``[(branch, joint, at, location), (branch, joint, at,
        location, axis)]``, each with its location and optional axis, at two instants or
        together (the same ``at``), in two branches or in one (:func:`simulate_jams`: the new
        chain or chains, the same statuses, stopped at the first actuation singularity).

    Returns
    -------
    JamSimulation or JamsSimulation
        The second for ``jams``.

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
    if jams is not None:
        single = {"branch": branch, "joint": joint, "at": at, "location": location, "axis": axis}
        named = [k for k, v in single.items() if v is not None]
        if named:
            raise ValueError(f"jams: give the jams in jams only, not {', '.join(named)} too")
        return simulate_jams(model, poses, times, jams, progress, _resolve_location,
                             _default_axis)  # fmt: skip
    missing = [k for k, v in (("branch", branch), ("joint", joint), ("at", at),
                              ("location", location)) if v is None]  # fmt: skip
    if missing:
        raise ValueError(f"{missing[0]} must be given (or two jams in jams)")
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
    L = model.length_scale
    # the prismatic rows of J_a^-1 (healthy, and in service: the backup's row in the jammed
    # joint's slot, prismatic for a slider), for the unit-free tests and condition numbers
    act_h = model._active_prismatic
    bad = np.flatnonzero(_actuation_singular(rows_h, L, act_h))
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
    slider = location.type == "P"
    act_n = act_h.copy()
    act_n[slot] = slider

    # -- the jam and the new chain: the backup between joints k_link - 1 and k_link, the jammed
    # joint rigid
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
    c_axes[pos_r], c_points[pos_r], c_prismatic[pos_r] = a_w, A_w, slider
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
        length_scale=L,
    )
    J_jam_all = model.branch_jacobians(jam_pose)
    J_jam = J_jam_all[branch]
    N = constraint_wrench(J_jam, joint)
    # the backup's column at the jam: a slider [0; a] (eq. 5 without rotation), or [a; a x p_r]
    c_r = prismatic_column(a_w) if slider else revolute_column(a_w, jam_pose[3:] - A_w)
    jam_ratio = float(N @ c_r) / float(N @ J_jam[:, joint])

    # -- continuation after the jam, stopped at the first actuation singularity
    status = np.where(np.arange(T) < jam_index, RecoveryStatus.HEALTHY, 0).astype(np.int8)
    thetas = np.zeros((T, 6))
    J0 = chain.kinematics(np.zeros((1, 6))).J[0]
    service = ServiceRows(model, chain, act_n)
    stopped = None
    if _branch_singular(J0, L, c_prismatic):
        status[jam_index:] = RecoveryStatus.SINGULAR_RECONFIGURATION
    else:
        sign0 = np.sign(np.linalg.det(J0))
        g0 = service.measure(jam_pose[None], J0[None], np.linalg.inv(J_jam_all)[None])
        service.sign = float(np.sign(g0[0])) or 1.0
        trail = [(jam_pose, np.zeros(6), abs(float(g0[0])))]
        theta, start, start_k = np.zeros(6), jam_pose, jam_index - 1
        # the healthy branches at the midpoints of the path's intervals after the jam, at once
        ends = np.vstack([jam_pose[None], poses[jam_index:]])
        try:
            inv_mids = np.linalg.inv(model.branch_jacobians(0.5 * (ends[:-1] + ends[1:])))
        except ValueError:  # a midpoint out of the healthy branches' reach: one at a time
            inv_mids = None
        steps = _progress(range(jam_index, T), progress, T - jam_index, "simulate")
        for k in steps:
            if trail[-1][2] <= TOL:  # the rows in service are singular at the jam itself
                stopped = k
                break
            on_path = inv_mids is not None and start_k == k - 1
            inv_mid = inv_mids[k - jam_index] if on_path else None
            out = chain.follow_steps(theta, start, poses[k])
            if out is None:
                status[k] = RecoveryStatus.UNREACHABLE
                continue
            th, J = out[1][-1], out[2][-1]
            if _branch_singular(J, L, c_prismatic):
                status[k] = RecoveryStatus.SINGULAR
                continue
            if np.sign(np.linalg.det(J)) != sign0:
                status[k] = RecoveryStatus.WORKING_MODE
                continue
            targets, ths, g = _sample_interval(
                chain, service, theta, start, poses[k], out, inv_mid, inv_h[k]
            )
            fresh = [(targets[i], ths[i], float(g[i])) for i in range(len(g))]
            if crossed(service, trail, fresh):
                stopped = k
                break
            status[k] = RecoveryStatus.FOLLOWED
            thetas[k], theta, start, start_k = th, th, poses[k], k
            trail = (trail + fresh)[-2:]
        if stopped is not None:
            status[stopped:] = RecoveryStatus.ACTUATION_SINGULAR

    # -- everything measured at the followed instants, at once
    joint_values = q_h.copy()
    joint_rates = rates_h.copy()
    backup_value = np.zeros(T)
    backup_rate = np.zeros(T)
    active_rates = active_h.copy()
    det_ratio = np.ones(T)
    Ja = Ja_h.copy()
    condition = np.linalg.cond(unit_free_inverse(rows_h, L, act_h))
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
        Jn = fk.J
        inv_n = np.linalg.inv(Jn)
        r_n = np.einsum("tij,tj->ti", inv_n, twists[done])
        moving = [k for k in order if k >= 0]
        where = [order.index(k) for k in moving]
        values = q_jam[moving] + thetas[done][:, where]
        joint_values[np.ix_(done, [branch], moving)] = values[:, None]
        joint_values[done, branch, joint] = q_jam[joint]
        joint_rates[np.ix_(done, [branch], moving)] = r_n[:, None, where]
        joint_rates[done, branch, joint] = 0.0
        backup_value[done] = thetas[done, pos_r]
        backup_rate[done] = r_n[:, pos_r]
        backup_points[done], backup_axes[done] = chain.backup_frame(thetas[done])
        rows_n = _service_rows(inv_h[done], inv_n, model.active, branch, joint, order)
        det_ratio[done] = np.abs(np.linalg.det(rows_h[done]) / np.linalg.det(rows_n))
        active_rates[done] = np.einsum("tij,tj->ti", rows_n, twists[done])
        Ja[done] = np.linalg.inv(rows_n)
        condition[done] = np.linalg.cond(unit_free_inverse(rows_n, L, act_n))
    if lost.size:
        joint_values[lost, branch] = np.nan
        joint_rates[lost, branch] = np.nan
        backup_value[lost] = backup_rate[lost] = np.nan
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
        backup_value=backup_value,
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
        unit=ratio_unit(model.joint_types[branch][joint], location.type),
        backup_type=location.type,
        stopped_at=stopped,
        parallel_jacobians=Ja,
        healthy_parallel_jacobians=Ja_h,
        chain=chain,
        model=model,
    )
