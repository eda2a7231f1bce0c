"""Input validation, the package's tolerances, and the sense and tie rules.

Every public function of :mod:`ftjam` validates its arguments with the ``check_*`` helpers of
this module, so that bad input fails early with a :class:`ValueError` that names the argument
and the problem, never with a silent NaN or a bare NumPy error deep inside a computation.

Tolerances
----------
Every decision "is this zero, are these equal" (the rank of a Jacobian, a zero ratio, an exact
tie in the sense choice) uses the relative tolerance :data:`TOL`, scaled by the size of the
quantity compared. It is not the only tolerance that decides: :data:`REALIGN_TOL` decides
whether a sense choice of eqs. (17)-(18) is *fragile* (a margin above ``TOL`` but below it),
and so which senses :func:`ftjam.combination.combine` adds. The other tolerances derive from
``TOL`` or bound something else (a residual, a rounding, a margin); each is named where it is
used:

=====================  ==========  ===============================================================
name                   value       what it decides (and its scale)
=====================  ==========  ===============================================================
``TOL``                1e-9        zero and equal, relative; the zero rule of a ratio
                                   (``ftjam.failure.zero_ratio``), the tie rule, the sense rule
``REALIGN_TOL``        1e-6        a sense choice of eqs. (17)-(18) with a smaller relative
                                   margin is fragile (``ftjam.combination.combine``)
``SINGULAR_RCOND``     sqrt(TOL)   a branch is singular when sigma_min / sigma_max of its unit-free
                                   Jacobian is at most this (``ftjam.kinematics``; also a
                                   description's home check and the recovery's new chain)
``IK_RESIDUAL``        1e-11       Newton's stop: largest entry of the unit-free pose error
                                   (``ftjam.kinematics.pose_error``: radians, and the platform
                                   point's error divided by L)
``COND_MAX``           1e4         a study's pose is nearly singular above this condition number
                                   of a unit-free branch Jacobian or J_a (``ftjam.study``,
                                   ``ftjam.link_cases``)
``PRUNE_MARGIN``       40          log w below the best by more (plus log K) is pruned
``DOT_ROUNDING``       1e-15       rounding of a three-term dot product in the pruning bounds
``ANGLE_SLACK``        1e-12       radians added to every angle of a pruning bound
``VALUE_TOL``          sqrt(TOL)   two values of the location search are the same optimum
``POINT_TOL``          TOL**0.25   two points of the location search are the same optimum
``1e3 TOL``            1e-6        a unit vector or a rotation that should be exact to rounding
``DEFAULT_DIGITS``     6           significant digits of a description that states no precision
                                   (``ftjam.description``): the restoration's zero rule
``PRECISION_LEVER``    4           point errors that a moment about a backup point moves by when
                                   every point moves by delta (``ftjam.failure.RestorationRule``)
``MAX_SPEED_RATIO``    10          the actuator band: a backup turns at most this many times the
                                   jammed joint's rate (unit-free ``1 / f``)
``MAX_TORQUE_RATIO``   10          the actuator band: a backup carries at most this many times the
                                   jammed joint's torque (unit-free, eq. 23 of "After the jam")
``EXERCISE_RTOL``      5e-3        an exercise's answer within this (relative) of the solution's is
                                   correct (``ftjam.exercises.check``; or as an exercise states)
``EXERCISE_CLOSE``     10          times an exercise's tolerance: within it, an answer is "close"
=====================  ==========  ===============================================================

The singularity tests, the condition numbers and ``IK_RESIDUAL`` are independent of the unit
of length: each is applied to pure numbers made with the model's length scale ``L``
(``ParallelManipulator.length_scale``, the platform's radius of
``ftjam.regions.characteristic_length``). A twist ``[omega; v]`` is compared as
``[omega; v / L]`` and a prismatic joint's value or rate in units of ``L``, so a Jacobian
``J`` (rows the twist, columns the joints: ``iJ``, ``J_a``) becomes ``D_t J D_q`` with
``D_t = diag(I, I / L)`` and ``D_q`` the identity with ``L`` on the prismatic joints
(``ftjam.screws.unit_free_jacobian``; ``unit_free_inverse`` for ``J^-1`` and ``J_a^-1``).
The same manipulator in millimetres has the same singular and nearly singular poses and the
same Newton stop. The checks of ``ftjam.jacobians`` on matrices given without a model
(``sigma_min <= TOL max(sigma_max, 1)``: an exactly singular matrix) have no length to scale
by; the model's ``parallel_jacobian`` hands them its unit-free matrices.

Senses and ties
---------------
Results must not depend on floating-point noise, which differs from one processor to another
(SIMD code paths, BLAS kernels). Two conventions, each written once here, make every decision
that noise could flip deterministic:

* **The sense rule** (:func:`canonical_sign`, :func:`canonical_axis`): an axis or a null-space
  vector is defined up to sign; the package returns the sense whose first non-negligible
  component (larger than ``TOL`` times the largest) is positive. Every axis a public function
  returns passes through it, except the axis sets of eqs. (13)-(18), which keep a sense on
  purpose because eqs. (17)-(18) add their columns: ``CombineResult.S`` and
  ``ftjam.combination.axis_set``, the columns ``B_k / |B_k|`` of eq. (13) in the senses of
  ``B`` (which follow from the sense rule applied to the constraint wrench ``N``, not to the
  axis), and ``CombineResult.S_aligned`` and the building blocks ``realign_axes`` and
  ``resultant_axis``, in the senses they are given. Their columns are printed as axes only
  through :func:`canonical_axis`.
* **The tie rule** (:func:`tied_with_best`, :func:`choose_axis`): two scores are tied when they
  differ by at most ``TOL * max(1, |best|)``. Among tied axes the package picks the
  lexicographically largest in the canonical sense, comparing components within ``TOL``
  (:func:`lexicographic_largest`; the old name ``lexicographic_first`` is deprecated); among
  tied named items (backup locations) it picks by name.
  A result that resolved a tie says so and lists the tied alternatives.
"""

from __future__ import annotations

from ._rules import (
    canonical_axis,
    canonical_sign,
    choose_axis,
    distinct_axes,
    lexicographic_first,
    lexicographic_largest,
    rank_by_score,
    tied_with_best,
)
from ._tolerances import (
    DEFAULT_DIGITS,
    EXERCISE_CLOSE,
    EXERCISE_RTOL,
    MAX_SPEED_RATIO,
    MAX_TORQUE_RATIO,
    PRECISION_LEVER,
    REALIGN_TOL,
    TOL,
)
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
    "DEFAULT_DIGITS",
    "PRECISION_LEVER",
    "MAX_SPEED_RATIO",
    "MAX_TORQUE_RATIO",
    "EXERCISE_RTOL",
    "EXERCISE_CLOSE",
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
    "lexicographic_largest",
    "lexicographic_first",
    "choose_axis",
    "distinct_axes",
    "rank_by_score",
    "TWIST_DIMS",
    "check_twist_matrix",
    "check_polygon",
]
