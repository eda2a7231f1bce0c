"""Checks of two jams at once: the ratio of 2 x 2 determinants, symbolically and exactly.

The identity on a general branch and on the stacked rows of eq. (6)
(:func:`ftjam.symbolic.two_jam_branch_identity`, :func:`ftjam.symbolic.two_jam_stack_identity`),
and exact rational instances against :func:`ftjam.failure.jams_ratio_det` and
:func:`ftjam.failure.jams_ratio_branches`.
"""

from __future__ import annotations

import numpy as np
import sympy as sp

from .. import symbolic as sym
from ..checks import TOL
from ..failure import jams_ratio_branches, jams_ratio_det
from ._results import SEED, _numeric, _symbolic

# the checks are listed in ftjam.verify._suite.CHECKS and reached from there (none in the API)
__all__ = []

#: The layouts of the stack proof: two jams in one branch, and in two branches.
STACK_LAYOUTS = (
    (((0, 2), (0, 2), (0, 2)), ((0, 0), (0, 2))),
    (((0, 2), (0, 2), (0, 2)), ((0, 0), (1, 2))),
    (((1,), (0, 3, 5), (2, 4)), ((1, 3), (1, 5))),
    (((1,), (0, 3, 5), (2, 4)), ((0, 1), (2, 4))),
)


def check_two_jams():
    """Symbolic: two jams on a general 4x4 branch and on the stack of eq. (6)."""
    residuals, symbols, ok = [], set(), True
    for jammed in ((0, 1), (1, 3)):
        p = sym.two_jam_branch_identity(jammed, n=4)
        residuals += [p.reciprocity, p.identity]
        symbols |= set(p.J) | set(p.C_r)
        ok = ok and p.proved
    for active, jams in STACK_LAYOUTS:
        p = sym.two_jam_stack_identity(active, jams)
        product = sp.Mul(*p.factors.values())
        residuals += [p.inverse_residual, p.stack_residual, sp.Matrix([p.det_E * product - 1])]
        symbols |= p.stack_residual.free_symbols | {s for X in p.X.values() for s in X}
        ok = ok and p.proved
    return _symbolic(
        "two jams: branch and stack (symbolic)",
        "6, 12",
        residuals,
        sorted(symbols, key=str),
        "generic 4x4 branch: det(N^T C_r) det J = det J' det(N^T C_j); "
        f"{len(STACK_LAYOUTS)} stack layouts (one branch, two branches): det E = 1/prod det X_S",
        ok,
    )


def check_two_jams_numeric(n=12):
    """Numeric: exact rational two-jam ratios against ``jams_ratio_det`` and the identity.

    The error is relative, ``|f_float - f_exact| / max(1, f_exact)``; instances whose branch or
    ``J_a`` has a condition number above ``1e4`` are skipped (and counted).
    """
    errors, skipped, same_branch = [], 0, 0
    for seed in range(SEED, SEED + n):
        inst = sym.exact_two_jam_instance(seed, same_branch=seed % 2 == 0)
        Js, active, jams, cols = inst.as_float_arrays()
        exact = inst.ratio_det
        stack = np.vstack([np.linalg.inv(J)[a] for J, a in zip(Js, active, strict=True)])
        if max(np.linalg.cond(J) for J in Js) > 1e4 or np.linalg.cond(stack) > 1e4:
            skipped += 1
            continue
        same_branch += jams[0][0] == jams[1][0]
        exact = float(exact)
        scale = max(1.0, exact)
        errors.append(abs(jams_ratio_det(Js, active, jams, cols) - exact) / scale)
        errors.append(abs(jams_ratio_branches(Js, jams, cols, active=active) - exact) / scale)
    return _numeric(
        "two jams: exact vs jams_ratio_det, _branches",
        "12",
        errors,
        TOL,
        f"{n - skipped} of {n} seeded rational instances ({same_branch} with both jams in one "
        "branch; condition <= 1e4); relative error",
    )
