"""Checks of eq. (12), in space and in the plane (``m = 3``).

Cramer's rule on a general branch, the row operation on the stacked rows, exact rational
instances against :func:`ftjam.failure.fault_tolerance_ratio` and its determinant form, and the
planar identity with its distance form against :mod:`ftjam.planar`.
"""

from __future__ import annotations

import functools

import numpy as np
import sympy as sp

from .. import symbolic as sym
from ..checks import TOL
from ..failure import constraint_wrench, fault_tolerance_ratio, fault_tolerance_ratio_det
from ..jacobians import branch_jacobian
from ..planar import force_line_distance
from ..screws import planar_revolute_column
from ._results import SEED, CheckResult, _numeric, _symbolic

# the checks are listed in ftjam.verify._suite.CHECKS and reached from there (none in the API)
__all__ = []


# ------------------------------------------------------------------------------------------
# Eq. (12)
# ------------------------------------------------------------------------------------------


def check_cramer(j=0, n=6):
    """Symbolic: Cramer's rule on a general ``n x n`` branch (cofactors are the wrench)."""
    proof = sym.cramer_branch_identity(j=j, n=n)
    return _symbolic(
        "Cramer's rule on a general branch (symbolic)",
        "7, 12",
        [proof.reciprocity, proof.jammed, proof.restored],
        [*proof.J, *proof.c_r],
        f"generic {n}x{n} branch, jammed column j = {j}: N^T c_k = 0 (k != j), "
        "N^T c_j = det J, det J' = N^T c_r",
        proof.proved,
    )


def check_stacked_rows():
    """Symbolic: the row operation on the stack of eq. (6), for the example and other layouts."""
    layouts = [
        (((0, 2), (0, 2), (0, 2)), 0, 0),
        (((0, 2), (0, 2), (0, 2)), 0, 2),
        (((0, 2), (0, 2), (0, 2)), 2, 2),
        (((1,), (0, 3, 5), (2, 4)), 1, 3),
    ]
    residuals, ok, syms = [], True, []
    for active, i, j in layouts:
        p = sym.stacked_rows_identity(active, i, j)
        residuals += [p.inverse_residual, p.stack_residual, sp.Matrix([p.det_E - 1 / p.x[j]])]
        syms += list(p.x) + list(p.stack_old.free_symbols)
        ok = ok and p.proved
    return _symbolic(
        "row operation on the stacked rows (symbolic)",
        "6, 12",
        residuals,
        sorted(set(syms), key=str),
        f"{len(layouts)} layouts: J' = J M, M M^-1 = I, stack' = E stack, det E = 1/x_j",
        ok,
    )


def check_exact_instances(n=20):
    """Exact: ``det J_a'/det J_a = N^T c_r / N^T c_j`` on random rational three-branch ``J_a``."""
    errors, equal = [], []
    for seed in range(SEED, SEED + n):
        inst = sym.exact_ratio_instance(seed)
        errors.append(abs(float(inst.ratio_det - inst.ratio_identity)))
        equal.append(inst.ratio_det == inst.ratio_identity)
    return CheckResult(
        "eq. (12) identity, exact, random rational J_a",
        "6, 12",
        float(max(errors)),
        0.0,
        all(equal),
        f"{n} seeded instances, 3 branches, random active sets (six joints), exact rationals",
    )


def check_ratio_numeric(n=20):
    """Numeric: the exact ratio against ``fault_tolerance_ratio_det`` and ``fault_tolerance_ratio``.

    The error is relative, ``|f_float - f_exact| / max(1, f_exact)``. Floating-point
    determinants of 6x6 matrices lose about ``cond * 1e-16``; instances whose branch or ``J_a``
    has a condition number above ``1e4`` are skipped (and counted), so that ``TOL`` bounds the
    error with a wide margin.
    """
    errors, skipped = [], 0
    for seed in range(SEED, SEED + n):
        inst = sym.exact_ratio_instance(seed)
        Js, active, i, j, c_r = inst.as_float_arrays()
        stack = np.vstack([np.linalg.inv(J)[list(a)] for J, a in zip(Js, active, strict=True)])
        if max(np.linalg.cond(J) for J in Js) > 1e4 or np.linalg.cond(stack) > 1e4:
            skipped += 1
            continue
        exact = abs(float(inst.ratio_det))
        scale = max(1.0, exact)
        errors.append(abs(fault_tolerance_ratio_det(Js, active, i, j, c_r) - exact) / scale)
        errors.append(abs(fault_tolerance_ratio(Js[i], j, c_r) - exact) / scale)
    return _numeric(
        "eq. (12) exact vs fault_tolerance_ratio(_det)",
        "12",
        errors,
        TOL,
        f"{n - skipped} of {n} seeded rational instances (condition <= 1e4); relative error",
    )


# ------------------------------------------------------------------------------------------
# The plane (m = 3): eq. (12) for 3x3 branches, and the ratio of distances
# ------------------------------------------------------------------------------------------


@functools.lru_cache(maxsize=1)
def _planar_proof():
    return sym.planar_identity(j=0, active=(0, 0, 0))


def check_planar_identity():
    """Symbolic: the planar identity of eq. (12), the moment form and the distance form."""
    proof = _planar_proof()
    return _symbolic(
        "planar identity and distance form (symbolic)",
        "7, 12",
        list(proof.residuals.values()),
        proof.symbols,
        "three 3x3 planar branches, joint 1 of branch 1 jammed: det J_a'/det J_a = "
        "N^T c_r / N^T c_j = moment about A_r / moment about A_j = dist ratio to the force line",
        proof.proved,
    )


def check_planar_numeric(n=20):
    """Numeric: the exact planar ratio against the library's determinants, identity and distances.

    Random rational joint centres, platform point and backup centre; the error is relative,
    ``|f_float - f_exact| / max(1, f_exact)``, over :func:`fault_tolerance_ratio_det`,
    :func:`fault_tolerance_ratio` and the ratio of :func:`ftjam.planar.force_line_distance`.
    Instances whose branch or ``J_a`` has a condition number above ``1e4`` are skipped.
    """
    proof = _planar_proof()
    rng = np.random.default_rng(SEED)
    errors, skipped = [], 0
    for _ in range(n):
        values = rng.integers(-8, 9, size=len(proof.symbols)) / 8
        P, A_r = values[:2], values[-2:]
        joints = values[2:-2].reshape(3, 3, 2)
        Js = [branch_jacobian([1, 1, 1], pts, P) for pts in joints]
        # the condition numbers come from singular values, before anything is inverted: an
        # exactly singular rational branch may round to a tiny pivot or to an exact zero
        if max(np.linalg.cond(J) for J in Js) > 1e4:
            skipped += 1
            continue
        stack = np.vstack([np.linalg.inv(J)[[0]] for J in Js])
        if np.linalg.cond(stack) > 1e4:
            skipped += 1
            continue
        exact = abs(float(proof.ratio_det_at(values)))
        scale = max(1.0, exact)
        c_r = planar_revolute_column(P - A_r)
        N = constraint_wrench(Js[0], 0)
        by_distance = force_line_distance(N, P, A_r) / force_line_distance(N, P, joints[0, 0])
        for f in (
            fault_tolerance_ratio_det(Js, [[0], [0], [0]], 0, 0, c_r),
            fault_tolerance_ratio(Js[0], 0, c_r),
            by_distance,
        ):
            errors.append(abs(f - exact) / scale)
    return _numeric(
        "planar ratio: exact vs det, identity, distances",
        "12",
        errors,
        TOL,
        f"{n - skipped} of {n} seeded rational planar instances (condition <= 1e4); relative",
    )
