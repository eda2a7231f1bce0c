r"""Lagrange multipliers in SymPy: eqs. (10)-(11), and Ref. [4]'s method as a baseline.

The single case (the unit ``a`` maximizing ``B a`` is ``B / |B|``, :func:`lagrange_single_case`)
and Ref. [4]'s symbolic objective ``prod_g (B_g a / d_g)^2`` on the unit sphere, its Lagrange
conditions and their exact solution by a Groebner basis, in a worker process with a time limit
(:func:`lagrange_backup_axis`).
"""

from __future__ import annotations

import multiprocessing
import time
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures import TimeoutError as FutureTimeoutError
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass

import numpy as np
import sympy as sp

from ..checks import TOL, choose_axis
from ..combination import check_cases
from ..failure import log_weight
from ._screws import _column3, vector_symbols

__all__ = [
    "lagrange_single_case",
    "rational_cases",
    "lagrange_objective",
    "lagrange_conditions",
    "solve_lagrange_conditions",
    "LagrangeResult",
    "lagrange_backup_axis",
]

# ------------------------------------------------------------------------------------------
# Eqs. (10)-(11): the maximizer of B a over unit a
# ------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SingleCaseLagrange:
    """The Lagrange solution of eqs. (10)-(11): see :func:`lagrange_single_case`.

    Attributes
    ----------
    B : sympy.Matrix, shape (1, 3)
    a : sympy.Matrix, shape (3, 1)
    lam : sympy.Symbol
    conditions : list of sympy.Expr
        ``B^T - lambda a = 0`` and ``a . a - 1 = 0``.
    solutions : list of dict
        Every solution of the conditions.
    maximizer : sympy.Matrix, shape (3, 1)
        The solution with the larger value of ``B a``: ``B^T / |B|``.
    maximum : sympy.Expr
        ``B a`` there: ``|B|``.
    """

    B: sp.Matrix
    a: sp.Matrix
    lam: sp.Symbol
    conditions: list
    solutions: list
    maximizer: sp.Matrix
    maximum: sp.Expr

    @property
    def proved(self):
        """True when the maximizer is ``B^T / |B|`` and the maximum ``|B|``, identically."""
        norm = sp.sqrt(sum(x**2 for x in self.B))
        return (
            len(self.solutions) == 2
            and (self.maximizer - self.B.T / norm).applyfunc(sp.simplify).is_zero_matrix is True
            and sp.simplify(self.maximum - norm) == 0
        )


def lagrange_single_case():
    r"""Derive eqs. (10)-(11): the unit ``a`` maximizing ``B a`` is ``a = B / |B|``.

    With the Lagrangian ``L = B a - (lambda / 2)(a . a - 1)``, the conditions are
    ``B^T = lambda a`` and ``a . a = 1``: two solutions ``a = +-B^T/|B|`` with
    ``lambda = +-|B|``; ``B a = lambda`` there, so the maximum is ``|B|`` (eq. 10) at
    ``a = B/|B|`` (eq. 11).

    Returns
    -------
    SingleCaseLagrange

    Examples
    --------
    >>> r = lagrange_single_case()
    >>> r.proved, r.maximum
    (True, sqrt(B_x**2 + B_y**2 + B_z**2))
    """
    B = vector_symbols("B").T
    a = vector_symbols("a")
    lam = sp.Symbol("lambda", real=True)
    L = (B * a)[0] - lam / 2 * ((a.T * a)[0] - 1)
    conditions = [sp.diff(L, v) for v in a] + [sp.diff(L, lam)]
    solutions = sp.solve(conditions, [*a, lam], dict=True)
    values = [sp.simplify((B * a.subs(sol))[0]) for sol in solutions]
    # B a = lambda at a solution; lambda = +-|B|, so the maximizer has lambda > 0
    best = next(k for k, sol in enumerate(solutions) if sol[lam].is_nonnegative)
    maximizer = a.subs(solutions[best]).applyfunc(sp.simplify)
    return SingleCaseLagrange(B, a, lam, conditions, solutions, maximizer, values[best])


# ------------------------------------------------------------------------------------------
# Ref. [4]: the symbolic objective and its Lagrange conditions, as a baseline
# ------------------------------------------------------------------------------------------


