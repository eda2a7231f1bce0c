r"""Benchmarks of the log weights of eq. (16), the combination and the study; they print figures.

``python -m ftjam bench [--json]`` measures, in one run and on the same failure cases (branch
1, location A, ``c_t`` poses of the default workspace, ``K = 2 c_t`` cases):

``literal``
    Each entry ``f_{g,k}`` of ``G`` (eq. 15) from the definition of eq. (12): two
    determinants of the 6x6 parallel Jacobian ``J_a``, the second with the backup column of
    axis ``s_k`` in place of the jammed joint
    (:func:`ftjam.failure.fault_tolerance_ratio_det`). Timed on a random subsample of entries
    and extrapolated to the ``K^2`` entries that the log weights need.
``identity``
    The library's full path, :func:`ftjam.combination.log_weights`, with the chunking the
    study uses: ``f_{g,k} = |B_g . s_k| / d_g`` by the branch identity, all ``K^2`` entries.

It prints both times, the speed-up of the identity path over the literal one and the largest
relative disagreement between them (entry by entry on the subsample), and checks every
``log w_k`` against :func:`plain_log_weights`, an independent formulation (one ``log`` per
entry). It then times :func:`ftjam.combination.combine` at growing ``K`` on the same cases
(:func:`combine_scaling`): the literal path (extrapolated from the subsample's time per
entry), the full ``K x K`` path (measured up to :data:`FULL_MEASURED_K` cases, beyond that
extrapolated from :data:`FULL_SAMPLE_COLUMNS` columns of ``G``) and the exact pruned path
(measured, with its peak memory in a fresh process), how far they agree and how much the
pruning evaluated. The cases beyond ``2 c_t`` are turned copies of the sampled ones
(:func:`scaled_cases`). It then runs ``python -m ftjam study --poses 10000 --locations A
--json`` in a fresh process and reports its wall time and peak resident memory, and the two
studies at scale of :data:`SCALE_STUDIES` (:func:`scale_studies`): the Gough-Stewart platform
at ``10**5`` poses and location ``base_out``, and the paper's example at ``10**5`` poses and
all its locations, inverse kinematics included.

``python -m ftjam bench --compare --output notebooks/data/study_benchmark.json`` also runs
the method comparison of :mod:`ftjam.methods` at ``c_t = 1, 10, 100, 1000, 10000`` and
stores everything in that file (the study notebook plots it); ``--output
book/data/cost_benchmark.json`` stores the figures that the book's chapter on the cost shows.

Targets (on a 2-core machine; :data:`TARGETS`), and what each bounds:

* the Gough-Stewart study at ``10**5`` poses within 60 s and 2 GB, the example's at ``10**5``
  poses and all locations within 120 s: the wall time of the whole ``python -m ftjam study``
  process (start-up, sampling and inverse kinematics, Jacobians, failure cases, combination,
  output; the pairs spread over one worker process per processor) and its peak resident
  memory (``VmHWM``) plus the sum of its workers' peaks;
* the study at ``10**4`` poses within 20 s and 1 GB (the same measures);
* ``combine`` on ``10**6`` cases within 60 s and 1 GB: the pruned path's wall time in this
  process, with the cases in memory, and the peak resident memory of a fresh process that
  loads the cases and combines them (interpreter and numpy included);
* the identity path at least 1000x faster than the literal one (the literal time is
  extrapolated from a subsample of entries), the two agreeing to ``1e-9`` relative;
* the pruned path agreeing with the full one to ``1e-12`` (``s_opt`` absolute; ``f_opt``,
  ``log w_opt`` and the largest ``log w`` relative) with the same decisions.

The figures depend on the machine and its load; no test asserts a time.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from functools import partial

import numpy as np

from .checks import TOL, check_count, check_seed
from .combination import check_cases, combine, log_weights
from .failure import fault_tolerance_ratio_det
from .model import LOCATION_A, example_manipulator
from .screws import revolute_column
from .study import CHUNK_COLUMNS, failure_cases, sample_poses

__all__ = [
    "TARGETS",
    "SCALING_K",
    "COMBINE_TARGET_K",
    "FULL_MEASURED_K",
    "FULL_SAMPLE_COLUMNS",
    "TILE_DEGREES",
    "literal_ratios",
    "plain_log_weights",
    "identity_log_weights",
    "run_bench",
    "scaled_cases",
    "combine_scaling",
    "ik_timing",
    "simulate_timing",
    "run_study_process",
    "SCALE_POSES",
    "SCALE_STUDIES",
    "scale_studies",
    "default_location",
    "model_study_figures",
    "run_comparison",
    "targets_met",
]

#: The issue's targets, checked (not asserted) in the report.
TARGETS = {
    "scale_study_seconds": 60.0,
    "scale_study_peak_memory_mb": 2048.0,
    "example_scale_study_seconds": 120.0,
    "study_seconds": 20.0,
    "model_study_seconds": 30.0,
    "study_peak_memory_mb": 1024.0,
    "combine_seconds": 60.0,
    "combine_peak_memory_mb": 1024.0,
    "pruned_max_disagreement": 1e-12,
    "speedup_vs_literal": 1000.0,
    "max_disagreement": 1e-9,
    "ik_seconds": 5.0,
    "cost_per_case_vs_example": 2.0,
    "simulate_seconds": 5.0,
    "animation_seconds": 30.0,
}

#: Poses of the two studies at scale (:func:`scale_studies`).
SCALE_POSES = 100_000

#: The studies at scale: (model, locations or ``None`` for all, the target's key in
#: :data:`TARGETS`). The Gough-Stewart platform at the one location where every case is
#: restorable, and the paper's example at all its candidate locations.
SCALE_STUDIES = (
    ("gough-stewart", ("base_out",), "scale_study_seconds"),
    ("paper-3rrrs", None, "example_scale_study_seconds"),
)

#: The c_t of the method comparison.
COMPARISON_CT = (1, 10, 100, 1000, 10000)

#: The numbers of cases at which :func:`combine_scaling` times the combination.
SCALING_K = (10_000, 100_000, 1_000_000)

#: Up to this many cases the full path of :func:`ftjam.combination.combine` is timed whole.
FULL_MEASURED_K = 20_000

#: Beyond :data:`FULL_MEASURED_K`, the full path's time is that of this many columns of ``G``
#: (random candidates, every case; the best of three runs), times ``K`` over their number: the
#: log weights of eq. (16) are ``K`` such columns and the rest of the combination is ``O(K)``.
FULL_SAMPLE_COLUMNS = 64

#: Standard deviation, in degrees, of the random turns of the copies in :func:`scaled_cases`.
TILE_DEGREES = 1.0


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


def plain_log_weights(B):
    """``sum_g log|B_g . s_k|`` with one ``log`` per entry, one column of ``G`` at a time.

    An independent formulation of the log weights (not the library's kernel, which takes one
    ``log`` per product of 16 cosines and applies the zero rule), against which the benchmark
    checks them.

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
    c_t=10_000,
    seed=0,
    branch=0,
    location=LOCATION_A,
    literal_entries=1000,
    repeat=2,
    model=None,
    scaling=None,
    memory=True,
):
    """Time the literal and identity paths on the same cases, and optionally the combination.

    Parameters
    ----------
    c_t : int, optional
        Task poses (``K = n_ia c_t`` failure cases, ``n_ia`` active joints of the branch).
    seed : int, optional
        Seed of the poses, of the literal subsample and of :func:`combine_scaling`.
    branch : int, optional
    location : BackupLocation, optional
    literal_entries : int, optional
        Size of the literal subsample (about ``literal_entries`` entries of ``G``).
    repeat : int, optional
        The identity path is timed this many times; the best time counts.
    model : ParallelManipulator, optional
        The manipulator (the paper's example if omitted); its poses are sampled from its
        description's workspace.
    scaling : sequence of int, optional
        Numbers of cases for :func:`combine_scaling` on these cases (e.g. :data:`SCALING_K`);
        not run if omitted.
    memory : bool, optional
        Whether :func:`combine_scaling` measures the pruned path's memory in a fresh process.

    Returns
    -------
    dict
        Times in seconds, ``speedup_vs_literal``, ``max_disagreement`` (relative; the larger of
        ``max_disagreement_literal``, literal against identity entry by entry on the
        subsample, and ``max_disagreement_plain``, every ``log w_k`` against
        :func:`plain_log_weights`) and, with ``scaling``, ``scaling`` (the rows of
        :func:`combine_scaling`).
    """
    model = example_manipulator() if model is None else model
    poses = sample_poses(c_t, seed, model)
    cases = failure_cases(model, poses, branch, location)
    B, d = cases.B, cases.d
    K = cases.K
    t_identity, lw = _best_time(lambda: identity_log_weights(B, d), repeat)
    lw_plain = plain_log_weights(B)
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
    dis_plain = _relative(lw[finite], lw_plain[finite] - float(np.sum(np.log(d))))
    fig = {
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
        "speedup_vs_literal": t_literal / t_identity,
        "max_disagreement": max(dis_literal, dis_plain),
        "max_disagreement_literal": dis_literal,
        "max_disagreement_plain": dis_plain,
    }
    if scaling is not None:
        fig["scaling"] = combine_scaling(B, d, scaling, seed, per_entry, memory)
    return fig


