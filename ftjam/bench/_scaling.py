"""The combination at growing ``K``: the literal, full ``K x K`` and pruned paths, same cases."""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from functools import partial

import numpy as np

from ..checks import check_count, check_seed
from ..combination import check_cases, combine, log_weights
from ..study import CHUNK_COLUMNS
from ._targets import FULL_MEASURED_K, FULL_SAMPLE_COLUMNS, SCALING_K, TILE_DEGREES

__all__ = [
    "scaled_cases",
    "combine_scaling",
]


def _best_time(func, repeat):
    best, out = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = func()
        best = min(best, time.perf_counter() - t0)
    return best, out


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
    "from ftjam.workers import peak_memory_kb as peak\n"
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
    study's chunking (``ftjam.study.CHUNK_COLUMNS`` columns of ``G`` at a time).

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