def rational_cases(B, d, digits=6):
    """The failure cases ``(B, d)`` as exact rationals, rounded to ``digits`` decimals.

    An exact Groebner basis needs exact coefficients; the binary expansion of a float has up
    to 53-bit numerators, which makes the basis far slower, so the inputs are rounded first
    (to ``digits`` decimal places of the entries, which are of order 0.1-1 here).

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases.
    d : array_like, shape (K,)
        Their positive ``d_g``.
    digits : int, optional
        Decimal places kept.

    Returns
    -------
    B_q : list of list of sympy.Rational, K x 3
    d_q : list of sympy.Rational, K

    Examples
    --------
    >>> rational_cases([[0, -0.428, 0]], [0.331], digits=3)
    ([[0, -107/250, 0]], [331/1000])
    """
    B, d = check_cases(B, d)
    if isinstance(digits, bool) or not isinstance(digits, int) or not 1 <= digits <= 15:
        raise ValueError(f"digits must be an integer 1..15, got {digits!r}")

    def q(x):
        return sp.Rational(f"{round(float(x), digits):.{digits}f}")

    d_q = [q(x) for x in d]
    if any(x == 0 for x in d_q):
        raise ValueError(f"d rounds to zero at {digits} digits; use more digits")
    return [[q(x) for x in row] for row in B], d_q


def lagrange_objective(B, d, digits=6):
    r"""Ref. [4]'s symbolic objective: the product of the squared ratios of eq. (12).

    .. math::

        F(\mathbf{a}) = \prod_{g=1}^{K}\left(\frac{B_g\,\mathbf{a}}{d_g}\right)^{2},
        \qquad \mathbf{a}\cdot\mathbf{a} = 1

    For a unit ``a`` this is ``w(a)^2``, the square of the weight of eqs. (16), (20); the square
    replaces the absolute value so that ``F`` is a polynomial.

    Parameters
    ----------
    B : array_like, shape (K, 3)
    d : array_like, shape (K,)
    digits : int, optional
        Rounding of the inputs to exact rationals (:func:`rational_cases`).

    Returns
    -------
    F : sympy.Expr
        A homogeneous polynomial of degree ``2K`` in ``a_x, a_y, a_z``.
    a : sympy.Matrix, shape (3, 1)

    Examples
    --------
    >>> F, a = lagrange_objective([[0, 2, 0]], [1])
    >>> F
    4*a_y**2
    """
    B_q, d_q = rational_cases(B, d, digits)
    a = vector_symbols("a")
    F = sp.Mul(
        *[
            (sum(b * x for b, x in zip(row, a, strict=True)) / dg) ** 2
            for row, dg in zip(B_q, d_q, strict=True)
        ]
    )
    return sp.expand(F), a


def lagrange_conditions(F, a):
    r"""The Lagrange conditions of ``max F(a)`` subject to ``a . a = 1``, without ``F = 0``.

    .. math::

        \nabla F - 2\lambda\,\mathbf{a} = 0,\qquad \mathbf{a}\cdot\mathbf{a} - 1 = 0,
        \qquad \lambda t - 1 = 0

    ``F`` is homogeneous of degree ``2K``, so ``a . grad F = 2K F`` and ``lambda = K F`` at a
    solution: the conditions with ``lambda = 0`` are the whole great circles ``B_g a = 0``
    where ``F`` vanishes (for ``K >= 2``), a positive-dimensional set that no finite list of
    solutions can hold. The extra unknown ``t`` with ``lambda t = 1`` removes them (the
    Rabinowitsch trick) and leaves finitely many stationary points with ``F != 0``.

    Parameters
    ----------
    F : sympy.Expr
        The objective, a polynomial in the components of ``a``.
    a : sympy.Matrix, shape (3, 1)
        The unknown unit axis (real symbols).

    Returns
    -------
    equations : list of sympy.Expr
    unknowns : tuple of sympy.Symbol
        ``(a_x, a_y, a_z, lambda, t)``.
    """
    if not isinstance(F, sp.Expr):
        raise ValueError(f"F must be a SymPy expression, got {type(F).__name__}")
    a = _column3(a, "a")
    lam, t = sp.symbols("lambda t", real=True)
    eqs = [sp.expand(sp.diff(F, v) - 2 * lam * v) for v in a]
    eqs += [sum(v**2 for v in a) - 1, lam * t - 1]
    return eqs, (*a, lam, t)


