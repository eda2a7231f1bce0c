"""The state of the manipulator at each instant of a jam along a path, and its criteria.

:class:`RecoveryStatus` says whether an instant is followed and, if not, why;
:data:`REASONS` gives the reason as text. The two tests of singularity that decide it (the
reconfigured branch's Jacobian and the stacked active rows ``J_a^{-1}`` in service) are here
too, shared by the spatial and the planar simulations.
"""

from __future__ import annotations

import enum

from ..jacobians import actuation_singular
from ..kinematics import branch_singular
from ..screws import unit_free_inverse, unit_free_jacobian

__all__ = ["RecoveryStatus", "REASONS"]


class RecoveryStatus(enum.IntEnum):
    """The state of the manipulator at one instant of the path."""

    #: Before the jam: the healthy manipulator follows the pose.
    HEALTHY = 0
    #: After the jam: the reconfigured branch follows the pose.
    FOLLOWED = 1
    #: Newton's method finds no configuration of the new chain from the last one followed.
    UNREACHABLE = 2
    #: The new chain's Jacobian is singular at the pose.
    SINGULAR = 3
    #: The new chain's Jacobian changed the sign of its determinant since the jam.
    WORKING_MODE = 4
    #: The continuation reached or crossed an actuation singularity at this instant or before:
    #: the simulation stops following at the first one (a manipulator does not pass one under
    #: control), and reports that instant and every later one.
    ACTUATION_SINGULAR = 5
    #: The backup's column depends on the other columns at the jam: f = 0 of eq. (12).
    SINGULAR_RECONFIGURATION = 6


#: The reason of each status, as text.
REASONS = {
    RecoveryStatus.HEALTHY: "",
    RecoveryStatus.FOLLOWED: "",
    RecoveryStatus.UNREACHABLE: "unreachable: Newton's method finds no configuration of the "
    "reconfigured branch from the last configuration it followed",
    RecoveryStatus.SINGULAR: "singular: the reconfigured branch's Jacobian has no inverse "
    "(sigma_min <= SINGULAR_RCOND sigma_max, unit-free)",
    RecoveryStatus.WORKING_MODE: "another working mode: the reconfigured branch's Jacobian "
    "changed the sign of its determinant since the jam (it crossed a singularity)",
    RecoveryStatus.ACTUATION_SINGULAR: "actuation singular: at this instant or before it, the "
    "manipulator in service reached or crossed an actuation singularity (the stacked active rows "
    "J_a^-1, unit-free, lost rank: their smallest singular value reached zero at an instant or "
    "between two, where the platform can move with every actuator locked); a manipulator does "
    "not pass one under control, so the simulation stops following at the first",
    RecoveryStatus.SINGULAR_RECONFIGURATION: "singular reconfiguration: at the jam the backup's "
    "column depends on the other columns of the branch (f = 0 of eq. 12); nothing is solved",
}


def _actuation_singular(rows, length, prismatic=None, angular=3):
    """Whether stacked active rows ``J_a^{-1}`` (..., n, n) are singular, unit-free.

    The rows (joints) and columns (twist components) are made pure numbers by the length ``L``
    (:func:`ftjam.screws.unit_free_inverse`: a prismatic row divided by ``L``, the velocity
    columns multiplied by ``L``), then tested by :func:`ftjam.jacobians.actuation_singular`,
    as :meth:`~ftjam.kinematics.ParallelManipulator.parallel_jacobian` does. ``prismatic``
    (..., n) marks the prismatic rows; ``angular`` is 3 in space, 1 in the plane.
    """
    return actuation_singular(unit_free_inverse(rows, length, prismatic, angular))


def _branch_singular(J, length, prismatic=None, angular=3):
    """Whether branch Jacobians ``J`` (..., n, n) are singular: the model's criterion, unit-free.

    Made pure numbers by the length ``L`` (:func:`ftjam.screws.unit_free_jacobian`;
    ``prismatic`` (..., n) marks the prismatic columns), then tested by
    :func:`ftjam.kinematics.branch_singular`, as the model's inverse kinematics does.
    """
    return branch_singular(unit_free_jacobian(J, length, prismatic, angular))
