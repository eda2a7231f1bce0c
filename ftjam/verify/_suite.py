"""The checks of ``verify-derivations`` in order, their run and their table."""

from __future__ import annotations

import math

from ._chain import (
    check_branch_jacobian_numeric,
    check_branch_jacobian_symbolic,
    check_column_identity,
    check_column_numeric,
    check_forward_kinematics,
    check_poe_jacobian_numeric,
)
from ._jams import check_two_jams, check_two_jams_numeric
from ._lagrange import check_lagrange_one_pose, check_lagrange_single, check_lagrange_single_numeric
from ._ratio import (
    check_cramer,
    check_exact_instances,
    check_planar_identity,
    check_planar_numeric,
    check_ratio_numeric,
    check_stacked_rows,
)
from ._results import CheckResult

__all__ = [
    "CHECKS",
    "run_checks",
    "format_table",
]


#: The checks of the default run, in order.
CHECKS = (
    check_column_identity,
    check_column_numeric,
    check_branch_jacobian_symbolic,
    check_forward_kinematics,
    check_branch_jacobian_numeric,
    check_cramer,
    check_stacked_rows,
    check_exact_instances,
    check_ratio_numeric,
    check_two_jams,
    check_two_jams_numeric,
    check_lagrange_single,
    check_lagrange_single_numeric,
    check_lagrange_one_pose,
    check_planar_identity,
    check_planar_numeric,
)


#: Checks over the catalogue of descriptions, run by ``verify-derivations`` after
#: :data:`CHECKS` (kept apart so that :func:`run_checks` keeps its default list).
CATALOGUE_CHECKS = (check_poe_jacobian_numeric,)


def run_checks(checks=None):
    """Run the checks (default :data:`CHECKS`); return their :class:`CheckResult` list.

    A check that raises counts as failed, with the exception in its ``detail``.

    Parameters
    ----------
    checks : sequence of callable, optional
        Functions without arguments returning a :class:`CheckResult` (:data:`CHECKS` by
        default).
    """
    out = []
    for check in CHECKS if checks is None else checks:
        try:
            out.append(check())
        except Exception as exc:  # noqa: BLE001 - a crashing check is a failed check
            name = getattr(check, "__name__", str(check))
            out.append(CheckResult(name, "?", math.inf, 0.0, False, f"{type(exc).__name__}: {exc}"))
    return out


def format_table(results):
    """One line per check: name, equation, max abs error, tolerance, pass/fail.

    Parameters
    ----------
    results : list of CheckResult
        The results of :func:`run_checks`.
    """
    lines = [f"{'check':<50} {'eq.':<7} {'max abs error':>13} {'tolerance':>9}  result"]
    for r in results:
        lines.append(
            f"{r.name:<50} {r.equation:<7} {r.max_abs_error:13.2e} {r.tolerance:9.0e}  "
            f"{'pass' if r.passed else 'FAIL'}"
        )
    n_fail = sum(not r.passed for r in results)
    lines.append(f"{len(results) - n_fail} of {len(results)} checks passed")
    return "\n".join(lines)
