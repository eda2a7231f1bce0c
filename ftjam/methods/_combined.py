r"""The four methods that run the combination of :mod:`ftjam.combination` on the cases.

``paper`` (eq. 18 literally), ``robust`` (the library's :func:`~ftjam.combination.combine`),
``weighted`` (the weighted sum in eq. 18) and ``best_single`` (the ``s_k`` of largest weight,
eq. 16), each on the pruned path of the combination whatever ``K``.
"""

from __future__ import annotations

import time

import numpy as np

from ..checks import TOL, check_cases, choose_axis, tied_with_best
from ..combination import combine, pruned_log_weights
from ..maxmin._objectives import _result
from ..study import CHUNK_COLUMNS

__all__ = ["paper_method", "robust_method", "weighted_method", "best_single_method"]


def _paper_steps(name, B, d, weighted):
    """The paper's steps on the pruned path (its realignment, no guarantee): ``paper_s_opt``.

    The body of :func:`paper_method` (the sum of eq. 18) and :func:`weighted_method` (its
    weighted sum).
    """
    t0 = time.perf_counter()
    B, d = check_cases(B, d)
    r = combine(
        B, d, weighted=weighted, guarantee=False, chunk_entries=CHUNK_COLUMNS * B.shape[0],
        method="pruned",
    )  # fmt: skip
    details = {"degenerate": r.degenerate, "kept": r.pruning["kept"]}
    return _result(name, B, d, r.paper_s_opt, t0, details=details)


def paper_method(B, d):
    """The paper's ``s_opt`` of eq. (18), literally
    (:attr:`ftjam.combination.CombineResult.paper_s_opt`).

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10), one per case.
    d : array_like, shape (K,)
        The positive ``d_g = |N^T c_j|`` of the cases (the denominators of eq. 12).

    Examples
    --------
    >>> r = paper_method([[0, -0.428, 0], [0.409, 0, -0.098]], [0.331, 0.2443])
    >>> r.name, np.round(r.axis, 3)
    ('paper', array([ 0.688, -0.707, -0.165]))
    """
    return _paper_steps("paper", B, d, weighted=False)


def robust_method(B, d):
    """The library's combination: eqs. (13)-(18) with the robust realignment and the guarantee.

    :func:`ftjam.combination.combine`'s ``s_opt``: the paper's axis unless its realignment is
    fragile, and never an axis that restores fewer cases than some other axis could (the
    module notes of :mod:`ftjam.combination`).

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10), one per case.
    d : array_like, shape (K,)
        The positive ``d_g = |N^T c_j|`` of the cases (the denominators of eq. 12).
    """
    t0 = time.perf_counter()
    B, d = check_cases(B, d)
    r = combine(B, d, chunk_entries=CHUNK_COLUMNS * B.shape[0], method="pruned")
    details = {
        "degenerate": r.degenerate,
        "fragile": r.fragile,
        "fallback": r.fallback,
        "kept": r.pruning["kept"],
    }
    return _result("robust", B, d, r.s_opt, t0, details=details, alternatives=r.alternatives)


def weighted_method(B, d):
    """The weighted-sum variant of eq. (18): ``sum_k w_k s_k`` (``combine(weighted=True)``).

    The paper's steps otherwise (its realignment, no guarantee): a variant of eq. (18), not of
    the library's combination.

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10), one per case.
    d : array_like, shape (K,)
        The positive ``d_g = |N^T c_j|`` of the cases (the denominators of eq. 12).
    """
    return _paper_steps("weighted", B, d, weighted=True)


def best_single_method(B, d):
    """The single-case optimum ``s_k`` (eq. 13) with the largest weight ``w_k`` (eq. 16).

    Weights tied with the largest (the tie rule of :mod:`ftjam.checks`) are alternatives; the
    axis returned is chosen among them by :func:`~ftjam.checks.choose_axis`, and
    ``details["k"]`` is the lowest index of a case with that axis. The weights come from
    :func:`ftjam.combination.pruned_log_weights`: every weight tied with the largest is exact
    and the same as on the full path (the others lie more than ``PRUNE_MARGIN`` below it);
    ``details["kept"]`` counts the candidates evaluated exactly.

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10), one per case.
    d : array_like, shape (K,)
        The positive ``d_g = |N^T c_j|`` of the cases (the denominators of eq. 12).
    """
    t0 = time.perf_counter()
    B, d = check_cases(B, d)
    lw, _, stats = pruned_log_weights(B, d, chunk_entries=CHUNK_COLUMNS * B.shape[0])
    S = B / np.linalg.norm(B, axis=1, keepdims=True)
    alts = choose_axis(S, lw)
    tied = np.flatnonzero(tied_with_best(lw))
    k = int(tied[np.argmax(np.abs(S[tied] @ alts[0]) >= 1.0 - TOL)])
    details = {"k": k, "kept": stats["kept"]}
    return _result("best_single", B, d, alts[0], t0, details=details, alternatives=tuple(alts))
