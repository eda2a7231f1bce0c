"""Running a study: each (branch, location) pair, in this process or in worker processes."""

from __future__ import annotations

import dataclasses
import os
import sys
import time
import warnings

import numpy as np

from ..checks import (
    MAX_SPEED_RATIO,
    MAX_TORQUE_RATIO,
    check_array,
    check_count,
    check_index,
)
from ..combination import combine
from ..failure import RestorationRule
from ..model import (
    EXAMPLE_POSE,  # noqa: F401 (the doctests' pose)
    LOCATION_A,
    BackupLocation,
    ParallelManipulator,
    example_manipulator,
)
from ..regions import characteristic_length
from ..workers import (
    WorkerBatch,
    available_workers,
    count_from_environment,
    peak_memory_kb,
    usable_cpus,
)
from ._cases import (
    CHUNK_COLUMNS,
    COND_MAX,
    _branch_cases,
    _failure_cases_of,
    failure_cases,
    pose_conditions,
)
from ._results import LocationResult, StudyResult

__all__ = [
    "study_location",
    "PARALLEL_FROM",
    "run_study",
    "STUDY_BYTES_PER_POSE",
    "STUDY_BYTES_PER_POSE_AND_PAIR",
    "study_memory",
]


def study_location(model, poses, branch, location=LOCATION_A, J=None, design_pose=None, rule=None):
    """Build and combine the failure cases of one branch and location.

    Parameters
    ----------
    model : ParallelManipulator
    poses : array_like, shape (c_t, 6)
    branch : int
    location : BackupLocation, optional
    J : array_like, shape (c_t, 3, 6, 6), optional
        Branch Jacobians, if already computed.
    design_pose : array_like, shape (6,), optional
    rule : ftjam.failure.RestorationRule, optional
        When a case counts as restored (the model's, with the default band, if omitted).

    Returns
    -------
    LocationResult
    """
    t0 = time.perf_counter()
    rule = RestorationRule.for_model(model) if rule is None else rule
    cases = failure_cases(model, poses, branch, location, design_pose, J)
    restorable, combined = _combine_cases(cases.B, cases.d, cases.force, location.type, rule)
    return LocationResult(branch, location, cases, combined, restorable, time.perf_counter() - t0,
                          rule)  # fmt: skip


def _combine_cases(B, d, F, backup_type, rule):
    """The restorable cases (a mask, by the rule's zero rows) and their combination (or None)."""
    restorable = ~rule.zero_rows(B, rule.floors(F, backup_type))
    combined = None
    if restorable.any():
        Br, dr = B[restorable], d[restorable]
        combined = combine(Br, dr, chunk_entries=CHUNK_COLUMNS * Br.shape[0])
    return restorable, combined


def _pair_worker(Jb, active, p, R, backup_type, rule=None):
    """One (branch, location) pair in a worker process: its cases and their combination.

    Returns ``B``, ``d``, the restorable mask (by ``rule``; exact input if omitted), the
    :class:`CombineResult` (or None), the warnings raised (re-raised by the caller), the seconds
    spent, the process id, its peak memory in kB and the forces ``|F|`` of the cases.
    """
    t0 = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        B, d, F = _branch_cases(Jb, active, p, R, backup_type)
        rule = RestorationRule() if rule is None else rule
        restorable, combined = _combine_cases(B, d, F, backup_type, rule)
    raised = [(w.category, str(w.message)) for w in caught]
    return (
        B,
        d,
        restorable,
        combined,
        raised,
        time.perf_counter() - t0,
        os.getpid(),
        peak_memory_kb(),
        F,
    )


#: Poses times (branch, location) pairs from which :func:`run_study` spreads the pairs over
#: worker processes by default (below it, starting the workers costs more than they save).
#: The environment variable ``FTJAM_PARALLEL_FROM`` sets it (read on import;
#: :mod:`ftjam.workers`).
PARALLEL_FROM = count_from_environment("FTJAM_PARALLEL_FROM", 200_000)


def _check_workers(workers, c_t, n_pairs):
    """The worker processes of a study: 1 when this process cannot use them (it warns)."""
    if workers is None:
        if c_t * n_pairs < PARALLEL_FROM:
            return 1
        return available_workers(max(1, min(usable_cpus(), n_pairs)))
    if isinstance(workers, bool) or not isinstance(workers, int | np.integer) or workers < 1:
        raise ValueError(f"workers must be a positive integer or None, got {workers!r}")
    return available_workers(int(min(workers, n_pairs)))