def scaled_cases(B, d, K, seed=0, degrees=TILE_DEGREES):
    """``K`` failure cases from ``K_0`` realistic ones: the cases, then turned copies of them.

    Rows ``0 .. K_0 - 1`` are ``(B, d)`` themselves (so the first ``K <= K_0`` cases are
    sampled ones); each further copy turns every row ``B_g`` by its own random rotation (axis
    uniform on the sphere, angle normal with standard deviation ``degrees``) and scales its
    ``d_g`` by ``exp(N(0, 0.01))``: the same spread of directions as the sampled poses', a
    little smoothed, standing in for more poses (whose inverse kinematics would dominate).

    Parameters
    ----------
    B : array_like, shape (K_0, 3)
        The rows ``B_g`` of the failure cases (eq. 10), one per case.
    d : array_like, shape (K_0,)
        The positive ``d_g = |N^T c_j|`` of the cases (the denominators of eq. 12).
    K : int
        Number of cases wanted.
    seed : int, optional
        Seed of the rotations.
    degrees : float, optional
        Standard deviation of the rotation angles.

    Returns
    -------
    B : numpy.ndarray, shape (K, 3)
    d : numpy.ndarray, shape (K,)

    Examples
    --------
    >>> B, d = scaled_cases([[1.0, 0.0, 0.0], [0.0, 2.0, 0.0]], [1.0, 1.0], 5)
    >>> B.shape, bool(np.allclose(np.linalg.norm(B, axis=1), [1, 2, 1, 2, 1]))
    ((5, 3), True)
    """
    B, d = check_cases(B, d)
    K = check_count(K, "K")
    K0 = B.shape[0]
    rng = np.random.default_rng(check_seed(seed))
    blocks, ds = [B], [d]
    for _ in range(1, -(-K // K0)):
        axis = rng.normal(size=(K0, 3))
        axis /= np.linalg.norm(axis, axis=1, keepdims=True)
        angle = np.radians(degrees) * rng.normal(size=(K0, 1))
        c, s = np.cos(angle), np.sin(angle)
        along = np.sum(axis * B, axis=1, keepdims=True) * axis
        blocks.append(B * c + np.cross(axis, B) * s + along * (1.0 - c))  # Rodrigues
        ds.append(d * np.exp(0.01 * rng.normal(size=K0)))
    return np.concatenate(blocks)[:K], np.concatenate(ds)[:K]


#: ``combine`` in a fresh process on the cases of an ``.npz`` file; it prints its peak resident
#: memory (``VmHWM`` of ``/proc/self/status``, kilobytes) before and after, and the seconds.
_COMBINE_CODE = (
    "import sys, time\n"
    "import numpy as np\n"
    "from ftjam.combination import combine\n"
    "def peak():\n"
    "    try:\n"
    "        with open('/proc/self/status', encoding='ascii') as fh:\n"
    "            return float([l.split()[1] for l in fh if l.startswith('VmHWM:')][0])\n"
    "    except (OSError, IndexError):\n"
    "        return float('nan')\n"
    "data = np.load(sys.argv[1])\n"
    "B, d = data['B'], data['d']\n"
    "before = peak()\n"
    "t0 = time.perf_counter()\n"
    "combine(B, d, method=sys.argv[2], chunk_entries=int(sys.argv[3]))\n"
    "print(before, peak(), time.perf_counter() - t0)\n"
)


def _fresh_process_memory(B, d, method, chunk_entries):
    """Peak resident memory (MB) of a fresh process combining ``(B, d)``, before and after."""
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "cases.npz")
        np.savez(path, B=B, d=d)
        cmd = [sys.executable, "-c", _COMBINE_CODE, path, method, str(chunk_entries)]
        out = subprocess.run(cmd, capture_output=True, text=True, check=True)
    before, after, seconds = (float(x) for x in out.stdout.split())
    return before / 1024.0, after / 1024.0, seconds


def _agreement(full, pruned):
    """Largest relative disagreement of eqs. (16)-(20) and whether the decisions are the same."""
    if np.isfinite(full.log_w_opt):
        d_opt = abs(pruned.log_w_opt - full.log_w_opt) / max(abs(full.log_w_opt), 1e-300)
    else:
        d_opt = 0.0 if pruned.log_w_opt == full.log_w_opt else np.inf
    top = float(full.log_w.max())
    d_top = 0.0 if pruned.log_w.max() == top else abs(pruned.log_w.max() - top) / abs(top)
    f_rel = np.abs(pruned.f_opt - full.f_opt) / np.maximum(np.abs(full.f_opt), 1e-300)
    disagreement = max(float(np.abs(pruned.s_opt - full.s_opt).max()), float(f_rel.max()))
    same = (
        pruned.best_single == full.best_single
        and pruned.degenerate == full.degenerate
        and pruned.reasons == full.reasons
        and bool(np.array_equal(pruned.tied, full.tied))
        and bool(np.array_equal(pruned.S_aligned, full.S_aligned))
    )
    return max(disagreement, float(d_opt), float(d_top)), same


def combine_scaling(B, d, K_values=SCALING_K, seed=0, literal_seconds_per_entry=None, memory=True):
    """The full and the pruned path of :func:`ftjam.combination.combine` at growing ``K``.

    For each ``K`` the cases are :func:`scaled_cases` of ``(B, d)``; both paths run with the
    study's chunking (four columns of ``G`` at a time, the fastest for the full path).

    * **literal**: ``literal_seconds_per_entry * K**2`` (extrapolated; ``None`` without it);
    * **full**: measured up to :data:`FULL_MEASURED_K`, then the time of
      :data:`FULL_SAMPLE_COLUMNS` random columns of ``G`` times ``K`` over their number
      (``full_measured`` says which);
    * **pruned**: measured, with the peak resident memory of a fresh process that loads the
      cases and combines them (``VmHWM``; ``pruned_memory_before_mb`` is the same process's
      peak before it combines: the interpreter, numpy and the cases).

    Agreement, where the full path was measured: ``max_disagreement``, the largest of the
    absolute difference of ``s_opt``, the relative differences of ``f_opt``, ``log w_opt`` and
    the largest ``log w``; ``same_decisions``: the same index of the largest weight, degeneracy,
    reasons, tie flags and senses. Beyond, on the sampled columns: ``sample_disagreement``
    (relative, where the pruned path evaluated exactly) and ``bounds_hold`` (its bounds are at
    least the full path's values elsewhere), and ``top_disagreement``, the full path's
    ``log w`` of the pruned path's best candidate against the pruned path's largest.

    Parameters
    ----------
    B : array_like, shape (K_0, 3)
        The rows ``B_g`` of the sampled failure cases (eq. 10).
    d : array_like, shape (K_0,)
        Their positive ``d_g = |N^T c_j|`` (the denominators of eq. 12).
    K_values : sequence of int, optional
        Numbers of cases.
    seed : int, optional
        Seed of the copies and of the sampled columns.
    literal_seconds_per_entry : float, optional
        The literal path's time per entry of ``G`` (from :func:`run_bench`).
    memory : bool, optional
        Measure the pruned path's memory in a fresh process.

    Returns
    -------
    list of dict
        One row per ``K``: ``K``, ``sampled`` (cases from sampled poses, the others turned
        copies), the times ``literal_seconds_extrapolated``, ``full_seconds``,
        ``pruned_seconds``, ``speedup_vs_full``, the memory, the agreement above and the
        pruning statistics (``kept``, ``pruned``, ``bounded``, ``cells``, ``terms`` and
        ``terms_fraction``, the terms over the full path's ``K**2``).
    """
    B, d = check_cases(B, d)
    rows = []
    rng = np.random.default_rng(check_seed(seed))
    for K in K_values:
        K = check_count(K, "K_values")
        Bk, dk = scaled_cases(B, d, K, seed)
        chunk = CHUNK_COLUMNS * K
        t0 = time.perf_counter()
        pruned = combine(Bk, dk, method="pruned", chunk_entries=chunk)
        t_pruned = time.perf_counter() - t0
        stats = pruned.pruning
        row = {
            "K": K,
            "sampled": min(K, B.shape[0]),
            "literal_seconds_extrapolated": (
                None if literal_seconds_per_entry is None else literal_seconds_per_entry * K * K
            ),
            "pruned_seconds": t_pruned,
            "kept": stats["kept"],
            "pruned": stats["pruned"],
            "bounded": stats["bounded"],
            "cells": stats["cells"],
            "terms": stats["terms"],
            "terms_fraction": stats["terms"] / K**2,
        }
        if K <= FULL_MEASURED_K:
            t0 = time.perf_counter()
            full = combine(Bk, dk, method="full", chunk_entries=chunk)
            row["full_seconds"] = time.perf_counter() - t0
            row["full_measured"] = True
            row["max_disagreement"], row["same_decisions"] = _agreement(full, pruned)
        else:
            cols = np.sort(rng.choice(K, size=min(K, FULL_SAMPLE_COLUMNS), replace=False))
            S_cols = pruned.S[:, cols]
            t_sample, sample = _best_time(partial(log_weights, Bk, dk, S_cols, chunk), 3)
            row["full_seconds"] = t_sample * K / cols.size
            row["full_measured"] = False
            exact = pruned.log_w_exact[cols]
            got = pruned.log_w[cols]
            rel = np.abs(got[exact] - sample[exact]) / np.maximum(np.abs(sample[exact]), 1.0)
            row["sample_disagreement"] = float(rel.max()) if rel.size else 0.0
            slack = 1e-9 * np.maximum(np.abs(sample[~exact]), 1.0)
            row["bounds_hold"] = bool(np.all(got[~exact] >= sample[~exact] - slack))
            top = log_weights(Bk, dk, pruned.S[:, [pruned.best_single]], chunk)[0]
            best = float(pruned.log_w.max())
            row["top_disagreement"] = abs(top - best) / max(abs(best), 1.0)
        row["speedup_vs_full"] = row["full_seconds"] / t_pruned
        if memory:
            before, peak, seconds = _fresh_process_memory(Bk, dk, "pruned", chunk)
            row["pruned_memory_before_mb"] = before
            row["pruned_peak_memory_mb"] = peak
            row["pruned_seconds_fresh_process"] = seconds
        rows.append(row)
    return rows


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
        includes the parent's size at the fork; NaN on a platform without either; plus the
        sum of the peaks of the study's worker processes, an upper bound of what they held
        at once), ``study_workers`` (the worker processes, 1 for none),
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
        "study_peak_memory_mb": kb / 1024.0 + float(out["timing"].get("worker_peak_mb", 0.0)),
        "study_workers": int(out["timing"].get("workers", 1)),
        "study_timing": out["timing"],
    }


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
    from .description import builtin_manipulator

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


