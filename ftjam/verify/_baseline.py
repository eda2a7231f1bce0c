"""The Ref. [4] baseline: the Lagrange approach and the algebraic method timed side by side.

:func:`run_baseline` runs :func:`ftjam.symbolic.lagrange_backup_axis` and :func:`ftjam.combine`
on the cases of ``1, 2, ..., N`` poses; :func:`format_baseline` prints the table and
:func:`read_baseline` reads a stored run.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass

from .. import symbolic as sym
from ..combination import combine
from ..model import example_manipulator
from ._cases import baseline_cases, baseline_poses
from ._results import SEED

__all__ = [
    "BaselineRow",
    "run_baseline",
    "format_baseline",
    "read_baseline",
]


# ------------------------------------------------------------------------------------------
# The Ref. [4] baseline table
# ------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class BaselineRow:
    """One line of the baseline: ``c_t`` poses, ``K = 2 c_t`` cases, both methods.

    Attributes
    ----------
    poses : int
        Number of poses ``c_t``.
    cases : int
        Number of failure cases ``K = 2 c_t``.
    status : str
        ``"ok"``, ``"timeout"`` or ``"failed"`` for the Lagrange approach.
    lagrange_seconds : float
        Time of the symbolic solution (seconds).
    n_candidates, n_real : int or None
        Stationary points found, and how many are real.
    lagrange_axis : list of float or None
        The Lagrange approach's axis, when it finished.
    lagrange_log_w : float or None
        Its log weight of eq. (20).
    algebraic_seconds : float
        Time of the paper's algebraic method (seconds).
    algebraic_axis : list of float
        The paper's ``s_opt`` of eq. (18).
    algebraic_log_w : float
        Its log weight of eq. (20).
    message : str
        Why the Lagrange approach did not finish, if it did not.
    """

    poses: int
    cases: int
    status: str
    lagrange_seconds: float
    n_candidates: int | None
    n_real: int | None
    lagrange_axis: list | None
    lagrange_log_w: float | None
    algebraic_seconds: float
    algebraic_axis: list
    algebraic_log_w: float
    message: str = ""


def _rounded(x, n=6):
    return None if x is None else [round(float(v), n) + 0.0 for v in x]


def run_baseline(max_poses=5, timeout=60.0, seed=SEED, pose_counts=None, progress=None):
    """Ref. [4]'s Lagrange approach and the algebraic method on ``1 .. max_poses`` poses.

    Parameters
    ----------
    max_poses : int, optional
    timeout : float, optional
        Seconds allowed for each Lagrange solve.
    seed : int, optional
        Seed of :func:`baseline_poses`.
    pose_counts : sequence of int, optional
        Pose counts to run (default ``1 .. max_poses``).
    progress : callable, optional
        Called with each finished :class:`BaselineRow`.

    Returns
    -------
    list of BaselineRow
    """
    if isinstance(max_poses, bool) or not isinstance(max_poses, int) or max_poses < 1:
        raise ValueError(f"max_poses must be a positive integer, got {max_poses!r}")
    counts = list(range(1, max_poses + 1)) if pose_counts is None else list(pose_counts)
    model = example_manipulator()
    poses = baseline_poses(max(counts), seed, model)
    rows = []
    for c in counts:
        B, d = baseline_cases(poses[:c], model=model)
        t0 = time.perf_counter()
        res = combine(B, d)
        alg_seconds = time.perf_counter() - t0
        lag = sym.lagrange_backup_axis(B, d, timeout=timeout)
        row = BaselineRow(
            poses=c,
            cases=int(B.shape[0]),
            status=lag.status,
            lagrange_seconds=round(lag.seconds, 3),
            n_candidates=lag.n_candidates,
            n_real=lag.n_real,
            lagrange_axis=_rounded(lag.axis),
            lagrange_log_w=None if lag.log_w is None else round(lag.log_w, 6),
            algebraic_seconds=round(alg_seconds, 6),
            algebraic_axis=_rounded(res.s_opt),
            algebraic_log_w=round(float(res.log_w_opt), 6),
            message=lag.message,
        )
        rows.append(row)
        if progress is not None:
            progress(row)
    return rows


def format_baseline(rows):
    """The baseline table as text.

    Parameters
    ----------
    rows : list of BaselineRow
        The rows of :func:`run_baseline`; an empty list gives the header alone.
    """
    head = (
        f"{'poses':>5} {'K':>3} {'status':>8} {'Lagrange s':>11} {'solutions':>9} {'real':>5} "
        f"{'log w (Lagrange)':>16} {'algebraic s':>11} {'log w (alg.)':>12}"
    )
    lines = [head]
    for r in rows:
        lw = "-" if r.lagrange_log_w is None else f"{r.lagrange_log_w:.4f}"
        nc = "-" if r.n_candidates is None else str(r.n_candidates)
        nr = "-" if r.n_real is None else str(r.n_real)
        lines.append(
            f"{r.poses:>5} {r.cases:>3} {r.status:>8} {r.lagrange_seconds:>11.2f} {nc:>9} "
            f"{nr:>5} {lw:>16} {r.algebraic_seconds:>11.5f} {r.algebraic_log_w:>12.4f}"
        )
    return "\n".join(lines)


def read_baseline(path):
    """Read a stored baseline run (the JSON written by ``--baseline --output``).

    Parameters
    ----------
    path : str or path-like
        A JSON file written by ``verify-derivations --baseline --output``.

    Returns
    -------
    dict
        With ``command``, ``method``, ``timeout_seconds`` and ``rows`` (a list of dicts with the
        fields of :class:`BaselineRow`).

    Raises
    ------
    ValueError
        If the file does not hold a baseline run.
    """
    with open(path, encoding="utf-8") as fh:
        doc = json.load(fh)
    if not isinstance(doc, dict) or "rows" not in doc or "command" not in doc:
        raise ValueError(f"{path} does not hold a baseline run (keys 'command' and 'rows')")
    return doc
