"""Worker processes: one pool of spawned processes that the large batches share.

The inverse kinematics of many poses (:mod:`ftjam.kinematics`, by blocks of poses) and the
study's (branch, location) pairs (:mod:`ftjam.study`) are independent pieces of work; above a
size where starting processes pays, they are spread over one worker process per usable
processor. Each piece is computed by the same function on the same input whichever process
runs it, so the result does not depend on the number of workers beyond the last bit (a copy
of an array in another process may take other SIMD loops); the decisions built on it use the
package's tolerances. The workers are started with ``spawn`` (no fork of a process that holds
threads), once, and kept for the life of the process.
"""

from __future__ import annotations

import atexit
import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor

__all__ = ["usable_cpus", "peak_memory_kb", "worker_pool", "shutdown_workers"]

_POOL = {}


def usable_cpus():
    """The processors this process may run on (at least 1).

    Examples
    --------
    >>> usable_cpus() >= 1
    True
    """
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - platforms without sched_getaffinity
        return max(1, os.cpu_count() or 1)


def peak_memory_kb():
    """This process's peak resident memory (``VmHWM`` of ``/proc``) in kB; NaN without it.

    What the benchmarks report for a study or a combination in a fresh process, and what a
    worker reports with each piece of work.

    Examples
    --------
    >>> import math, sys
    >>> peak = peak_memory_kb()
    >>> peak > 0 if sys.platform.startswith("linux") else math.isnan(peak)
    True
    """
    try:
        with open("/proc/self/status", encoding="ascii") as fh:
            return float(next(line.split()[1] for line in fh if line.startswith("VmHWM:")))
    except (OSError, StopIteration, ValueError, IndexError):
        return float("nan")


def worker_pool(workers):
    """The shared pool of ``workers`` spawned worker processes (started on first use).

    Parameters
    ----------
    workers : int
        Number of worker processes (at least 2; a pool of another size replaces the old one).

    Returns
    -------
    concurrent.futures.ProcessPoolExecutor
    """
    workers = int(workers)
    if workers < 2:
        raise ValueError(f"workers must be at least 2 for a pool, got {workers}")
    pool = _POOL.get("pool")
    if pool is not None and _POOL.get("size") == workers:
        return pool
    shutdown_workers()
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"))
    _POOL.update(pool=pool, size=workers)
    return pool


def shutdown_workers():
    """Stop the shared worker processes, if any (they start again when next needed)."""
    pool = _POOL.pop("pool", None)
    _POOL.pop("size", None)
    if pool is not None:
        pool.shutdown(wait=True, cancel_futures=True)


atexit.register(shutdown_workers)
