r"""After the jam: a joint jams along a path, the backup takes over, and the task goes on.

The paper promises that after a jam "the controller switches the actuation from the jammed
joint to the backup joint and updates the kinematics of the manipulator accordingly". This
module simulates that switch along a path of task poses, for any
:class:`~ftjam.kinematics.ParallelManipulator` (:func:`simulate_jam`) and for the planar 3-RRR
of :mod:`ftjam.planar` (:func:`simulate_planar_jam`).

**The path.** Poses ``(T, 6)`` at increasing times ``(T,)``. Between the instants the path is
the cubic spline through the poses (positions: :class:`scipy.interpolate.CubicSpline`;
rotations: :class:`scipy.spatial.transform.RotationSpline`), and its derivative at each
instant is the platform's twist ``[omega; v_P]`` (:func:`path_twists`). Before the jam every
branch follows the path by the model's own inverse kinematics; a path that the healthy
manipulator cannot follow is refused.

**The jam.** Active joint ``joint`` of branch ``branch`` jams at time ``at``; its reading is
frozen at its value at ``at`` (the pose at ``at`` is interpolated between its neighbouring
instants, linearly in the pose coordinates, when ``at`` is not an instant of the path). The
backup of :class:`~ftjam.backups.BackupLocation` ``location``, on link ``k`` of that branch, is
released with value 0: a revolute joint (``type = "R"``, screw ``[a; a x (P - A)]``, its value an
angle in radians) or a slider along the design direction (``type = "P"``, screw ``[0; a]``, its
value a displacement in metres, its rate in m/s, its effort a force in newtons); any other type
is refused. The branch is now a new serial chain
(:class:`ReconfiguredBranch`): joints ``1..k``, the backup, joints ``k+1..6``, with the jammed
joint rigid. Its forward kinematics is the product of exponentials of
:func:`ftjam.kinematics.products_of_exponentials` with the jam configuration as the reference
(every screw is the joint's screw at the jam, every value ``theta`` is measured from it; the
slider's screw is prismatic):

.. math::

    T(\theta) = e^{[\mathcal{S}'_1]\theta_1}\cdots e^{[\mathcal{S}'_6]\theta_6}\,T_{jam},

the six moving joints being the five joints that did not jam and the backup. The backup's axis
``axis`` is given, like the study's ``s_opt``, in the world frame at the model's home pose (the
design pose ``c_0`` of eq. 9); at the jam it is ``R_r(c_0, c) axis`` through the location's
point. By default it is the combined optimum ``s_opt`` of eqs. (13)-(18) of that branch and
location over the path's poses (:func:`ftjam.study.study_location`, through
:func:`ftjam.combination.combine`).

**After the jam** the new chain's inverse kinematics is solved at every later instant by Newton's
method, by continuation from the jam configuration: each instant starts from the configuration of
the last instant that was followed, along the straight line of poses between them, in steps of at
most :data:`~ftjam.kinematics.STEP_ANGLE` degrees and :data:`~ftjam.kinematics.STEP_LENGTH` times
the manipulator's size (four times shorter on a second try), to a unit-free residual below
:data:`~ftjam.kinematics.IK_RESIDUAL` (the model's, :func:`~ftjam.kinematics.pose_error`: radians
and lengths of the model's ``length_scale``) followed by one more step, never by restarting from the
home pose. An instant that cannot be followed is reported with its reason (:class:`RecoveryStatus`):
*unreachable* (Newton's method does not converge), *singular* (the new chain's unit-free Jacobian,
:func:`ftjam.screws.unit_free_jacobian`, has ``sigma_min <= SINGULAR_RCOND sigma_max``, the model's
criterion), *another working mode* (its determinant changed sign since the jam: the chain crossed a
singularity), *actuation singular*: the continuation from the last instant followed reached or
crossed an actuation singularity, where the platform can move with every actuator locked. A
manipulator does not pass one under control, so following **stops at the first**: that instant
and every later one are reported (``JamSimulation.stopped_at``), even where the path crosses back.
A crossing is detected by the smallest singular value of the stacked rows of ``J_a^{-1}`` in
service, made unit-free and signed by their determinant (the criterion of
:meth:`~ftjam.kinematics.ParallelManipulator.parallel_jacobian`, or the other sign than at the
jam), at every instant, at the midpoint of every interval, and at its smallest between samples
wherever it has a local minimum (:data:`CROSSING_PROBES`, :data:`CROSSING_ZOOMS`), so that a
crossing and a crossing back between two instants are caught too. A backup whose column is
dependent on the other columns at the jam (ratio ``f = 0`` of eq. 12) is a *singular
reconfiguration*: it is reported at every instant from the jam on, and nothing is solved.

**What is measured.** At every instant: the joint readings, the backup's angle, the rates of
every joint (``iJ^{-1} xdot`` of each branch) and of the six actuated joints
(``J_a^{-1} xdot``; after the jam the backup's rate takes the jammed joint's slot), the ratio
``|det J_a|`` of the manipulator in service over that of the healthy one at the same pose (eq.
12 along the path: 1 before the jam; in the unit of :func:`ftjam.failure.ratio_unit`, and made a
pure number by :attr:`JamSimulation.unit_free_det_ratio`) and the condition number of ``J_a``,
unit-free (the model's ``length_scale``: the same in any unit of length). At the jam, with the
constraint wrench ``N`` of eq. (7), the signed ratio

.. math::

    f_s = \frac{N^T\mathbf{c}_r}{N^T\mathbf{c}_j},\qquad
    \dot q_r = \frac{\dot q_j}{f_s},\qquad
    \tau_r = f_s\,\tau_j + \alpha\,\tau_l

says that the backup moves at ``1/f`` of the rate the jammed joint had for the same twist and,
in a branch with one active joint, carries ``f`` times the jammed joint's torque (in a branch
with a second active joint ``l``, plus a share ``alpha = (iJ^{-1})_l c_r`` of that joint's
torque; the chapter "After the jam" derives both).

Quantities at an instant that is not followed are undefined: the jammed branch's readings, the
backup's angle, the rates, ``det_ratio`` and ``condition`` hold NaN there, and ``status`` and
:meth:`JamSimulation.reason` say why (nothing is silently NaN).

**Two jams** (``simulate_jam(..., jams=[(branch, joint, at, location[, axis]), ...])``,
:func:`simulate_jams`): two joints jam, at two instants or together, in two branches (each its
own new chain) or in one (the second chain built from the first at the second jam); the same
continuation and statuses, both chains' rows in service, and ``det_ratio`` after both the
product of the single ratios across branches or the ratio of 2 x 2 determinants in one branch
(:class:`JamsSimulation`).
"""

