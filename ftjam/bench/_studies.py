"""Studies in fresh processes: wall time and peak memory, at ``10**4`` poses and at scale."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

from ..checks import TOL
from ..model import example_manipulator
from ..study import failure_cases, sample_poses
from ..workers import usable_cpus
from ._targets import SCALE_POSES, SCALE_STUDIES

__all__ = [
    "run_study_process",
    "scale_studies",
    "default_location",
    "model_study_figures",
    "load_average",
]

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
    "from ftjam.workers import peak_memory_kb\n"
    "code = main(['study', *sys.argv[1:]])\n"
    f"print('{_PEAK_MARK}', peak_memory_kb(), file=sys.stderr)\n"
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
        includes the parent's size at the fork; NaN on a platform without either; plus the
        sum of the peaks of the study's worker processes, an upper bound of what they held
        at once), ``study_workers`` (the worker processes, 1 for none),
        ``study_cases`` (failure cases built and combined: poses studied
        times active joints, over the branches and locations), ``study_seconds_per_case``,
        ``study_cpu_seconds`` (the processor time, user and system, of the study's process
        and of the worker processes it started and reaped: ``os.wait4``; NaN without it),
        ``study_cores`` (the processors this process may use), ``study_quiet_seconds`` (the
        processor time over the processors: what the wall time would be on a machine that
        ran nothing else, the work spread evenly; on a shared machine the wall time grows
        with the others' load and the processor time does not, or much less),
        ``study_load_average`` (the machine's one-minute load average before and after the
        run), the study's own ``timing``, ``study_branch_seconds`` (each branch's pairs, cases and
        combination, in the process that ran them), ``study_branch_spread`` (the slowest
        branch's seconds over the fastest's) and ``study_pairs`` (the pruning statistics of
        every pair, from the study's JSON).
    """
    cmd = _study_command() + ["--poses", str(c_t), "--seed", str(seed), "--json"]
    cmd += ["--no-progress", "--locations", *locations]
    if model is not None:
        cmd += ["--model", str(model)]
    load_before = load_average()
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
    cores = usable_cpus()
    branch_seconds = _branch_seconds(out["results"])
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
        "study_cores": cores,
        "study_quiet_seconds": cpu / cores,
        "study_load_average": [load_before, load_average()],
        "study_seconds_per_case": wall / cases,
        "study_cpu_seconds_per_case": cpu / cases,
        "study_peak_memory_mb": kb / 1024.0 + float(out["timing"].get("worker_peak_mb", 0.0)),
        "study_workers": int(out["timing"].get("workers", 1)),
        "study_timing": out["timing"],
        "study_branch_seconds": branch_seconds,
        "study_branch_spread": _spread(branch_seconds.values()),
        "study_pairs": [
            {"branch": r["branch"], "location": r["location"], **r["pruning"]}
            for r in out["results"]
            if "pruning" in r
        ],
    }


def load_average():
    """The machine's load average over the last minute (NaN where the platform has none).

    Examples
    --------
    >>> load_average() >= 0.0 or np.isnan(load_average())
    True
    """
    try:
        return float(os.getloadavg()[0])
    except (AttributeError, OSError):  # pragma: no cover - platforms without a load average
        return float("nan")


def _branch_seconds(results):
    """Seconds per branch (its pairs' cases and combinations) of a study's JSON results."""
    seconds = {}
    for r in results:
        seconds[str(r["branch"])] = seconds.get(str(r["branch"]), 0.0) + float(r["seconds"])
    return seconds


def _spread(values):
    """The largest over the smallest of positive ``values`` (``None`` for fewer than two)."""
    values = [v for v in values if v > 0]
    return max(values) / min(values) if len(values) > 1 else None


def scale_studies(c_t=SCALE_POSES, seed=0):
    """The two studies at scale of :data:`SCALE_STUDIES`, each in a fresh process.

    Each is ``python -m ftjam study --model M --poses c_t [--locations ...] --json``: pose
    sampling and inverse kinematics, every branch, the failure cases and their combination,
    timed by :func:`run_study_process` (wall time of the process, start-up included, and its
    peak resident memory).

    Parameters
    ----------
    c_t : int, optional
        Poses of each study (:data:`SCALE_POSES`).
    seed : int, optional
        Seed of the pose sampling.

    Returns
    -------
    list of dict
        One row per study: the figures of :func:`run_study_process` and ``target`` (the key
        of its time target in :data:`TARGETS`).
    """
    from ..catalogue import builtin_manipulator

    rows = []
    for name, locations, target in SCALE_STUDIES:
        if locations is None:
            locations = tuple(loc.name for loc in builtin_manipulator(name).backup_locations)
        row = run_study_process(c_t, seed, locations, model=name)
        row["target"] = target
        rows.append(row)
    return rows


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
    >>> from ftjam.catalogue import builtin_manipulator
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
    from ..catalogue import load_manipulator

    if model_name in ("paper-3rrrs", None):
        model, model_name = example_manipulator(), None
    else:
        from ..catalogue import builtin_manipulator, builtin_manipulators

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