#: The number of cases at which the combination's targets apply.
COMBINE_TARGET_K = 1_000_000


def targets_met(fig):
    """Which of :data:`TARGETS` the figures meet.

    Parameters
    ----------
    fig : dict
        The figures of :func:`run_bench` updated with :func:`run_study_process` (and, for the
        combination's targets, with ``scaling`` rows up to :data:`COMBINE_TARGET_K` cases).

    Returns
    -------
    dict of str to bool
        One entry per key of :data:`TARGETS` that the figures measure; ``study_seconds`` is
        checked against ``model_study_seconds`` for a manipulator other than the example.
        ``combine_seconds`` and ``combine_peak_memory_mb`` are the pruned path's at
        :data:`COMBINE_TARGET_K` cases; ``pruned_max_disagreement`` holds when every scaling
        row agrees within it, with the same decisions and bounds that hold.
    """
    example = fig.get("study_model", "paper-3rrrs") == "paper-3rrrs"
    seconds = TARGETS["study_seconds" if example else "model_study_seconds"]
    met = {}
    if "study_seconds" in fig:
        met["study_seconds"] = fig["study_seconds"] <= seconds
        met["study_peak_memory_mb"] = fig["study_peak_memory_mb"] <= TARGETS["study_peak_memory_mb"]
    met["speedup_vs_literal"] = fig["speedup_vs_literal"] >= TARGETS["speedup_vs_literal"]
    met["max_disagreement"] = fig["max_disagreement"] <= TARGETS["max_disagreement"]
    if "ik_seconds" in fig:
        met["ik_seconds"] = fig["ik_seconds"] <= TARGETS["ik_seconds"]
    for key in ("simulate_seconds", "animation_seconds"):
        if key in fig:
            met[key] = fig[key] <= TARGETS[key]
    if "cost_per_case_vs_example" in fig:
        met["cost_per_case_vs_example"] = (
            fig["cost_per_case_vs_example"] <= TARGETS["cost_per_case_vs_example"]
        )
    for row in fig.get("scale_studies") or []:
        ok = row["study_seconds"] <= TARGETS[row["target"]]
        met[row["target"]] = met.get(row["target"], True) and ok
        memory_ok = row["study_peak_memory_mb"] <= TARGETS["scale_study_peak_memory_mb"]
        met["scale_study_peak_memory_mb"] = (
            met.get("scale_study_peak_memory_mb", True) and memory_ok
        )
    rows = fig.get("scaling") or []
    big = [r for r in rows if r["K"] >= COMBINE_TARGET_K]
    if big:
        met["combine_seconds"] = all(r["pruned_seconds"] <= TARGETS["combine_seconds"] for r in big)
        if all("pruned_peak_memory_mb" in r for r in big):
            met["combine_peak_memory_mb"] = all(
                r["pruned_peak_memory_mb"] <= TARGETS["combine_peak_memory_mb"] for r in big
            )
    if rows:
        limit = TARGETS["pruned_max_disagreement"]
        met["pruned_max_disagreement"] = all(
            r.get("same_decisions", True)
            and r.get("bounds_hold", True)
            and max(
                r.get(key, 0.0)
                for key in ("max_disagreement", "sample_disagreement", "top_disagreement")
            )
            <= limit
            for r in rows
        )
    return met
