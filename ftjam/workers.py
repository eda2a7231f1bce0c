"""Worker processes: one owner of the pool of spawned processes that the large batches share.

The inverse kinematics of many poses (:mod:`ftjam.kinematics`, by blocks of poses) and the
study's (branch, location) pairs (:mod:`ftjam.study`) are independent pieces of work; above a
size where starting processes pays, they are spread over one worker process per usable
processor. Each piece is computed by the same function on the same input whichever process
runs it, so the result does not depend on the number of workers beyond the last bit (a copy
of an array in another process may take other SIMD loops); the decisions built on it use the
package's tolerances. The workers are started with ``spawn`` (no fork of a process that holds
threads), on first use, and kept for the life of the process.

How the pool behaves
--------------------
One owner.
    This module alone holds the pool (a ``concurrent.futures.ProcessPoolExecutor``);
    the package asks it for a *batch* (:class:`WorkerBatch`, :func:`map_in_workers`), never
    for the executor.
Nested requests.
    A batch started while another is in progress (the inverse kinematics of a moving link's
    frames, computed between the submissions of a study spread over the workers) is served by
    the same pool, whatever number of workers it asks for: its tasks queue behind the others.
    The pool is replaced by one of another size only when no batch is in progress; it is
    never shut down under a caller (:func:`shutdown_workers` refuses while a batch runs).
A broken pool.
    When a worker process dies (killed by the system, as an out-of-memory kill does, or
    exiting), the pool is broken. The batch that finds it warns (:class:`WorkersWarning`),
    replaces the pool and submits its unfinished tasks again; if the new pool breaks too, it
    runs the rest in this process. The tasks are the same functions on the same inputs, so the
    result is the one of a run without workers, and later batches get a working pool.
A main script that the workers cannot import again.
    Spawned workers import the main script again (as ``__mp_main__``). A script read from
    standard input (``python - < script.py``) cannot be read again, and a script that calls the
    package outside ``if __name__ == "__main__":`` would run that call again in every worker
    (multiprocessing stops it with its "bootstrapping phase" error). In both cases the work
    runs in this process, and one :class:`WorkersWarning`, given before any process starts,
    says how to get the workers: put the script's work under
    ``if __name__ == "__main__":`` (and, for standard input, save the script in a file).
    Once found, this holds for the rest of the process (the work outside the guard would run
    again in every worker, even for a later call from inside the guard).
    ``python -c``, ``python -m ftjam``, the interactive interpreter and Jupyter import no
    script in the workers, and use them. A batch inside a worker process runs in that process
    (no pool inside a pool).

Environment variables
---------------------
Speed only: they decide where the workers are used, not the result (the tests lower them to
reach the workers with a small case).

``FTJAM_PARALLEL_IK_FROM``
    The poses from which the inverse kinematics spreads its blocks over the workers
    (``PARALLEL_IK_FROM`` of the inverse kinematics, 20,000 by default; the blocks hold 1,024
    poses, so at least 2,049 poses are needed for two blocks).
``FTJAM_PARALLEL_FROM``
    Poses times (branch, location) pairs from which a study uses the workers by default
    (:data:`ftjam.study.PARALLEL_FROM`, 200,000).

Each is read once, when its module is imported (a positive integer; anything else is refused
with a ``ValueError`` naming the variable).
"""

from __future__ import annotations

import ast
import atexit
import multiprocessing
import numbers
import os
import sys
import threading
import warnings
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool

__all__ = [
    "usable_cpus",
    "peak_memory_kb",
    "WorkersWarning",
    "count_from_environment",
    "serial_reason",
    "available_workers",
    "WorkerBatch",
    "map_in_workers",
    "shutdown_workers",
]

_LOCK = threading.RLock()
#: The one pool: the executor, its size and the batches in progress.
_STATE = {"pool": None, "size": 0, "batches": 0}
#: Set in each worker process by the pool's initializer.
_IN_WORKER = False
#: Whether this process has given its warning about a main script the workers cannot import,
#: and why they cannot (kept once found).
_WARNED = {"main": False, "reason": None}
_PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))
_GUARD_LINES = {}


class WorkersWarning(RuntimeWarning):
    """The worker processes were not used as asked: a main script they cannot import again,
    or a worker that died (the work then runs again, with the same result)."""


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


