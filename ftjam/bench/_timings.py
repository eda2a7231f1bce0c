"""Timings of the batched inverse kinematics, the jam simulation and the method comparison."""

from __future__ import annotations

import time

import numpy as np

from ..model import LOCATION_A, example_manipulator
from ..study import failure_cases, sample_poses
from ._studies import default_location
from ._targets import COMPARISON_CT

__all__ = [
    "ik_timing",
    "simulate_timing",
    "run_comparison",
]


def ik_timing(name="gough-stewart", n_poses=10_000, seed=0):
    """Time the batched inverse kinematics of a catalogue manipulator on its workspace.

    ``n_poses`` poses are drawn uniformly (seeded) from the manipulator's documented workspace
    box and solved at once, every branch by Newton's method
    (:meth:`ftjam.kinematics.ParallelManipulator.inverse_kinematics`), on a freshly loaded
    model (no cached solution). The residual is then measured by forward kinematics.

    Parameters
    ----------
    name : str, optional
        A name of :func:`ftjam.builtin_manipulators`.
    n_poses : int, optional
    seed : int, optional

    Returns
    -------
    dict
        ``ik_model``, ``ik_poses``, ``ik_branch_solves``, ``ik_seconds`` (wall time of the
        solve), ``ik_cpu_seconds`` (its processor time: the wall time on an idle machine, as
        the solve runs in one thread), ``ik_reachable`` (poses every branch reaches) and
        ``ik_max_residual`` (largest pose error of forward kinematics at the solutions, radians
        and metres).

    Examples
    --------
    >>> fig = ik_timing("6-rus", n_poses=20)
    >>> fig["ik_branch_solves"], fig["ik_max_residual"] < 1e-10
    (120, True)
    """
    from ..catalogue import builtin_manipulator
    from ..kinematics import platform_rotation

    if isinstance(n_poses, bool) or not isinstance(n_poses, int) or n_poses < 1:
        raise ValueError(f"n_poses must be a positive integer, got {n_poses!r}")
    model = builtin_manipulator(name)
    low, high = model.workspace
    poses = np.random.default_rng(seed).uniform(low, high, size=(n_poses, 6))
    t0, c0 = time.perf_counter(), time.process_time()
    ok = model.reachable(poses, per_branch=True)
    seconds, cpu = time.perf_counter() - t0, time.process_time() - c0
    full = ok.all(axis=1)
    residual = 0.0
    if full.any():
        ch = model.forward_kinematics(model.inverse_kinematics(poses[full]))
        R = platform_rotation(*poses[full, :3].T)[:, None]
        dR = np.abs(ch.R - R).max()
        dP = np.abs(ch.P - poses[full, None, 3:]).max()
        residual = float(max(dR, dP))
    return {
        "ik_model": name,
        "ik_poses": n_poses,
        "ik_branch_solves": n_poses * model.n_branches,
        "ik_seconds": seconds,
        "ik_cpu_seconds": cpu,
        "ik_reachable": int(full.sum()),
        "ik_max_residual": residual,
    }


