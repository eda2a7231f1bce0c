"""The package's tolerances: ``TOL`` (zero and equal), the realignment's ``REALIGN_TOL`` (a
fragile sense choice), and the restoration rule's defaults (the precision of a description and
the actuator band), and the exercise checks' default tolerances."""

from __future__ import annotations

__all__ = [
    "TOL",
    "REALIGN_TOL",
    "DEFAULT_DIGITS",
    "PRECISION_LEVER",
    "MAX_SPEED_RATIO",
    "MAX_TORQUE_RATIO",
    "EXERCISE_RTOL",
    "EXERCISE_CLOSE",
]

#: The decision tolerance of "is this zero, are these equal": relative to the scale of the
#: quantity compared (the realignment's fragility is decided by :data:`REALIGN_TOL`).
TOL = 1e-9

#: The realignment's decision tolerance (relative): a sense choice of eqs. (17)-(18) whose
#: margin, the gap between the two largest singular values of ``S_w`` or ``|u1 . s_k|``, is
#: below it is *fragile*. Such a margin is not decided by rounding noise (``TOL``) but can be
#: decided by a change of the inputs far smaller than their accuracy: near-orthogonal cases
#: have ratios of a few ``1e-5`` whose logarithms, and so the weights, move ten thousand times
#: more, relatively, than the poses. :func:`ftjam.combination.combine` resolves fragile
#: choices by the robust realignment documented there.
REALIGN_TOL = 1e-6

#: Significant digits of a description that does not state its precision: the numbers of a
#: description written by hand or exported from CAD carry six (``ftjam.description``).
DEFAULT_DIGITS = 6

#: How many point errors ``delta`` the moment of a constraint force about a backup point can
#: move by when every point of the description moves by at most ``delta``: one for the backup's
#: point, one for the line of the force (a line through two points that each move by ``delta``
#: moves by at most ``delta`` between them), and two for the turn of its direction (at most
#: ``2 delta / l`` for two points ``l`` apart, over a lever of at most ``l`` along the line
#: between them). The zero rule of the restoration (``ftjam.failure.RestorationRule``).
PRECISION_LEVER = 4.0

#: Default actuator band, speed: a backup may turn at most this many times faster than the
#: jammed joint did for the same motion (``1 / f`` of eq. 12, unit-free). One motor and gear
#: family covers about a decade of speed by its gear ratio, and a drive's peak rating stays
#: within a few times its continuous one; a backup that must run more than ten times faster
#: than the joint it replaces is a different actuator, sized for that case alone.
MAX_SPEED_RATIO = 10.0

#: Default actuator band, load: a backup may carry at most this many times the torque (force)
#: of the jammed joint (``f`` for a branch with one active joint, eq. 23 of the chapter "After
#: the jam" with a second one, unit-free): the same decade as :data:`MAX_SPEED_RATIO`, since a
#: gear ratio trades the one for the other.
MAX_TORQUE_RATIO = 10.0

#: Default tolerance of an exercise's check (``ftjam.exercises.check``), relative: an answer
#: within this of the solution's (its length, and each component of its direction) is
#: "correct", one more than twice this away never is. Three significant digits, the precision
#: of an answer worked out by hand, are within it.
EXERCISE_RTOL = 5e-3

#: The "close" level of an exercise's check, as a multiple of the exercise's tolerance: an
#: answer within ``EXERCISE_CLOSE`` times the tolerance (about two significant digits with
#: the default) is "close: check the last digits or the units".
EXERCISE_CLOSE = 10.0