def count_from_environment(name, default):
    """The positive integer in the environment variable ``name``, else ``default``.

    Parameters
    ----------
    name : str
        The variable (e.g. ``"FTJAM_PARALLEL_IK_FROM"``).
    default : int

    Returns
    -------
    int

    Raises
    ------
    ValueError
        If the variable is set to anything but a positive integer.

    Examples
    --------
    >>> count_from_environment("FTJAM_NOT_A_SETTING", 20_000)
    20000
    """
    text = os.environ.get(name)
    if text is None or not text.strip():
        return int(default)
    try:
        value = int(text.strip().replace("_", ""))
    except ValueError:
        value = 0
    if value < 1:
        raise ValueError(
            f"the environment variable {name} must be a positive integer, got {text!r}"
        )
    return value


# -- when the workers cannot be used ------------------------------------------------------


def _is_main_test(test):
    """Whether an ``if`` test compares ``__name__`` with ``"__main__"``."""
    for node in ast.walk(test):
        if isinstance(node, ast.Compare):
            parts = [node.left, *node.comparators]
            name = any(isinstance(p, ast.Name) and p.id == "__name__" for p in parts)
            main = any(isinstance(p, ast.Constant) and p.value == "__main__" for p in parts)
            if name and main:
                return True
    return False


def _guarded_lines(path):
    """The line ranges of the bodies of ``if __name__ == "__main__":`` in a file (cached).

    ``None`` when the file cannot be read or parsed.
    """
    try:
        stamp = os.stat(path).st_mtime_ns
    except OSError:
        return None
    key = (path, stamp)
    if key not in _GUARD_LINES:
        try:
            with open(path, encoding="utf-8") as fh:
                tree = ast.parse(fh.read(), filename=path)
        except (OSError, SyntaxError, ValueError, UnicodeDecodeError):
            _GUARD_LINES[key] = None
        else:
            _GUARD_LINES[key] = [
                (node.body[0].lineno, node.body[-1].end_lineno)
                for node in ast.walk(tree)
                if isinstance(node, ast.If) and _is_main_test(node.test)
            ]
    return _GUARD_LINES[key]


def _unguarded_line(main, path):
    """The line of the main module's code running now outside its ``__main__`` guard, or None.

    The main module's top-level code is on the stack while the script runs; the line it is at
    (the call that led here) is guarded when it lies in the body of an
    ``if __name__ == "__main__":``. A file that cannot be read counts as unguarded.
    """
    frame = sys._getframe(1)
    namespace = vars(main)
    while frame is not None:
        if frame.f_code.co_name == "<module>" and frame.f_globals is namespace:
            ranges = _guarded_lines(path)
            line = frame.f_lineno
            if ranges is None or not any(lo <= line <= hi for lo, hi in ranges):
                return line
        frame = frame.f_back
    return None


def _main_reason():
    """Why the spawned workers cannot import the main module again, or None."""
    main = sys.modules.get("__main__")
    if main is None:
        return None
    name = getattr(getattr(main, "__spec__", None), "name", None)
    path = getattr(main, "__file__", None)
    if name is not None and (name == "__main__" or name.endswith(".__main__")):
        return None  # a package's __main__ (python -m ftjam) is not run again in a worker
    if name is None:
        if path is None:
            return None  # python -c, the interactive interpreter: nothing is imported again
        full = path
        if not os.path.isabs(full):
            full = os.path.join(multiprocessing.process.ORIGINAL_DIR or os.getcwd(), full)
        if not os.path.isfile(full):
            where = (
                "was read from standard input (`python -`)"
                if path == "<stdin>"
                else f"{path} is not a file"
            )
            return (
                f"the main script {where}, and the spawned worker processes cannot read it "
                "again. To use the worker processes, save the script in a file, put its work "
                'under `if __name__ == "__main__":` and run `python file.py`'
            )
        path = full
    if path is None:
        return None
    line = _unguarded_line(main, path)
    if line is None:
        return None
    return (
        f"the main script {path} runs this call from line {line}, outside "
        '`if __name__ == "__main__":`, and each spawned worker process would run it again '
        "when it imports the script. To use the worker processes, put the script's work "
        'under `if __name__ == "__main__":`'
    )


