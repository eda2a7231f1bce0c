"""Input validation and the package's one numerical tolerance.

Every public function of :mod:`ftjam` validates its arguments with the ``check_*`` helpers of
this module, so that bad input fails early with a :class:`ValueError` that names the argument
and the problem, never with a silent NaN or a bare NumPy error deep inside a computation.

All tolerance decisions (rank of a Jacobian, "zero" ratios, ties in the sense choice) use the
single named tolerance :data:`TOL`.

Senses and ties
---------------
Results must not depend on floating-point noise, which differs from one processor to another
(SIMD code paths, BLAS kernels). Two conventions, each written once here, make every decision
that noise could flip deterministic:

* **The sense rule** (:func:`canonical_sign`, :func:`canonical_axis`): an axis or a null-space
  vector is defined up to sign; the package returns the sense whose first non-negligible
  component is positive. Every axis a public function returns passes through it.
* **The tie rule** (:func:`tied_with_best`, :func:`choose_axis`): two scores are tied when they
  differ by at most ``TOL * max(1, |best|)``. Among tied axes the package picks the
  lexicographically largest in the canonical sense, comparing components within ``TOL``
  (:func:`lexicographic_first`); among tied named items (backup locations) it picks by name.
  A result that resolved a tie says so and lists the tied alternatives.
"""

from __future__ import annotations

from ._rules import (
    canonical_axis,
    canonical_sign,
    choose_axis,
    distinct_axes,
    lexicographic_first,
    rank_by_score,
    tied_with_best,
)
from ._tolerances import REALIGN_TOL, TOL
from ._validators import (
    TWIST_DIMS,
    check_array,
    check_axis,
    check_case,
    check_cases,
    check_count,
    check_index,
    check_indices,
    check_matrix,
    check_number,
    check_polygon,
    check_rotation,
    check_seed,
    check_twist_matrix,
    check_vector,
    zero_rows,
)

__all__ = [
    "TOL",
    "REALIGN_TOL",
    "check_array",
    "check_vector",
    "check_matrix",
    "check_axis",
    "check_rotation",
    "check_index",
    "check_indices",
    "check_count",
    "check_seed",
    "check_number",
    "check_case",
    "check_cases",
    "zero_rows",
    "canonical_sign",
    "canonical_axis",
    "tied_with_best",
    "lexicographic_first",
    "choose_axis",
    "distinct_axes",
    "rank_by_score",
    "TWIST_DIMS",
    "check_twist_matrix",
    "check_polygon",
]
