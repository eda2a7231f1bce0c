r"""Kinematics of any parallel manipulator from its description: products of exponentials.

A :class:`ParallelManipulator` is built from a :class:`~ftjam.description.ManipulatorDescription`
(:func:`ftjam.load_manipulator` reads one from a TOML file or a dict). Each branch is a serial
chain of six one-degree-of-freedom joints, revolute (R) or prismatic (P), from the base to the
platform; U and S joints of the description are two and three revolute joints through one point.

**Product of exponentials** (the convention of *Modern Robotics*, Lynch and Park, ch. 4).
Every joint axis ``a_k`` and point ``A_k`` is given in the world frame at the *home pose*, where
every joint value ``theta_k`` is zero. The platform's motion for joint values ``theta`` is

.. math::

    T(\theta) = e^{[\mathcal{S}_1]\theta_1}\,e^{[\mathcal{S}_2]\theta_2}\cdots
    e^{[\mathcal{S}_6]\theta_6}\,M,

with ``M`` the home pose of the platform and, for a revolute joint, ``e^{[S]theta}`` the rotation
by ``theta`` about the line through ``A_k`` along ``a_k`` (a prismatic joint translates by
``theta a_k``). A joint's *reading* ``q_k`` is ``theta_k`` plus the branch's optional
``home_joint_values`` (zero by default), so that an encoder whose zero is not at home is described
as it is.

**Twists** follow the package's convention (README, eq. 1): column ``k`` of the branch Jacobian
is the twist ``[omega; v_P]`` of the platform for a unit rate of joint ``k``, with ``v_P`` the
velocity of the platform point ``P``:

.. math::

    \mathbf{c}_k = \begin{bmatrix}\mathbf{a}_k \\ \mathbf{a}_k\times(P - A_k)\end{bmatrix}
    \;\text{(R)},\qquad
    \mathbf{c}_k = \begin{bmatrix}\mathbf{0} \\ \mathbf{a}_k\end{bmatrix}\;\text{(P)},

where ``a_k`` and ``A_k`` are the axis and point of joint ``k`` moved by the joints before it.

**Poses** are ``[theta_x, theta_y, theta_z, p_x, p_y, p_z]``: angles in degrees, the platform
point in metres, and ``R = R_z(theta_z) R_y(theta_y) R_x(theta_x)`` (:func:`platform_rotation`,
SciPy's extrinsic ``"xyz"`` Euler angles).

**Inverse kinematics** (:meth:`ParallelManipulator.inverse_kinematics`) solves every branch of
every pose at once by Newton's method on the pose error, by continuation along the straight path
of poses from the home pose (in steps of at most :data:`STEP_ANGLE` degrees and
:data:`STEP_LENGTH` times the size of the manipulator, the largest extent of its joints), to a
residual below :data:`IK_RESIDUAL` followed by one more Newton step (the error squares). Each
Newton step is at most 0.5 in every unit-free joint value (radians, or the length scale ``L``
for a prismatic joint); a branch that fails is tried once more with steps four times shorter.
A branch of a pose is reported (never silently solved on another branch of solutions) when
Newton's method does not converge (*unreachable*), when the solution is singular (its unit-free
branch Jacobian has ``sigma_min <= sqrt(TOL) sigma_max``), or when the sign of the branch
Jacobian's determinant differs from its sign at home (the branch crossed a singularity on the
way: *another working mode*). So a pose is *reachable* when each branch reaches it from home
along that path without a singularity.

**Units.** Every decision of the inverse kinematics is independent of the unit of length. With
the model's length scale ``L`` (:attr:`ParallelManipulator.length_scale`, the platform's radius
of :func:`ftjam.regions.characteristic_length`), Newton's method zeroes the pure-number error
(:func:`pose_error`) and steps with the unit-free Jacobian
(:func:`ftjam.screws.unit_free_jacobian`):

.. math::

    \mathbf{e} = \begin{bmatrix}\operatorname{rotvec}(R_t R^T) \\ (P_t - P)/L\end{bmatrix},
    \qquad
    \tilde J = D_t\,J\,D_q,\quad D_t = \operatorname{diag}(I, I/L),\quad
    (D_q)_{kk} = 1\ \text{(R)},\ L\ \text{(P)},

and the singularity test and the working-mode sign use ``J~`` (``det J~`` has the sign of
``det J``). The same manipulator with every length multiplied by ``c`` has the same reachable
poses, the same status per branch, the same revolute joint values and prismatic values times
``c``.
"""

from __future__ import annotations

# The package's parts, imported one way: _forward (the pose convention, products of
# exponentials, twist columns, the chains) <- _ik (Newton's method, its cache and the sampler
# of reachable poses), _jacobians (eqs. 1, 6 and 9 on solved poses) <- _manipulator (the
# model's class, which calls them).
from ..backups import BackupLocation  # noqa: F401 (an old import path: ftjam.kinematics.BackupLocation)
from ._forward import (
    BranchChain,
    ChainKinematics,
    platform_rotation,
    pose_from_platform,
    products_of_exponentials,
    twist_columns,
)
from ._ik import (  # noqa: F401 (_rotation_error: tests)
    DRAWS_PER_REACHABLE,
    IK_RESIDUAL,
    MAX_NEWTON_STEP,
    REASONS,
    SINGULAR_RCOND,
    STEP_ANGLE,
    STEP_LENGTH,
    IKStatus,
    _rotation_error,
    branch_singular,
    pose_error,
    sample_reachable,
)
from ._manipulator import ParallelManipulator

__all__ = [
    "IK_RESIDUAL",
    "MAX_NEWTON_STEP",
    "SINGULAR_RCOND",
    "branch_singular",
    "pose_error",
    "IKStatus",
    "REASONS",
    "STEP_ANGLE",
    "STEP_LENGTH",
    "platform_rotation",
    "pose_from_platform",
    "DRAWS_PER_REACHABLE",
    "sample_reachable",
    "products_of_exponentials",
    "twist_columns",
    "BranchChain",
    "ChainKinematics",
    "ParallelManipulator",
]
