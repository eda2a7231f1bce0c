"""A check's result, and how a numeric or a symbolic check reaches its verdict.

:class:`CheckResult` (name, equation, largest absolute error, tolerance, passed), with the two
verdicts of :mod:`ftjam.verify`: a numeric check passes when its largest error is within its
tolerance, a symbolic one when its residuals vanish exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import sympy as sp

__all__ = [
    "CheckResult",
]


#: Seed of every random input of the checks.
SEED = 20240


@dataclass(frozen=True)
class CheckResult:
    """The outcome of one check.

    Attributes
    ----------
    name : str
    equation : str
        The paper's equation number(s), e.g. ``"5, 8"``.
    max_abs_error : float
        Largest absolute error (0 for a proved symbolic identity).
    tolerance : float
        The stated tolerance (0 for symbolic checks: the residual must vanish exactly).
    passed : bool
    detail : str
        What was compared, and on how many inputs.
    """

    name: str
    equation: str
    max_abs_error: float
    tolerance: float
    passed: bool
    detail: str = ""

    def to_json(self):
        """The object printed by ``--json``: keys ``name, equation, max_abs_error, passed``."""
        return {
            "name": self.name,
            "equation": self.equation,
            "max_abs_error": float(self.max_abs_error)
            if math.isfinite(self.max_abs_error)
            else None,
            "passed": bool(self.passed),
        }


def _numeric(name, equation, errors, tol, detail):
    err = float(np.max(errors)) if np.size(errors) else math.inf
    return CheckResult(name, equation, err, tol, bool(np.isfinite(err) and err <= tol), detail)


def _residual_size(residual, symbols, rng):
    """Zero for an exactly zero residual; else its largest value at a random point."""
    M = sp.Matrix(residual) if not isinstance(residual, sp.Expr) else sp.Matrix([residual])
    M = M.applyfunc(sp.expand)
    if M.is_zero_matrix:
        return 0.0
    values = {s: float(rng.uniform(-1, 1)) for s in symbols}
    return float(max(abs(complex(sp.N(x.subs(values)))) for x in M))


def _symbolic(name, equation, residuals, symbols, detail, proved=None):
    rng = np.random.default_rng(SEED)
    err = max((_residual_size(r, symbols, rng) for r in residuals), default=0.0)
    ok = err == 0.0 and (proved is None or bool(proved))
    return CheckResult(name, equation, err, 0.0, ok, detail)