def serial_reason():
    """Why this process cannot use the worker processes now, or ``None`` when it can.

    A main script that the spawned workers cannot import again (module notes), or this
    process is a worker itself (or is importing its main script as one). Once the main
    script is found so, the answer stays for the life of the process: a script with work
    outside its ``__main__`` guard would run that work again in every worker, even when a
    later call comes from inside the guard.

    Returns
    -------
    str or None

    Examples
    --------
    >>> serial_reason() is None or isinstance(serial_reason(), str)
    True
    """
    if _IN_WORKER or getattr(multiprocessing.current_process(), "_inheriting", False):
        return "this process is a worker process (a batch there runs in it)"
    if _WARNED.get("reason") is None:
        _WARNED["reason"] = _main_reason()
    return _WARNED["reason"]


def _user_stacklevel():
    """The ``stacklevel`` of the first caller outside the package (for a warning)."""
    level, frame = 1, sys._getframe(1)
    while frame is not None and os.path.abspath(frame.f_code.co_filename).startswith(
        _PACKAGE_DIR + os.sep
    ):
        frame, level = frame.f_back, level + 1
    return level


def available_workers(workers):
    """``workers``, or 1 when this process cannot use worker processes (warned once).

    Parameters
    ----------
    workers : int
        The processes asked for (1: none).

    Returns
    -------
    int

    Warns
    -----
    WorkersWarning
        Once per process, when ``workers > 1`` and the main script cannot be imported again
        by spawned workers (module notes): the message says why and how to get the workers.

    Examples
    --------
    >>> available_workers(1)
    1
    """
    workers = int(workers)
    if workers < 2:
        return max(workers, 1)
    reason = serial_reason()
    if reason is None:
        return workers
    if not _IN_WORKER and not _WARNED["main"]:
        _WARNED["main"] = True
        warnings.warn(
            f"ftjam runs its large batches in this process only: {reason}.",
            WorkersWarning,
            stacklevel=_user_stacklevel(),
        )
    return 1


# -- the one pool -----------------------------------------------------------------------------


def _mark_worker():
    """The pool's initializer: this process is a worker."""
    global _IN_WORKER
    _IN_WORKER = True


def _new_pool(size):
    return ProcessPoolExecutor(
        max_workers=size,
        mp_context=multiprocessing.get_context("spawn"),
        initializer=_mark_worker,
    )


def _is_broken(pool):
    # the executor's own flag (its public sign is BrokenProcessPool on submit or result)
    return bool(getattr(pool, "_broken", False))


def _acquire(workers):
    """The pool for a new batch of ``workers`` processes (a batch in progress keeps its pool)."""
    with _LOCK:
        pool = _STATE["pool"]
        idle = _STATE["batches"] == 0
        if pool is not None and (_is_broken(pool) or (idle and _STATE["size"] != workers)):
            _STATE["pool"] = None
            pool.shutdown(wait=not _is_broken(pool), cancel_futures=True)
            pool = None
        if pool is None:
            pool = _new_pool(workers)
            _STATE["pool"], _STATE["size"] = pool, workers
        _STATE["batches"] += 1
        return pool


def _release():
    with _LOCK:
        _STATE["batches"] -= 1


def _replace(broken):
    """The current pool, after replacing ``broken`` by a new one if it is still the current."""
    with _LOCK:
        if _STATE["pool"] is broken or _STATE["pool"] is None:
            _STATE["pool"] = _new_pool(max(2, _STATE["size"]))
            if broken is not None:
                broken.shutdown(wait=False, cancel_futures=True)
        return _STATE["pool"]