def run_study(
    poses,
    model=None,
    branches=None,
    locations=None,
    design_pose=None,
    progress=False,
    keep_near_singular=False,
    cond_max=COND_MAX,
    workers=None,
    max_speed_ratio=MAX_SPEED_RATIO,
    max_torque_ratio=MAX_TORQUE_RATIO,
    length=None,
):
    """The design study over poses, branches and backup locations.

    Poses whose condition number (of a studied branch Jacobian or of ``J_a``, see
    :func:`pose_conditions`) exceeds ``cond_max`` are nearly singular: they are excluded by
    default, and counted in :attr:`StudyResult.near_singular` (see :data:`COND_MAX` for why
    one such pose can dominate ``log w``).

    Parameters
    ----------
    poses : array_like, shape (c_t, 6)
        Task poses; every branch must reach each without a singularity.
    model : ParallelManipulator, optional
        The example manipulator if omitted.
    branches : sequence of int, optional
        0-based branches to study, distinct (every branch of the model if omitted).
    locations : sequence of BackupLocation, optional
        The model's ``backup_locations`` if omitted (for the example
        :func:`~ftjam.model.default_backup_locations`).
    design_pose : array_like, shape (6,), optional
        The pose ``c_0`` of eq. (9) (the model's home pose if omitted).
    progress : bool, optional
        Show a progress bar on standard error (only where it is a terminal).
    keep_near_singular : bool, optional
        Study the nearly singular poses too (they are still counted).
    cond_max : float, optional
        The threshold of the condition number (:data:`COND_MAX`).
    workers : int, optional
        Processes that build and combine the failure cases of the (branch, location) pairs
        at once (the shared pool of :mod:`ftjam.workers`). By default one per usable
        processor (:func:`~ftjam.workers.usable_cpus`) when the poses times the pairs reach
        :data:`PARALLEL_FROM`, else 1 (this process only). The result
        does not depend on it beyond the last bit: each pair is computed by the same
        functions whichever process runs it, and the decisions (senses, ties, restored cases,
        ranking) are the same (tested); warnings raised in a worker are raised again here.
    max_speed_ratio, max_torque_ratio : float, optional
        The actuator band of :class:`ftjam.failure.RestorationRule`: a case is restored when
        the backup turns at most ``max_speed_ratio`` times the jammed joint's rate and carries
        at most ``max_torque_ratio`` times its torque (eq. 23 of "After the jam"), marginal when
        restored outside the band (defaults :data:`~ftjam.checks.MAX_SPEED_RATIO`,
        :data:`~ftjam.checks.MAX_TORQUE_RATIO`).
    length : str or float, optional
        The length that makes ratios unit-free for the band and the ranking
        (:func:`ftjam.regions.characteristic_length`; the model's ``length_scale`` if omitted).
        When the main script cannot be imported by spawned workers (no
        ``if __name__ == "__main__":``, or read from standard input), the study runs in this
        process with a :class:`~ftjam.workers.WorkersWarning` (``timing["workers"]`` is
        then 1); a worker that dies is replaced and its pairs run again (:mod:`ftjam.workers`).

    Returns
    -------
    StudyResult

    Raises
    ------
    ValueError
        If a pose is unreachable or singular, or every pose is nearly singular and none is
        kept.

    Examples
    --------
    >>> res = run_study([EXAMPLE_POSE], branches=[0], locations=[LOCATION_A])
    >>> r = res.results[0, "A"]
    >>> np.round(r.f_opt, 3), res.best_location(0)  # the paper prints 0.915 and 1.214
    (array([0.915, 1.213]), 'A')
    """
    t0 = time.perf_counter()
    model = example_manipulator() if model is None else model
    if not isinstance(model, ParallelManipulator):
        raise ValueError(f"model must be a ParallelManipulator, got {type(model).__name__}")
    poses = check_array(poses, "poses", shape=(None, 6))
    branches = range(model.n_branches) if branches is None else branches
    try:
        branches = list(branches)
    except TypeError as exc:
        raise ValueError(f"branches must be a sequence of indices, got {branches!r}") from exc
    branches = [check_index(b, model.n_branches, "branch", of="branches") for b in branches]
    if not branches:
        raise ValueError("branches must name at least one branch")
    if len(set(branches)) != len(branches):
        raise ValueError(f"branches must not repeat a branch, got {branches}")
    locations = model.backup_locations if locations is None else locations
    try:
        locations = list(locations)
    except TypeError as exc:
        raise ValueError(f"locations must be a sequence, got {locations!r}") from exc
    if not locations:
        raise ValueError("locations must name at least one backup location")
    for k, loc in enumerate(locations):
        if not isinstance(loc, BackupLocation):
            raise ValueError(
                f"locations[{k}] must be a BackupLocation (e.g. ftjam.model.LOCATION_A), got "
                f"{type(loc).__name__} {loc!r}"
            )
    names = [loc.name for loc in locations]
    if len(set(names)) != len(names):
        raise ValueError(f"locations must have distinct names, got {names}")
    cond_max = float(cond_max)
    if not cond_max > 1.0:
        raise ValueError(f"cond_max must be a number above 1, got {cond_max!r}")
    J = model.branch_jacobians(poses)
    near = np.flatnonzero(pose_conditions(model, poses, branches, J) > cond_max)
    if near.size and not keep_near_singular:
        if near.size == poses.shape[0]:
            raise ValueError(
                f"every one of the {poses.shape[0]} poses is nearly singular (condition number "
                f"above cond_max = {cond_max:g}); choose poses farther from the singularities or "
                "keep them with keep_near_singular=True"
            )
        keep = np.ones(poses.shape[0], dtype=bool)
        keep[near] = False
        poses, J = poses[keep], J[keep]
    L = model.length_scale if length is None else characteristic_length(model, length)
    rule = dataclasses.replace(
        RestorationRule.for_model(model, max_speed_ratio, max_torque_ratio), length=L
    )
    t1 = time.perf_counter()
    pairs = [(b, loc) for b in branches for loc in locations]
    workers = _check_workers(workers, poses.shape[0], len(pairs))
    show = progress and poses.shape[0] * len(pairs) >= 20_000
    if workers == 1:
        results = {}
        for b, loc in _progress(pairs, show):
            results[b, loc.name] = study_location(model, poses, b, loc, J, design_pose, rule)
        peaks = {}
    else:
        results, peaks = _study_pairs_in_workers(model, poses, J, pairs, design_pose, workers, show,
                                                 rule)  # fmt: skip
    t2 = time.perf_counter()
    timing = {"jacobians": t1 - t0, "cases_and_combine": t2 - t1, "total": t2 - t0}
    timing["workers"] = workers
    timing["worker_peak_mb"] = sum(peaks.values()) / 1024.0
    return StudyResult(
        poses=poses,
        results=results,
        timing=timing,
        near_singular=near,
        kept_near_singular=bool(keep_near_singular),
        cond_max=cond_max,
        model_name=model.name,
        rule=rule,
    )


