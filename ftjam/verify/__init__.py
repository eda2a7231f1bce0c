r"""``python -m ftjam verify-derivations``: every SymPy derivation checked against the numeric code.

Each check returns a :class:`CheckResult` (name, equation, largest absolute error, tolerance,
passed). Two kinds of check:

* **symbolic** checks prove an identity: the residual is simplified or reduced to a normal form
  and must be exactly zero; their error is 0 when proved, otherwise the largest value of the
  residual at a seeded random point.
* **numeric** checks substitute or ``lambdify`` a symbolic result and compare it with the
  numeric library (:mod:`ftjam.screws`, :mod:`ftjam.failure`, :mod:`ftjam.model`) at seeded
  random inputs. The tolerance is :data:`ftjam.checks.TOL` (absolute, for quantities of order 1
  computed in double precision, where rounding leaves about ``1e-15``), except where a check
  states another and why.

``--baseline`` runs Ref. [4]'s Lagrange approach (:func:`ftjam.symbolic.lagrange_backup_axis`)
on the failure cases of ``1, 2, ..., N`` poses of the example manipulator next to the paper's
algebraic method (:func:`ftjam.combine`) and prints the table of times and results.
"""

from __future__ import annotations

# The names of ``__all__``, and (marked F401) the constants and each check, importable from here
# as before: the notebooks call checks one by one; the command runs CHECKS and CATALOGUE_CHECKS.
from ._baseline import BaselineRow, format_baseline, read_baseline, run_baseline
from ._cases import baseline_cases, baseline_poses
from ._chain import (
    check_branch_jacobian_numeric,  # noqa: F401
    check_branch_jacobian_symbolic,  # noqa: F401
    check_column_identity,  # noqa: F401
    check_column_numeric,  # noqa: F401
    check_forward_kinematics,  # noqa: F401
    check_poe_jacobian_numeric,  # noqa: F401
)
from ._jams import (
    check_two_jams,  # noqa: F401
    check_two_jams_numeric,  # noqa: F401
)
from ._lagrange import (
    check_lagrange_one_pose,  # noqa: F401
    check_lagrange_single,  # noqa: F401
    check_lagrange_single_numeric,  # noqa: F401
)
from ._ratio import (
    check_cramer,  # noqa: F401
    check_exact_instances,  # noqa: F401
    check_planar_identity,  # noqa: F401
    check_planar_numeric,  # noqa: F401
    check_ratio_numeric,  # noqa: F401
    check_stacked_rows,  # noqa: F401
)
from ._results import SEED, CheckResult  # noqa: F401
from ._suite import CATALOGUE_CHECKS, CHECKS, format_table, run_checks  # noqa: F401

# Bound here, with its comment, so that the book (``automodule:: ftjam.verify``) documents it;
# the command reads it from here at run time (a caller may replace it).

__all__ = [
    "CheckResult",
    "CHECKS",
    "run_checks",
    "format_table",
    "baseline_poses",
    "baseline_cases",
    "BaselineRow",
    "run_baseline",
    "format_baseline",
    "read_baseline",
]