def solve_lagrange_conditions(equations, unknowns):
    r"""Solve the Lagrange conditions exactly: SymPy's :func:`~sympy.solve_poly_system`.

    ``solve_poly_system`` computes a lexicographic Groebner basis of the (rational) polynomial
    system and solves its triangular form, so every stationary point is found, not only the
    one a Newton start happens to reach: that is the promise of the symbolic approach. (Many
    ``nsolve`` starts would be faster but would be a numeric search, not Ref. [4]'s symbolic
    method.)

    Parameters
    ----------
    equations : list of sympy.Expr
        The polynomial conditions of :func:`lagrange_conditions` (each ``= 0``).
    unknowns : list of sympy.Symbol
        The unknowns to solve for (the axis components, ``lambda`` and ``t``).

    Returns
    -------
    list of tuple
        Every solution, exact (radicals or ``CRootOf``), complex ones included.

    Raises
    ------
    NotImplementedError
        When SymPy cannot solve the system (passed on from SymPy).
    """
    sols = sp.solve_poly_system(equations, *unknowns)
    return [] if sols is None else list(sols)


@dataclass(frozen=True)
class LagrangeResult:
    """Outcome of :func:`lagrange_backup_axis`.

    Attributes
    ----------
    axis : numpy.ndarray, shape (3,), or None
        The unit maximizer of ``F`` (first non-negligible component positive); ``None`` unless
        ``status == "ok"``.
    status : str
        ``"ok"``, ``"timeout"`` or ``"failed"``.
    seconds : float
        Wall time of the symbolic work (objective, conditions, solution), measured in the
        worker process; the timeout itself when it ran out.
    n_candidates : int or None
        Number of solutions of the Lagrange conditions (complex ones included).
    n_real : int or None
        Number of real unit stationary points among them.
    log_w : float or None
        ``log w(axis) = sum_g log(|B_g axis| / d_g)`` on the original (unrounded) cases, by
        :func:`ftjam.failure.log_weight` (its zero rule applied).
    message : str
        Why it failed, when it did.
    alternatives : tuple of numpy.ndarray
        The stationary points tied with ``axis`` by the tie rule of :mod:`ftjam.checks`
        (``axis`` first; mirror twins of a symmetric manipulator), empty unless ``"ok"``.
    """

    axis: np.ndarray | None
    status: str
    seconds: float
    n_candidates: int | None = None
    n_real: int | None = None
    log_w: float | None = None
    message: str = ""
    alternatives: tuple = ()

    def __iter__(self):
        """Unpack as ``(axis, status, seconds)``."""
        return iter((self.axis, self.status, self.seconds))


def _worker_ready():
    """Run first in the worker process: returns once the worker has imported this module."""
    return True


def _lagrange_worker(B, d, digits):
    """Run in the worker process: solve and return ``(status, payload)``."""
    try:
        t0 = time.perf_counter()
        F, a = lagrange_objective(B, d, digits)
        eqs, unknowns = lagrange_conditions(F, a)
        sols = solve_lagrange_conditions(eqs, unknowns)
        seconds = time.perf_counter() - t0
        points = []
        for sol in sols:
            vals = [complex(sp.N(v, 30)) for v in sol[:3]]
            if max(abs(v.imag) for v in vals) <= TOL:
                points.append([v.real for v in vals])
        return "ok", {"seconds": seconds, "n_candidates": len(sols), "points": points}
    except NotImplementedError as exc:  # SymPy's "only zero-dimensional systems supported"
        return "failed", {"message": f"SymPy could not solve the system: {exc}"}
    except Exception as exc:  # noqa: BLE001 - report any SymPy failure as a failed solve
        return "failed", {"message": f"{type(exc).__name__}: {exc}"}


def _stop_workers(pool):
    """Kill the pool's worker process: a running SymPy call cannot be cancelled otherwise."""
    kill = getattr(pool, "kill_workers", None)  # Python >= 3.14
    if kill is not None:
        kill()
        return
    for proc in list((pool._processes or {}).values()):  # no public way before Python 3.14
        if proc.is_alive():
            proc.kill()


