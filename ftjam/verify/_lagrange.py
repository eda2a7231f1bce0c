"""Checks of the Lagrange maximizers: eqs. (10)-(11), and Ref. [4]'s method on one pose.

The single case ``a = B / |B|`` symbolically and against a brute-force maximum and
:func:`ftjam.failure.optimal_backup_axis`; Ref. [4]'s axis on the cases of one pose against the
best of a near-uniform grid of the sphere.
"""

from __future__ import annotations

import math

import numpy as np
import sympy as sp

from .. import symbolic as sym
from ..checks import TOL, canonical_sign
from ..failure import backup_row, optimal_backup_axis
from ._cases import baseline_cases, baseline_poses
from ._results import SEED, CheckResult, _numeric, _symbolic

# the checks are listed in ftjam.verify._suite.CHECKS and reached from there (none in the API)
__all__ = []


# ------------------------------------------------------------------------------------------
# Eqs. (10)-(11)
# ------------------------------------------------------------------------------------------


def check_lagrange_single():
    """Symbolic: the Lagrange conditions of ``max B a, a . a = 1`` give ``a = B/|B|``."""
    r = sym.lagrange_single_case()
    norm = sp.sqrt(sum(x**2 for x in r.B))
    residual = (r.maximizer - r.B.T / norm).applyfunc(sp.simplify)
    return _symbolic(
        "Lagrange maximizer of B a is B/|B| (symbolic)",
        "10, 11",
        [residual, sp.Matrix([sp.simplify(r.maximum - norm)])],
        list(r.B),
        f"{len(r.solutions)} solutions a = +-B/|B|, lambda = +-|B|; maximum |B|",
        r.proved,
    )


def check_lagrange_single_numeric(n=200, grid=20_000):
    """Numeric: the Lagrange maximizer at random ``(N, p)``, against a brute-force maximum.

    For each of ``n`` seeded random unit wrenches ``N`` and points ``p``, with ``B`` of
    eq. (10), the symbolic maximizer ``a*`` and maximum ``m*`` (lambdified) must

    - satisfy the Lagrange conditions numerically: ``B = lambda a*`` with ``lambda = B . a*``
      and ``|a*| = 1``;
    - be the largest ``B . s`` over ``grid`` axes spread over the sphere (a Fibonacci lattice):
      no grid axis does better than ``m*``, and the best grid axis comes within the grid's
      spacing of it (``m* cos(h)``, ``h`` the largest angle between an axis and the grid);
    - equal :func:`~ftjam.failure.optimal_backup_axis`, the library's eq. (11).

    Parameters
    ----------
    n : int, optional
        Number of random failure cases.
    grid : int, optional
        Number of axes of the brute-force search.

    Returns
    -------
    CheckResult
    """
    r = sym.lagrange_single_case()
    f_axis = sp.lambdify(list(r.B), r.maximizer, modules="numpy")
    f_max = sp.lambdify(list(r.B), r.maximum, modules="numpy")
    rng = np.random.default_rng(SEED)
    S = _fibonacci_sphere(grid)
    # the largest angle between an axis and the lattice is about 2.5 / sqrt(grid) radians
    # (by sampling): 4 / sqrt(grid) bounds it with a margin
    cos_h = np.cos(4.0 / np.sqrt(grid))
    errors = []
    for _ in range(n):
        N = rng.normal(size=6)
        N /= np.linalg.norm(N)
        p = rng.uniform(-1, 1, 3)
        B = backup_row(N, p)
        a_star = np.ravel(f_axis(*B)).astype(float)
        m_star = float(f_max(*B))
        errors.append(np.abs(B - (B @ a_star) * a_star).max())  # grad(B.a) = lambda grad(a.a)
        errors.append(abs(a_star @ a_star - 1.0))
        errors.append(abs(m_star - float(B @ a_star)))
        best = float((S @ B).max())
        errors.append(max(0.0, best - m_star))  # nothing on the sphere beats the maximum
        errors.append(max(0.0, m_star * cos_h - best))  # and the grid reaches it
        # the library returns the line in its canonical sense; a* is the maximizer +B/|B|
        errors.append(np.abs(canonical_sign(a_star) - optimal_backup_axis(N, p)).max())
    return _numeric(
        "B/|B| vs optimal_backup_axis",  # the name the symbolic notebook prints
        "10, 11",
        errors,
        TOL,
        f"{n} seeded random unit wrenches N and points p; {grid} grid axes",
    )


# ------------------------------------------------------------------------------------------
# Ref. [4]: one pose, in the default run
# ------------------------------------------------------------------------------------------


def _fibonacci_sphere(n):
    k = np.arange(n) + 0.5
    z = 1 - 2 * k / n
    phi = np.pi * (1 + 5**0.5) * k
    r = np.sqrt(1 - z**2)
    return np.column_stack([r * np.cos(phi), r * np.sin(phi), z])


def check_lagrange_one_pose(timeout=120.0):
    """Ref. [4] on one pose: the Lagrange axis is the global maximum of ``w`` on the sphere.

    Compared with the best of 20000 near-uniform sphere points; the Lagrange solution uses the
    cases rounded to 6 decimals, which moves ``log w`` by less than ``1e-5``: that is the stated
    tolerance (``1e4 * TOL``).
    """
    B, d = baseline_cases(baseline_poses(1))
    res = sym.lagrange_backup_axis(B, d, timeout=timeout)
    if res.status != "ok":
        return CheckResult(
            "Lagrange axis of 2004b, one pose, is the maximum",
            "12, 16",
            math.inf,
            1e4 * TOL,
            False,
            f"status {res.status}: {res.message}",
        )
    grid = _fibonacci_sphere(20000)
    with np.errstate(divide="ignore"):
        grid_best = float(np.max(np.sum(np.log(np.abs(grid @ B.T) / d), axis=1)))
    err = max(0.0, grid_best - res.log_w)
    return CheckResult(
        "Lagrange axis of 2004b, one pose, is the maximum",
        "12, 16",
        err,
        1e4 * TOL,
        err <= 1e4 * TOL,
        f"{res.n_real} real stationary points; log w = {res.log_w:.6f} vs best of 20000 "
        f"sphere points {grid_best:.6f}",
    )