def simulate_timing(name="gough-stewart", n_instants=1000, frames=40, animation=True):
    """Time a jam simulated along a path (:func:`ftjam.recovery.simulate_jam`) and its animation.

    The path is :func:`ftjam.recovery.circle_path` of the catalogue manipulator with
    ``n_instants`` instants; branch 0's first active joint jams at mid-path and the backup at
    :func:`default_location` takes over with the default axis (``s_opt`` over the path). The
    model is freshly loaded (no cached inverse kinematics), so the time includes the healthy
    manipulator's inverse kinematics, the combination that chooses the axis and the
    continuation after the jam. The animation (:func:`ftjam.plotting.animation.jam_animation_html`)
    is timed separately.

    Parameters
    ----------
    name : str, optional
        A name of :func:`ftjam.builtin_manipulators`.
    n_instants : int, optional
        Instants of the path (at least 2).
    frames : int, optional
        Frames of the animation.
    animation : bool, optional
        Also time the animation.

    Returns
    -------
    dict
        ``simulate_model``, ``simulate_location``, ``simulate_instants``, ``simulate_seconds``
        (wall time), ``simulate_cpu_seconds``, ``simulate_followed`` (instants followed); with
        ``animation``: ``animation_seconds``, ``animation_cpu_seconds``, ``animation_frames``
        and ``animation_bytes``.

    Examples
    --------
    >>> fig = simulate_timing("6-rus", n_instants=20, animation=False)
    >>> fig["simulate_instants"], fig["simulate_followed"]
    (20, 20)
    """
    from ..catalogue import builtin_manipulator
    from ..recovery import circle_path, simulate_jam

    if isinstance(n_instants, bool) or not isinstance(n_instants, int) or n_instants < 2:
        raise ValueError(f"n_instants must be an integer of at least 2, got {n_instants!r}")
    location = default_location(builtin_manipulator(name))
    model = builtin_manipulator(name)
    poses, times = circle_path(model, n=n_instants)
    at = float(times[n_instants // 2])
    t0, c0 = time.perf_counter(), time.process_time()
    joint = model.active[0][0]
    sim = simulate_jam(model, poses, times, branch=0, joint=joint, at=at, location=location)
    fig = {
        "simulate_model": name,
        "simulate_location": location,
        "simulate_instants": n_instants,
        "simulate_seconds": time.perf_counter() - t0,
        "simulate_cpu_seconds": time.process_time() - c0,
        "simulate_followed": int(sim.followed.sum()),
    }
    if animation:
        from ..plotting.animation import jam_animation_html

        t0, c0 = time.perf_counter(), time.process_time()
        html = jam_animation_html(sim, frames=frames)
        fig["animation_seconds"] = time.perf_counter() - t0
        fig["animation_cpu_seconds"] = time.process_time() - c0
        fig["animation_frames"] = html.count("data:image/png;base64,")
        fig["animation_bytes"] = len(html.encode())
    return fig


def run_comparison(
    c_t_values=COMPARISON_CT, seed=0, branch=0, location=LOCATION_A, lagrange_timeout=30.0
):
    """The methods of :mod:`ftjam.methods` on nested pose sets of growing ``c_t``.

    The poses for ``c_t`` are the first ``c_t`` of one seeded sample, so every set contains
    the smaller ones. Once the Lagrange approach has not finished at some ``c_t`` it is not
    attempted at larger ones (its polynomial system only grows).

    Parameters
    ----------
    c_t_values : sequence of int, optional
        The numbers of poses ``c_t`` compared, each at least 1.
    seed : int, optional
        Seed of the one pose sample (non-negative).
    branch : int, optional
        0-based branch whose failure cases are combined.
    location : BackupLocation, optional
        Where the backup joint sits (the paper's location A by default).
    lagrange_timeout : float or None, optional
        Seconds allowed to Ref. [4]'s Lagrange approach per ``c_t``; ``None`` does not attempt
        it.

    Returns
    -------
    list of dict
        One row per ``c_t`` and method: ``c_t``, ``K``, ``status`` and
        :meth:`ftjam.methods.MethodResult.to_dict` (for a method without a result, only its
        status).
    """
    from ..methods import compare_methods

    model = example_manipulator()
    poses = sample_poses(max(c_t_values), seed, model)
    J = model.branch_jacobians(poses)
    rows = []
    timeout = lagrange_timeout
    for c_t in sorted(c_t_values):
        cases = failure_cases(model, poses[:c_t], branch, location, J=J[:c_t])
        res = compare_methods(cases.B, cases.d, lagrange_timeout=timeout)
        for r in res.values():
            rows.append({"c_t": c_t, "K": cases.K, "status": "ok", **r.to_dict()})
        for name, status in res.skipped.items():
            rows.append({"c_t": c_t, "K": cases.K, "method": name, "status": status})
        if "lagrange" in res.skipped:
            timeout = None
    return rows