def _study_pairs_in_workers(model, poses, J, pairs, design_pose, workers, show, rule=None):
    """The pairs of :func:`run_study` over ``workers`` spawned processes, in order.

    This process computes each pair's backup geometry (``p_r``, ``R_r``: forward kinematics,
    which needs the model's inverse kinematics of the poses, itself a batch of the same pool
    for many poses) and sends it with the branch's Jacobians; a worker builds the cases and
    combines them (:func:`_pair_worker`). Returns the results and each worker's peak memory
    in kB.
    """
    results, peaks, jobs = {}, {}, []
    with WorkerBatch(workers) as batch:  # one batch of the shared pool of ftjam.workers
        for b, loc in pairs:
            g0 = time.perf_counter()
            p, R = loc.p_r_and_R_r(model, poses, design_pose, b)
            geometry = time.perf_counter() - g0
            batch.submit(_pair_worker, J[:, b], model.active[b], p, R, loc.type, rule)
            jobs.append((b, loc, geometry))
        for (b, loc, geometry), out in zip(_progress(jobs, show), batch.results(), strict=True):
            B, d, restorable, combined, raised, seconds, pid, peak, F = out
            for category, message in raised:
                warnings.warn(message, category, stacklevel=3)
            peaks[pid] = (
                max(peaks.get(pid, 0.0), peak) if np.isfinite(peak) else peaks.get(pid, 0.0)
            )
            cases = _failure_cases_of(model, b, loc, B, d, poses.shape[0], F)
            results[b, loc.name] = LocationResult(
                b, loc, cases, combined, restorable, geometry + seconds, rule
            )
    return results, peaks


#: Bytes per task pose the study holds at its peak, beyond the interpreter: a part for the
#: poses, their Jacobians and the sampling, and a part per (branch, location) pair for its
#: failure cases and results. About 1.3 times what ``tracemalloc`` measures at 1,000 and 4,000
#: poses (``tests/test_study_run.py`` checks that the estimate stays above the measured peak).
STUDY_BYTES_PER_POSE = 23_000
#: Bytes per task pose and per (branch, location) pair studied: see :data:`STUDY_BYTES_PER_POSE`.
STUDY_BYTES_PER_POSE_AND_PAIR = 400


def study_memory(c_t, n_pairs):
    """Estimated peak memory of :func:`run_study` (with the sampling of its poses), in bytes.

    .. math::

        M \\approx c_t \\, (m_0 + m_1 \\, n_{\\text{pairs}})

    with :data:`STUDY_BYTES_PER_POSE` ``m_0`` and :data:`STUDY_BYTES_PER_POSE_AND_PAIR` ``m_1``.

    Parameters
    ----------
    c_t : int
        Number of task poses (at least 1).
    n_pairs : int
        Number of (branch, backup location) pairs studied (at least 1; 3 branches times 6
        candidate locations by default).

    Returns
    -------
    int
        Bytes.

    Examples
    --------
    >>> study_memory(10_000, 18) / 1e6  # megabytes
    302.0
    """
    c_t, n_pairs = check_count(c_t, "c_t"), check_count(n_pairs, "n_pairs")
    return c_t * (STUDY_BYTES_PER_POSE + STUDY_BYTES_PER_POSE_AND_PAIR * n_pairs)


def _progress(items, show):
    if not show:
        return items
    from tqdm import tqdm

    return tqdm(items, desc="study", unit="location", file=sys.stderr, disable=None)
