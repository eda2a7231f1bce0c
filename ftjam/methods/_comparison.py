r"""Every method on the same cases: :func:`compare_methods`, and ref. [4]'s Lagrange approach.

The searches of :mod:`ftjam.maxmin` are seeded with the axes of the other methods
(``ftjam.methods._combined``, :func:`lagrange_method`); the results come as a
:class:`Comparison`, in the order of :data:`METHODS`.
"""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from ..checks import check_cases, choose_axis
from ..maxmin import (
    MethodResult,
    global_max_method,
    log_weight_of,
    max_min_method,
    refine_worst_ratio,
    worst_ratio_of,
)
from ..maxmin._objectives import _unit
from ..maxmin._search import _tie_margin
from ._combined import best_single_method, paper_method, robust_method, weighted_method

__all__ = ["METHODS", "lagrange_method", "Comparison", "compare_methods"]

#: The methods of :func:`compare_methods`, in the order of the comparison table.
METHODS = ("paper", "robust", "weighted", "best_single", "global_max", "max_min", "lagrange")


def lagrange_method(B, d, timeout=30.0):
    """Ref. [4]'s Lagrange-multiplier approach, where it finishes within ``timeout`` seconds.

    Calls :func:`ftjam.symbolic.lagrange_backup_axis` (exact solution of the Lagrange
    conditions of ``prod_g (B_g a / d_g)^2`` on the unit sphere, in a worker process).
    ``seconds`` is the time of the symbolic work measured by the worker.

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10), one per case.
    d : array_like, shape (K,)
        The positive ``d_g = |N^T c_j|`` of the cases (the denominators of eq. 12).
    timeout : float or None, optional
        Seconds allowed to the symbolic solution (``None``: no limit).

    Returns
    -------
    result : MethodResult or None
        ``None`` when the symbolic solution did not finish (or failed).
    status : str
        ``"ok"``, ``"timeout"`` or ``"failed"`` (the reason, when it did not finish).
    """
    B, d = check_cases(B, d)
    from ..symbolic import lagrange_backup_axis

    out = lagrange_backup_axis(B, d, timeout=timeout)
    if out.status != "ok" or out.axis is None:
        return None, out.status
    s = _unit(out.axis, "axis")
    res = MethodResult(
        name="lagrange",
        axis=s,
        log_w=log_weight_of(B, d, s),
        min_f=worst_ratio_of(B, d, s),
        seconds=float(out.seconds),
        details={"n_candidates": out.n_candidates, "n_real": out.n_real},
        alternatives=tuple(out.alternatives),
    )
    return res, "ok"


class Comparison(dict):
    """The results of :func:`compare_methods` by method name, and why any are missing.

    Parameters
    ----------
    *args, **kw
        As for :class:`dict`: method name to :class:`MethodResult`.
    skipped : dict of str to str, optional
        Method name to the reason it has no result.

    Attributes
    ----------
    skipped : dict of str to str
        Method name to the reason it has no result (``"timeout"``, ``"failed"``,
        ``"not attempted"``).
    """

    def __init__(self, *args, skipped=None, **kw):
        super().__init__(*args, **kw)
        self.skipped = dict(skipped or {})


def compare_methods(B, d, methods=METHODS, lagrange_timeout=30.0, **search):
    """Every method on the same cases; the searches are seeded with the others' axes.

    Parameters
    ----------
    B : array_like, shape (K, 3)
    d : array_like, shape (K,)
    methods : sequence of str, optional
        Names from :data:`METHODS`.
    lagrange_timeout : float or None, optional
        Time limit of the Lagrange approach; ``None`` skips it.
    **search
        Passed to :func:`global_max_method` and :func:`max_min_method` (``level``,
        ``max_entries``, ...).

    Returns
    -------
    Comparison
        A dict of :class:`MethodResult` by name, in the order of ``methods``; a method without
        a result (``lagrange`` when it does not finish) is named in ``skipped``.

    Examples
    --------
    >>> res = compare_methods([[0, -0.428, 0], [0.409, 0, -0.098]], [0.331, 0.2443],
    ...                       lagrange_timeout=None)
    >>> all(res["global_max"].log_w >= r.log_w for r in res.values()), res.skipped
    (True, {'lagrange': 'not attempted'})
    """
    methods = list(methods)
    unknown = [m for m in methods if m not in METHODS]
    if unknown:
        raise ValueError(f"unknown method(s) {unknown}; choose from {list(METHODS)}")
    B, d = check_cases(B, d)
    out = {}
    simple = {
        "paper": paper_method,
        "robust": robust_method,
        "weighted": weighted_method,
        "best_single": best_single_method,
    }
    for name in methods:
        if name in simple:
            out[name] = simple[name](B, d)
    skipped = {}
    if "lagrange" in methods:
        if lagrange_timeout is None:
            skipped["lagrange"] = "not attempted"
        else:
            r, status = lagrange_method(B, d, lagrange_timeout)
            if r is None:
                skipped["lagrange"] = status
            else:
                out["lagrange"] = r
    seeds = [r.axis for r in out.values()]
    if "max_min" in methods:
        out["max_min"] = max_min_method(B, d, seeds=seeds, **search)
        seeds.append(out["max_min"].axis)
    if "global_max" in methods:
        out["global_max"] = global_max_method(B, d, seeds=seeds, **search)
    if "max_min" in out and "global_max" in out:
        # the global maximum's axis is one more start for the max-min refinement
        t0 = time.perf_counter()
        s, v = refine_worst_ratio(B, d, out["global_max"].axis)
        mm = out["max_min"]
        if v >= mm.min_f - _tie_margin(mm.min_f):
            axes = np.array([*mm.alternatives, s])
            values = [worst_ratio_of(B, d, a) for a in axes]
            alts = choose_axis(axes, values)
            out["max_min"] = replace(
                mm,
                axis=alts[0],
                log_w=log_weight_of(B, d, alts[0]),
                min_f=worst_ratio_of(B, d, alts[0]),
                seconds=mm.seconds + time.perf_counter() - t0,
                alternatives=tuple(alts),
            )
    return Comparison({name: out[name] for name in methods if name in out}, skipped=skipped)