class WorkerBatch:
    """A batch of independent tasks for the worker processes, results in submission order.

    A context manager: ``with WorkerBatch(3) as batch: batch.submit(f, x)...``, then
    ``batch.results()``. It takes the shared pool on entry (a batch in progress elsewhere in
    this process shares it, whatever its size) and runs the tasks in this process when
    ``workers`` is 1 or the workers cannot be used (:func:`available_workers`). A task that
    raises raises from :meth:`results` at its place, as it would in a plain loop. A worker
    that dies is handled as the module notes say (the result does not change).

    Parameters
    ----------
    workers : int
        The worker processes asked for (at least 1).

    Examples
    --------
    >>> import math
    >>> with WorkerBatch(1) as batch:
    ...     for x in (1.0, 4.0, 9.0):
    ...         batch.submit(math.sqrt, x)
    ...     list(batch.results())
    [1.0, 2.0, 3.0]
    """

    def __init__(self, workers):
        if isinstance(workers, bool) or not isinstance(workers, numbers.Integral) or workers < 1:
            raise ValueError(f"workers must be a positive integer, got {workers!r}")
        self.workers = available_workers(int(workers))
        self._pool = None
        self._serial = self.workers < 2
        self._tasks, self._futures = [], []
        self._restarts = 0
        self._entered = False

    def __enter__(self):
        if self._entered:
            raise RuntimeError("a WorkerBatch is used once")
        self._entered = True
        if not self._serial:
            self._pool = _acquire(self.workers)
        return self

    def __exit__(self, *exc):
        if self._pool is not None:
            for future in self._futures:
                if future is not None:
                    future.cancel()  # what a caller did not collect (an error) stops here
            self._pool = None
            _release()
        self._tasks, self._futures = [], []
        return False

    def submit(self, fn, *args):
        """Queue ``fn(*args)``.

        Parameters
        ----------
        fn : callable
            A function a worker can import (defined at the top level of a module).
        *args
            Its arguments (picklable).
        """
        if not self._entered:
            raise RuntimeError("submit within `with WorkerBatch(...) as batch:`")
        self._tasks.append((fn, args))
        self._futures.append(None)
        self._send(len(self._tasks) - 1)

    def _send(self, i):
        while not self._serial:
            fn, args = self._tasks[i]
            try:
                self._futures[i] = self._pool.submit(fn, *args)
                return
            except BrokenProcessPool:
                self._recover(i)
        self._futures[i] = None

    def results(self):
        """The tasks' results, in the order they were submitted (a generator)."""
        i = 0
        while i < len(self._tasks):
            yield self._result(i)
            self._tasks[i] = self._futures[i] = None  # free the task's input and result
            i += 1

    def _result(self, i):
        while True:
            future = self._futures[i]
            if future is None:
                fn, args = self._tasks[i]
                return fn(*args)
            try:
                return future.result()
            except BrokenProcessPool:
                self._recover(i)

    def _recover(self, first):
        """A worker died: a new pool for the unfinished tasks, or this process the second time."""
        broken = self._pool
        self._restarts += 1
        unfinished = [
            j
            for j in range(first, len(self._tasks))
            if self._tasks[j] is not None and not _finished(self._futures[j])
        ]
        self._pool = _replace(broken)
        if self._restarts == 1:
            warnings.warn(
                "a worker process died (killed by the system, e.g. out of memory, or it "
                f"exited); the pool of worker processes is replaced and {len(unfinished)} "
                "unfinished task(s) run again (the result does not change)",
                WorkersWarning,
                stacklevel=_user_stacklevel(),
            )
            for j in unfinished:
                self._futures[j] = None
            for j in unfinished:
                if self._serial:
                    break
                self._send(j)
        else:
            warnings.warn(
                "a worker process died again; the remaining tasks of this batch run in this "
                "process (the result does not change)",
                WorkersWarning,
                stacklevel=_user_stacklevel(),
            )
            self._serial = True
            for j in unfinished:
                self._futures[j] = None


def _finished(future):
    """Whether a future holds the task's own outcome (a result or the task's exception)."""
    if future is None or not future.done() or future.cancelled():
        return False
    return not isinstance(future.exception(), BrokenProcessPool)


def map_in_workers(fn, *iterables, workers):
    """``[fn(*args) for args in zip(*iterables)]`` over ``workers`` processes, in order.

    Parameters
    ----------
    fn : callable
        A function a worker can import (defined at the top level of a module).
    *iterables
        Its arguments, zipped.
    workers : int
        The worker processes asked for (1: this process only).

    Returns
    -------
    list

    Examples
    --------
    >>> map_in_workers(pow, [2, 3], [3, 2], workers=1)
    [8, 9]
    """
    with WorkerBatch(workers) as batch:
        for args in zip(*iterables, strict=True):
            batch.submit(fn, *args)
        return list(batch.results())


def shutdown_workers():
    """Stop the shared worker processes, if any (they start again when next needed).

    Raises
    ------
    RuntimeError
        While a batch is in progress (the pool is never shut down under a caller).
    """
    with _LOCK:
        if _STATE["batches"]:
            raise RuntimeError(
                f"the worker processes serve {_STATE['batches']} batch(es) in progress; "
                "shut them down when those have finished"
            )
        pool = _STATE["pool"]
        _STATE["pool"], _STATE["size"] = None, 0
    if pool is not None:
        pool.shutdown(wait=not _is_broken(pool), cancel_futures=True)


def _shutdown_at_exit():
    with _LOCK:
        _STATE["batches"] = 0
    shutdown_workers()


atexit.register(_shutdown_at_exit)