from __future__ import annotations

# The package's parts, imported one way: _status (the statuses and their criteria), _path (the
# path's checks, twists and generators) and _chain (the reconfigured branch) <- _crossing (the
# actuation singularities between instants), _result (the simulation's result), _choice (the
# backup's location checked, its default axis) <- _two_jams (two jams) <- _simulation
# (simulate_jam); _planar_jam (the planar 3-RRR) uses _status and _path.
# The Newton step's cap is the model's IK's, written once there; still importable from here.
from ..kinematics import MAX_NEWTON_STEP  # noqa: F401
from ._chain import (
    NEWTON_ITERATIONS,
    RETRY_FACTOR,
    ReconfiguredBranch,
    ReconfiguredKinematics,
)
from ._choice import restoring_locations
from ._crossing import CROSSING_PROBES, CROSSING_ZOOMS
from ._path import circle_path, line_path, path_twists
from ._planar_jam import PlanarJamSimulation, planar_circle_path, simulate_planar_jam
from ._result import JamSimulation
from ._simulation import simulate_jam
from ._status import REASONS, RecoveryStatus
from ._two_jams import JamEvent, JamsSimulation, simulate_jams

__all__ = [
    "NEWTON_ITERATIONS",
    "RETRY_FACTOR",
    "CROSSING_PROBES",
    "CROSSING_ZOOMS",
    "RecoveryStatus",
    "REASONS",
    "path_twists",
    "line_path",
    "circle_path",
    "ReconfiguredBranch",
    "ReconfiguredKinematics",
    "JamSimulation",
    "simulate_jam",
    "simulate_jams",
    "JamEvent",
    "JamsSimulation",
    "restoring_locations",
    "PlanarJamSimulation",
    "simulate_planar_jam",
    "planar_circle_path",
]