def lagrange_backup_axis(B, d, timeout=60.0, digits=6):
    r"""Ref. [4]'s Lagrange-multiplier backup axis for the failure cases ``(B, d)``.

    Builds :func:`lagrange_objective` ``F(a) = prod_g (B_g a / d_g)^2``, forms
    :func:`lagrange_conditions` and solves them exactly (:func:`solve_lagrange_conditions`) in a
    separate process that is killed after ``timeout`` seconds, so that a SymPy call that does
    not finish cannot hang the caller (``status == "timeout"``; ``"failed"`` when SymPy gives
    up or the worker cannot start). Of the real stationary points the one with the largest
    ``F`` is the maximizer: since every stationary point of ``F`` on the sphere with ``F != 0``
    is found, it is the global maximum of ``w(a) = sqrt(F)`` (of the rounded cases).

    The worker is a fresh interpreter (the ``spawn`` start method), which imports the caller's
    main module: a script that calls this function needs the ``if __name__ == "__main__":``
    guard.

    Parameters
    ----------
    B : array_like, shape (K, 3)
    d : array_like, shape (K,)
        The same failure cases as :func:`ftjam.combine`.
    timeout : float, optional
        Seconds before the worker is killed.
    digits : int, optional
        Rounding of the inputs to exact rationals (:func:`rational_cases`).

    Returns
    -------
    LagrangeResult
        Unpacks as ``(axis or None, status, seconds)``.

    Raises
    ------
    ValueError
        On malformed cases (:func:`ftjam.combination.check_cases`) or a non-positive timeout.

    Examples
    --------
    >>> axis, status, seconds = lagrange_backup_axis([[0, 1, 0]], [1.0], timeout=60)
    >>> status, np.round(axis, 6) + 0.0
    ('ok', array([0., 1., 0.]))
    """
    B, d = check_cases(B, d)
    if not np.isfinite(timeout) or timeout <= 0:
        raise ValueError(f"timeout must be a positive number of seconds, got {timeout!r}")
    rational_cases(B, d, digits)  # validate digits before starting a process
    pool = ProcessPoolExecutor(max_workers=1, mp_context=_WORKER_CONTEXT)
    t0 = time.perf_counter()
    done = False
    try:
        try:
            pool.submit(_worker_ready).result(timeout=_START_ALLOWANCE)  # the worker is running
        except (FutureTimeoutError, BrokenProcessPool):
            status, payload = "failed", {"message": "the worker process did not start"}
        else:
            t0 = time.perf_counter()
            try:
                status, payload = pool.submit(_lagrange_worker, B, d, digits).result(timeout)
                done = True
            except FutureTimeoutError:
                status, payload = "timeout", {}
            except BrokenProcessPool:
                status, payload = "failed", {"message": "the worker process stopped unexpectedly"}
    finally:
        if not done:
            _stop_workers(pool)
        pool.shutdown(wait=True, cancel_futures=True)
    wall = time.perf_counter() - t0
    if status == "ok" and payload["seconds"] > timeout:
        status, payload = "timeout", {}
    if status == "timeout":
        return LagrangeResult(None, "timeout", float(timeout), message=f"no answer in {timeout} s")
    if status == "failed":
        return LagrangeResult(None, "failed", wall, message=payload["message"])
    points = np.array(payload["points"], dtype=float).reshape(-1, 3)
    if points.size == 0:
        return LagrangeResult(
            None, "failed", payload["seconds"], payload["n_candidates"], 0,
            message="no real stationary point with F != 0",
        )  # fmt: skip
    log_w = log_weight(B, d, points)  # the one log w(s), with its zero rule
    alternatives = choose_axis(points, log_w)  # the tie rule: mirror twins are alternatives
    best = alternatives[0]
    best_log_w = float(log_weight(B, d, best))
    return LagrangeResult(
        axis=best,
        status="ok",
        seconds=float(payload["seconds"]),
        n_candidates=int(payload["n_candidates"]),
        n_real=int(points.shape[0]),
        log_w=best_log_w,
        alternatives=tuple(alternatives),
    )


#: Seconds allowed, beyond ``timeout``, for the worker process to start.
_START_ALLOWANCE = 30.0

#: How the worker process starts: ``spawn``, a fresh interpreter that imports the worker's
#: functions by their module path (nothing of the caller's state is copied; a script that calls
#: :func:`lagrange_backup_axis` needs the ``if __name__ == "__main__":`` guard, since the worker
#: imports the caller's main module).
_WORKER_CONTEXT = multiprocessing.get_context("spawn")
