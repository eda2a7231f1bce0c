r"""Benchmarks of the log weights of eq. (16) and of the design study; they print figures.

``python -m ftjam bench [--json]`` measures, in one run and on the same failure cases (branch
1, location A, ``c_t`` poses of the default workspace, ``K = 2 c_t`` cases):

``literal``
    Each entry ``f_{g,k}`` of ``G`` (eq. 15) from the definition of eq. (12): two
    determinants of the 6x6 parallel Jacobian ``J_a``, the second with the backup column of
    axis ``s_k`` in place of the jammed joint
    (:func:`ftjam.failure.fault_tolerance_ratio_det`). Timed on a random subsample of entries
    and extrapolated to the ``K^2`` entries that the log weights need.
``identity``
    The library's path, :func:`ftjam.combination.log_weights`, with the chunking the study
    uses: ``f_{g,k} = |B_g . s_k| / d_g`` by the branch identity, all ``K^2`` entries.
``floor``
    A bare NumPy kernel that only evaluates ``sum_g log|B_g . s_k|`` for every ``k`` (one
    matrix-vector product, ``abs``, ``log`` and a sum per column; no validation, no zero rule):
    the least this computation costs in NumPy on this machine.

It prints each time, the speed-up of the identity path over the literal one, its ratio to the
floor, and the largest relative disagreement between the paths (literal against identity on
the subsample, entry by entry; floor against identity on every ``log w_k``). It then runs
``python -m ftjam study --poses 10000 --locations A --json`` in a fresh process and reports
its wall time and peak resident memory.

``python -m ftjam bench --compare --output notebooks/data/study_benchmark.json`` also runs
the method comparison of :mod:`ftjam.methods` at ``c_t = 1, 10, 100, 1000, 10000`` and
stores everything in that file (the study notebook plots it).

Targets (on a 2-core machine): study within 20 s and 1 GB; identity within 2x of the floor;
at least 1000x faster than the literal path; paths agree to ``1e-9`` relative. The figures
depend on the machine and its load; no test asserts a time.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

from .checks import TOL
from .combination import log_weights
from .failure import fault_tolerance_ratio_det
from .model import LOCATION_A, example_manipulator
from .screws import revolute_column
from .study import CHUNK_COLUMNS, failure_cases, sample_poses

__all__ = [
    "TARGETS",
    "literal_ratios",
    "floor_log_weights",
    "plain_log_weights",
    "identity_log_weights",
    "run_bench",
    "ik_timing",
    "simulate_timing",
    "run_study_process",
    "default_location",
    "model_study_figures",
    "run_comparison",
    "targets_met",
]

#: The issue's targets, checked (not asserted) in the report.
TARGETS = {
    "study_seconds": 20.0,
    "model_study_seconds": 30.0,
    "study_peak_memory_mb": 1024.0,
    "ratio_to_floor": 2.0,
    "speedup_vs_literal": 1000.0,
    "max_disagreement": 1e-9,
    "ik_seconds": 5.0,
    "cost_per_case_vs_example": 2.0,
    "simulate_seconds": 5.0,
    "animation_seconds": 30.0,
}

#: The c_t of the method comparison.
COMPARISON_CT = (1, 10, 100, 1000, 10000)


def literal_ratios(model, poses, cases, rows, cols, design_pose=None):
    r"""Entries ``f_{g,k}`` of ``G`` from two determinants each, eq. (12) taken literally.

    .. math::

        f_{g,k} = \mathrm{abs}\left(\frac{|{}^{i}_{-j+r}J_a|}{|J_a|}\right),\qquad
        \mathbf{c}_r = \begin{bmatrix} R_r\,\mathbf{s}_k \\ R_r\,\mathbf{s}_k\times\mathbf{p}_r
        \end{bmatrix}

    at the pose and jammed joint of case ``g``, with ``s_k = B_k / |B_k|``.

    Parameters
    ----------
    model : ParallelManipulator
    poses : array_like, shape (c_t, 6)
    cases : FailureCases
    rows, cols : sequence of int
        Cases ``g`` and candidate axes ``k``.
    design_pose : array_like, shape (6,), optional

    Returns
    -------
    numpy.ndarray, shape (len(rows), len(cols))
    """
    rows = np.asarray(rows, dtype=int)
    cols = np.asarray(cols, dtype=int)
    poses = np.asarray(poses, dtype=float)
    sub = poses[cases.pose_index[rows]]
    J = model.branch_jacobians(sub)
    loc, i = cases.location, cases.branch
    p = loc.p_r(model, sub, i)
    R = loc.R_r(model, sub, design_pose, i)
    S = cases.B[cols] / np.linalg.norm(cases.B[cols], axis=1, keepdims=True)
    out = np.empty((rows.size, cols.size))
    for a, g in enumerate(rows):
        Js = list(J[a])
        for b in range(cols.size):
            column = revolute_column(R[a] @ S[b], p[a])
            out[a, b] = fault_tolerance_ratio_det(Js, model.active, i, int(cases.joint[g]), column)
    return out


def floor_log_weights(B):
    """The bare kernel: ``sum_g log|B_g . s_k|`` for every ``s_k = B_k / |B_k|``.

    No validation and no zero rule. It uses the fastest formulation found for NumPy: four
    columns of ``G`` at a time, and one ``log`` per product of 16 entries (``log`` dominates
    the cost of a plain element-by-element kernel, :func:`plain_log_weights`).

    Parameters
    ----------
    B : numpy.ndarray, shape (K, 3)

    Returns
    -------
    numpy.ndarray, shape (K,)

    Examples
    --------
    >>> floor_log_weights(np.array([[2.0, 0, 1.0], [1.0, 1.0, 0], [0, 1.0, 3.0]]))
    array([ 0.98704051,  0.34657359, -0.05268026])
    """
    S = B / np.linalg.norm(B, axis=1, keepdims=True)
    BT = np.ascontiguousarray(B.T)
    K = B.shape[0]
    KG = K - K % 16
    out = np.empty(K)
    for k0 in range(0, K, CHUNK_COLUMNS):
        v = S[k0 : k0 + CHUNK_COLUMNS] @ BT
        np.abs(v, out=v)
        p = np.multiply.reduce(v[:, :KG].reshape(v.shape[0], 16, KG // 16), axis=1)
        out[k0 : k0 + CHUNK_COLUMNS] = np.log(p).sum(axis=1) + np.log(v[:, KG:]).sum(axis=1)
    return out


def plain_log_weights(B):
    """The same sums, one ``log`` per entry and one column of ``G`` at a time (for reference).

    Parameters
    ----------
    B : numpy.ndarray, shape (K, 3)
        The rows ``B_g`` of the failure cases; the ``d_g`` are left out (their logs are a
        constant ``sum_g log d_g`` subtracted from every weight).

    Examples
    --------
    >>> plain_log_weights(np.array([[2.0, 0, 1.0], [1.0, 1.0, 0], [0, 1.0, 3.0]]))
    array([ 0.98704051,  0.34657359, -0.05268026])
    """
    S = B / np.linalg.norm(B, axis=1, keepdims=True)
    out = np.empty(B.shape[0])
    v = np.empty(B.shape[0])
    for k in range(B.shape[0]):
        np.dot(B, S[k], out=v)
        np.abs(v, out=v)
        np.log(v, out=v)
        out[k] = v.sum()
    return out


def identity_log_weights(B, d):
    """The library's log weights (eq. 16) with the chunking the study uses.

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10), one per case.
    d : array_like, shape (K,)
        The positive ``d_g = |N^T c_j|`` of the cases (the denominators of eq. 12).
    """
    return log_weights(B, d, chunk_entries=CHUNK_COLUMNS * B.shape[0])


def _best_time(func, repeat):
    best, out = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = func()
        best = min(best, time.perf_counter() - t0)
    return best, out


def run_bench(
    c_t=10_000, seed=0, branch=0, location=LOCATION_A, literal_entries=1000, repeat=2, model=None
):
    """Time the literal, identity and floor paths on the same cases; return the figures.

    Parameters
    ----------
    c_t : int, optional
        Task poses (``K = n_ia c_t`` failure cases, ``n_ia`` active joints of the branch).
    seed : int, optional
        Seed of the poses and of the literal subsample.
    branch : int, optional
    location : BackupLocation, optional
    literal_entries : int, optional
        Size of the literal subsample (about ``literal_entries`` entries of ``G``).
    repeat : int, optional
        The identity and floor paths are timed this many times; the best time counts.
    model : ParallelManipulator, optional
        The manipulator (the paper's example if omitted); its poses are sampled from its
        description's workspace.

    Returns
    -------
    dict
        Times in seconds, ``speedup_vs_literal``, ``ratio_to_floor``, ``max_disagreement``
        (relative) and its two parts.
    """
    model = example_manipulator() if model is None else model
    poses = sample_poses(c_t, seed, model)
    cases = failure_cases(model, poses, branch, location)
    B, d = cases.B, cases.d
    K = cases.K
    t_identity, lw = _best_time(lambda: identity_log_weights(B, d), repeat)
    t_floor, lw_floor = _best_time(lambda: floor_log_weights(B), repeat)
    t_plain, lw_plain = _best_time(lambda: plain_log_weights(B), 1)
    rng = np.random.default_rng(seed)
    n_cols = min(K, 4)
    n_rows = min(K, max(1, literal_entries // n_cols))
    rows = np.sort(rng.choice(K, size=n_rows, replace=False))
    cols = np.sort(rng.choice(K, size=n_cols, replace=False))
    t0 = time.perf_counter()
    G_lit = literal_ratios(model, poses, cases, rows, cols)
    t_lit_sub = time.perf_counter() - t0
    per_entry = t_lit_sub / G_lit.size
    t_literal = per_entry * K * K
    S = B[cols] / np.linalg.norm(B[cols], axis=1, keepdims=True)
    G_id = np.abs(B[rows] @ S.T) / d[rows, None]
    f_rows = np.linalg.norm(B[rows], axis=1) / d[rows]
    scale = np.maximum(G_id, TOL * f_rows[:, None])
    dis_literal = float(np.max(np.abs(G_lit - G_id) / scale))
    finite = np.isfinite(lw)
    log_d = float(np.sum(np.log(d)))
    dis_floor = max(
        _relative(lw[finite], kernel[finite] - log_d) for kernel in (lw_floor, lw_plain)
    )
    return {
        "model": model.name,
        "c_t": c_t,
        "K": K,
        "G_entries": K * K,
        "seed": seed,
        "branch": branch,
        "location": location.name,
        "literal_subsample_entries": int(G_lit.size),
        "literal_seconds_per_entry": per_entry,
        "literal_seconds_extrapolated": t_literal,
        "identity_seconds": t_identity,
        "floor_seconds": t_floor,
        "plain_kernel_seconds": t_plain,
        "speedup_vs_literal": t_literal / t_identity,
        "ratio_to_floor": t_identity / t_floor,
        "max_disagreement": max(dis_literal, dis_floor),
        "max_disagreement_literal": dis_literal,
        "max_disagreement_floor": dis_floor,
    }


def _relative(a, b):
    """Largest ``|a - b| / max(|a|, 1)``."""
    return float(np.max(np.abs(a - b) / np.maximum(np.abs(a), 1.0)))


#: Marks the line of standard error on which the study's process reports its own peak
#: resident memory (``VmHWM`` of ``/proc/self/status``, kilobytes).
_PEAK_MARK = "ftjam-bench-peak-kb:"

#: ``python -m ftjam study`` that reports, on exit, the peak resident memory of its own
#: program image. The ``ru_maxrss`` that ``os.wait4`` returns is not that: on Linux a child
#: starts with the high-water mark of the parent it was forked from, so a benchmark process
#: holding a few hundred megabytes would report that size for every study it starts.
_STUDY_CODE = (
    "import sys\n"
    "from ftjam.cli import main\n"
    "code = main(['study', *sys.argv[1:]])\n"
    "try:\n"
    "    with open('/proc/self/status', encoding='ascii') as fh:\n"
    "        peak = [l.split()[1] for l in fh if l.startswith('VmHWM:')][0]\n"
    "except (OSError, IndexError):\n"
    "    peak = 'nan'\n"
    f"print('{_PEAK_MARK}', peak, file=sys.stderr)\n"
    "sys.exit(code)\n"
)


def _study_command():
    return [sys.executable, "-c", _STUDY_CODE]


def _reported_peak_kb(stderr):
    for line in reversed(stderr.splitlines()):
        if line.startswith(_PEAK_MARK):
            return float(line.split()[1])
    return float("nan")


def run_study_process(c_t=10_000, seed=0, locations=("A",), model=None):
    """Run ``python -m ftjam study --model M --poses c_t --locations ... --json`` in a process.

    Parameters
    ----------
    c_t : int, optional
        Number of sampled task poses of the study.
    seed : int, optional
        Seed of the pose sampling (non-negative).
    locations : sequence of str, optional
        Names of the backup locations studied (location A, the paper's, by default).
    model : str, optional
        A catalogue name or a description file (the paper's example if omitted).

    Returns
    -------
    dict
        ``study_seconds`` (wall time of the process, start-up included),
        ``study_peak_memory_mb`` (its peak resident memory: ``VmHWM``, which the process
        reports itself, or ``ru_maxrss`` of ``os.wait4`` where ``/proc`` is missing, which
        includes the parent's size at the fork; NaN on a platform without either),
        ``study_cases`` (failure cases built and combined: poses studied
        times active joints, over the branches and locations), ``study_seconds_per_case`` and
        the study's own ``timing``.
    """
    cmd = _study_command() + ["--poses", str(c_t), "--seed", str(seed), "--json"]
    cmd += ["--no-progress", "--locations", *locations]
    if model is not None:
        cmd += ["--model", str(model)]
    with tempfile.TemporaryFile(mode="w+") as out_file, tempfile.TemporaryFile(mode="w+") as err:
        t0 = time.perf_counter()
        proc = subprocess.Popen(cmd, stdout=out_file, stderr=err, text=True)
        if hasattr(os, "wait4"):
            # the resources of this child alone (RUSAGE_CHILDREN would mix in any other child)
            _, status, usage = os.wait4(proc.pid, 0)
            proc.returncode = os.waitstatus_to_exitcode(status)
            kb = usage.ru_maxrss  # kilobytes on Linux
            cpu = usage.ru_utime + usage.ru_stime
        else:  # no per-process resource usage on this platform
            proc.wait()
            kb = cpu = float("nan")
        wall = time.perf_counter() - t0
        out_file.seek(0)
        err.seek(0)
        stdout, stderr = out_file.read(), err.read()
    own = _reported_peak_kb(stderr)
    kb = own if np.isfinite(own) else kb
    if proc.returncode != 0:
        raise RuntimeError(f"the study failed (exit {proc.returncode}): {stderr.strip()}")
    out = json.loads(stdout)
    cases = int(sum(r["K"] for r in out["results"]))
    return {
        "study_model": out["model"],
        "study_c_t": c_t,
        "study_poses_studied": out["c_t"],
        "study_near_singular_excluded": out["near_singular"]["excluded"],
        "study_locations": list(locations),
        "study_branches": sorted({r["branch"] for r in out["results"]}),
        "study_cases": cases,
        "study_seconds": wall,
        "study_cpu_seconds": cpu,
        "study_seconds_per_case": wall / cases,
        "study_cpu_seconds_per_case": cpu / cases,
        "study_peak_memory_mb": kb / 1024.0,
        "study_timing": out["timing"],
    }


def default_location(model, c_t=20, seed=0):
    """The backup location the benchmark uses on a model: A if every case there is restorable.

    Otherwise the first of the model's locations where every failure case of a small seeded
    sample of poses (all branches) has a nonzero row ``B``: a location where no backup restores
    a case (``B = 0``, e.g. a backup on the line of a Gough-Stewart leg's force) would make the
    combination trivially short and the timing meaningless.

    Parameters
    ----------
    model : ParallelManipulator
    c_t : int, optional
        Poses of the pilot sample.
    seed : int, optional

    Returns
    -------
    str
        A location name.

    Examples
    --------
    >>> from ftjam.description import builtin_manipulator
    >>> gough_stewart = builtin_manipulator("gough-stewart")
    >>> default_location(example_manipulator()), default_location(gough_stewart)
    ('A', 'base_out')
    """
    poses = sample_poses(c_t, seed, model)
    J = model.branch_jacobians(poses)
    for loc in model.backup_locations:
        B = np.concatenate(
            [failure_cases(model, poses, i, loc, J=J).B for i in range(model.n_branches)]
        )
        norms = np.linalg.norm(B, axis=1)
        if np.all(norms > np.sqrt(TOL) * max(1.0, float(norms.max()))):
            return loc.name
    raise ValueError(f"no backup location of {model.name} restores every failure case")


def model_study_figures(model_name, c_t=10_000, seed=0, location=None):
    """The study of a model at one location, and its cost per case against the example's.

    Runs :func:`run_study_process` for the model (every branch, one location) and, if the model
    is not the paper's example, for the example too (every branch, location A, the same
    ``c_t``), and compares the seconds per failure case.

    Parameters
    ----------
    model_name : str
        A catalogue name or a description file.
    c_t : int, optional
    seed : int, optional
    location : str, optional
        :func:`default_location` of the model if omitted.

    Returns
    -------
    dict
        The figures of :func:`run_study_process` for the model, ``example_study_seconds``,
        ``example_study_cases``, ``example_study_seconds_per_case``,
        ``cost_per_case_vs_example`` (the model's seconds per case over the example's) and
        ``cpu_cost_per_case_vs_example`` (the same in processor time).
    """
    from .description import load_manipulator

    if model_name in ("paper-3rrrs", None):
        model, model_name = example_manipulator(), None
    else:
        from .description import builtin_manipulator, builtin_manipulators

        if model_name in builtin_manipulators():
            model = builtin_manipulator(model_name)
        else:
            model = load_manipulator(model_name)
    location = default_location(model) if location is None else location
    fig = run_study_process(c_t, seed, (location,), model=model_name)
    if model_name is None:
        ex = fig
    else:
        ex = run_study_process(c_t, seed, ("A",))
    fig["example_study_seconds"] = ex["study_seconds"]
    fig["example_study_cases"] = ex["study_cases"]
    fig["example_study_seconds_per_case"] = ex["study_seconds_per_case"]
    fig["example_study_peak_memory_mb"] = ex["study_peak_memory_mb"]
    fig["example_study_cpu_seconds_per_case"] = ex["study_cpu_seconds_per_case"]
    fig["cost_per_case_vs_example"] = fig["study_seconds_per_case"] / ex["study_seconds_per_case"]
    fig["cpu_cost_per_case_vs_example"] = (
        fig["study_cpu_seconds_per_case"] / ex["study_cpu_seconds_per_case"]
    )
    return fig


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
    from .description import builtin_manipulator
    from .kinematics import platform_rotation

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
        ``animation``: ``animation_seconds``, ``animation_frames`` and ``animation_bytes``.

    Examples
    --------
    >>> fig = simulate_timing("6-rus", n_instants=20, animation=False)
    >>> fig["simulate_instants"], fig["simulate_followed"]
    (20, 20)
    """
    from .description import builtin_manipulator
    from .recovery import circle_path, simulate_jam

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
        from .plotting.animation import jam_animation_html

        t0 = time.perf_counter()
        html = jam_animation_html(sim, frames=frames)
        fig["animation_seconds"] = time.perf_counter() - t0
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
    from .methods import compare_methods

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


def targets_met(fig):
    """Which of :data:`TARGETS` the figures meet.

    Parameters
    ----------
    fig : dict
        The figures of :func:`run_bench` updated with :func:`run_study_process`.

    Returns
    -------
    dict of str to bool
        One entry per key of :data:`TARGETS` that the figures measure; ``study_seconds`` is
        checked against ``model_study_seconds`` for a manipulator other than the example.
    """
    example = fig.get("study_model", "paper-3rrrs") == "paper-3rrrs"
    seconds = TARGETS["study_seconds" if example else "model_study_seconds"]
    return {
        "study_seconds": fig["study_seconds"] <= seconds,
        "study_peak_memory_mb": fig["study_peak_memory_mb"] <= TARGETS["study_peak_memory_mb"],
        "ratio_to_floor": fig["ratio_to_floor"] <= TARGETS["ratio_to_floor"],
        "speedup_vs_literal": fig["speedup_vs_literal"] >= TARGETS["speedup_vs_literal"],
        "max_disagreement": fig["max_disagreement"] <= TARGETS["max_disagreement"],
        **(
            {"ik_seconds": fig["ik_seconds"] <= TARGETS["ik_seconds"]}
            if "ik_seconds" in fig
            else {}
        ),
        **{
            key: fig[key] <= TARGETS[key]
            for key in ("simulate_seconds", "animation_seconds")
            if key in fig
        },
        **(
            {
                "cost_per_case_vs_example": fig["cost_per_case_vs_example"]
                <= TARGETS["cost_per_case_vs_example"]
            }
            if "cost_per_case_vs_example" in fig
            else {}
        ),
    }
