"""The failure cases of a branch and location over many poses, and the poses' condition numbers."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..checks import (
    check_array,
    check_index,
)
from ..failure import (  # the batched core lives in ftjam.failure; two names stay importable here
    batched_backup_rows,
    batched_constraint_wrenches,
    batched_failure_cases,  # noqa: F401 (importable here too)
    ratio_unit,
)
from ..model import (
    EXAMPLE_POSE,  # noqa: F401 (the doctests' pose)
    LOCATION_A,
    BackupLocation,
    ParallelManipulator,
    example_manipulator,  # noqa: F401 (the doctests' model)
)
from ..screws import unit_free_jacobian

__all__ = [
    "CHUNK_COLUMNS",
    "COND_MAX",
    "pose_conditions",
    "FailureCases",
    "failure_cases",
]

#: Columns of ``G`` (eq. 15) that the study's combination hands to the kernel of the log
#: weights at once. The kernel works in blocks of 16 candidates by 16384 cases whatever the
#: chunk (its memory does not grow with it); 64 columns fill its blocks and leave the pruned
#: path re-checking its margin often (measured at ``K = 10**5``: 4 columns take twice as long
#: as 16 to 128, which are within 10 % of each other). Speed only.
CHUNK_COLUMNS = 64

#: Largest condition number (2-norm, of each studied branch Jacobian ``iJ`` and of the parallel
#: Jacobian ``J_a``, both made unit-free by the model's ``length_scale``: see
#: :func:`pose_conditions`) of a pose that the study uses by default; poses above
#: it are *nearly singular*, excluded and counted (``run_study(..., keep_near_singular=True)``
#: keeps them). What such a pose does: as a branch nears a singularity, ``d = |N^T c_j|`` of a
#: jammed joint falls like ``1 / kappa`` while ``N`` and ``B`` (of the five healthy columns) stay
#: regular, so the ratios ``|B a| / d`` of that pose grow without bound for every axis. But
#: ``d`` is common to every candidate axis and to every backup location of its case: it adds the
#: same ``-log d`` to every ``log w_k`` of eq. (16) and to every location's ``log w_opt``, so it
#: cancels in the ratios of the weights, in ``u1``, in the senses, in ``s_opt`` and in the ranking
#: of the locations that restore every case; and the max-min axis ignores the pose, whose ratios
#: are large for every axis except those nearly perpendicular to its rows ``B``, where they
#: vanish whatever ``d`` is (the test suite makes a pose of the example singular and checks each
#: of these). What it does change is the score: ``log w_opt`` and ``log w_opt / K`` grow by the
#: pose's large ``log f``, which says that the healthy branch is poor there, not that a backup is
#: good. Near a singular branch (its Jacobian loses rank: the rows ``N^T / (N^T c_j)`` of
#: ``iJ^-1`` grow like ``1 / d``, so ``J_a^-1`` is unbounded and ``|det J_a|`` tends to 0, which
#: makes ``f = |det J_-j+r,a / det J_a|`` large; not to be confused with an actuation singularity,
#: where ``J_a^-1`` loses rank and ``|det J_a|`` grows without bound) the pose is not a usable
#: task pose at all, and the literal two-determinant path of eq. (12) loses about
#: ``log10 kappa`` digits. ``10^4`` lies
#: far above the branch Jacobians of the catalogue's manipulators in their documented
#: workspaces and below the inverse kinematics' singularity cut-off (``1 / sqrt(TOL)``), so it
#: separates the poses that are merely reachable from the ones that are usable.
COND_MAX = 1e4


def pose_conditions(model, poses, branches=None, J=None):
    r"""Unit-free condition numbers of the studied branch Jacobians and of ``J_a`` at every pose.

    .. math::

        \kappa_i = \frac{\sigma_{\max}({}^{i}\tilde J)}{\sigma_{\min}({}^{i}\tilde J)},\qquad
        \kappa_a = \frac{\sigma_{\max}(\tilde J_a)}{\sigma_{\min}(\tilde J_a)},\qquad
        \kappa = \max\left(\max_i \kappa_i,\ \kappa_a\right)

    with the unit-free Jacobians of :func:`ftjam.screws.unit_free_jacobian` and the model's
    length ``L`` (:attr:`~ftjam.kinematics.ParallelManipulator.length_scale`):
    ``iJ~ = D_t iJ D_q`` (twist rows ``[omega; v / L]``, prismatic columns times ``L``) and
    ``J~_a = D_t J_a D_a``, whose inverse stacks the active rows of the ``iJ~^{-1}`` (eq. 6).
    A condition number of ``iJ`` itself compares radians with metres and changes with the unit
    of length; ``kappa`` does not: the same manipulator in millimetres has the same
    nearly singular poses.

    Parameters
    ----------
    model : ParallelManipulator
    poses : array_like, shape (c_t, 6)
    branches : sequence of int, optional
        The branches whose Jacobians count (all if omitted).
    J : array_like, shape (c_t, n_branches, 6, 6), optional
        The branch Jacobians (in the model's units, not unit-free), if already computed.

    Returns
    -------
    numpy.ndarray, shape (c_t,)
        ``kappa`` of each pose; compare with :data:`COND_MAX`.

    Examples
    --------
    >>> bool(pose_conditions(example_manipulator(), [EXAMPLE_POSE])[0] < COND_MAX)
    True
    """
    poses = check_array(poses, "poses", shape=(None, 6))
    J = model.branch_jacobians(poses) if J is None else check_array(J, "J")
    J = unit_free_jacobian(J, model.length_scale, model._prismatic)
    branches = list(range(model.n_branches)) if branches is None else list(branches)
    kappa_b = np.linalg.cond(J[:, branches]).max(axis=1)
    # J~_a^{-1} stacks the active rows of the branch inverses (eq. 6): the same condition number
    Ja_inv = np.concatenate(
        [np.linalg.inv(J[:, i])[:, list(a)] for i, a in enumerate(model.active)], axis=1
    )
    kappa_a = np.linalg.cond(Ja_inv)
    return np.maximum(kappa_b, kappa_a)


@dataclass(frozen=True, eq=False)
class FailureCases:
    """The ``K = n_ia * c_t`` failure cases of one branch and backup location.

    Case ``k`` is the jam of joint ``joint[k]`` at pose ``pose_index[k]``; cases are ordered
    pose by pose (for one pose, case ``k`` is the ``k``-th active joint, as in Section 4).

    Attributes
    ----------
    B : numpy.ndarray, shape (K, 3)
    d : numpy.ndarray, shape (K,)
    pose_index : numpy.ndarray of int, shape (K,)
    joint : numpy.ndarray of int, shape (K,)
        0-based jammed joint.
    branch : int
    location : BackupLocation
    jammed_type : numpy.ndarray of str, shape (K,)
        ``"R"`` or ``"P"``: the type of each case's jammed joint.
    force : numpy.ndarray, shape (K,)
        ``|F_g|``, the force part of each case's unit constraint wrench ``N = [n; F]`` (eq.
        7): the scale of the point term of the zero rule
        (:meth:`ftjam.failure.RestorationRule.floors`). ``|B_g|`` (a bound that makes the
        zero rule's point term at least as large) if not given.
    """

    B: np.ndarray
    d: np.ndarray
    pose_index: np.ndarray
    joint: np.ndarray
    branch: int
    location: BackupLocation
    jammed_type: np.ndarray = None
    force: np.ndarray = None

    def __post_init__(self):
        if self.jammed_type is None:
            object.__setattr__(self, "jammed_type", np.full(self.B.shape[0], "R"))
        if self.force is None:
            object.__setattr__(self, "force", np.linalg.norm(self.B, axis=1))

    @property
    def n_active(self):
        """Active joints of the branch whose jams the cases are (one case each per pose)."""
        return len(np.unique(self.joint))

    @property
    def K(self):
        """Number of failure cases."""
        return self.B.shape[0]

    @property
    def unit(self):
        """Unit of each case's ratio of eq. (12) (revolute backup), shape (K,) of str.

        With a revolute backup, ``"1"`` (a pure number) for a jammed revolute joint and ``"m"``
        (a lever arm) for a jammed prismatic one; with a prismatic backup (``location.type ==
        "P"``), ``"1/m"`` and ``"1"``; see :func:`ftjam.failure.ratio_unit`.
        """
        backup = getattr(self.location, "type", "R")
        return np.array([ratio_unit(t, backup) for t in self.jammed_type], dtype=object)


def failure_cases(model, poses, branch, location=LOCATION_A, design_pose=None, J=None):
    """The failure cases ``(B, d)`` of one branch and backup location over many poses.

    Equal, case by case, to :func:`ftjam.failure.failure_case` of each pose's branch Jacobian
    with ``p_r`` and ``R_r`` from the location (tested), but computed in array operations.

    Parameters
    ----------
    model : ParallelManipulator
    poses : array_like, shape (c_t, 6)
    branch : int
        0-based branch index.
    location : BackupLocation, optional
        Location A of the paper if omitted.
    design_pose : array_like, shape (6,), optional
        The pose ``c_0`` of eq. (9) at which the backup axis is expressed (the model's home
        pose, for the example the example pose, if omitted).
    J : array_like, shape (c_t, 3, 6, 6), optional
        The branch Jacobians of the poses, if already computed.

    Returns
    -------
    FailureCases

    Raises
    ------
    ValueError
        If a pose is malformed, unreachable or singular (the model's message names it).

    Examples
    --------
    >>> cases = failure_cases(example_manipulator(), [EXAMPLE_POSE], 0)
    >>> cases.K, np.round(cases.B, 3) + 0.0
    (2, array([[ 0.   , -0.428,  0.   ],
           [ 0.409,  0.   , -0.098]]))
    """
    if not isinstance(model, ParallelManipulator):
        raise ValueError(f"model must be a ParallelManipulator, got {type(model).__name__}")
    if not isinstance(location, BackupLocation):
        raise ValueError(f"location must be a BackupLocation, got {type(location).__name__}")
    poses = check_array(poses, "poses", shape=(None, 6))
    if poses.shape[0] == 0:
        raise ValueError("poses must hold at least one pose")
    branch = check_index(branch, model.n_branches, "branch", of="branches")
    J = model.branch_jacobians(poses) if J is None else check_array(J, "J")
    if J.shape != (poses.shape[0], model.n_branches, 6, 6):
        raise ValueError(
            f"J must have shape ({poses.shape[0]}, {model.n_branches}, 6, 6), got {J.shape}"
        )
    p, R = location.p_r_and_R_r(model, poses, design_pose, branch)
    B, d, F = _branch_cases(J[:, branch], model.active[branch], p, R, location.type)
    return _failure_cases_of(model, branch, location, B, d, poses.shape[0], F)


def _failure_cases_of(model, branch, location, B, d, c_t, force=None):
    """:class:`FailureCases` of ``B``, ``d``, ``|F|`` (ordered pose by pose) of ``c_t`` poses."""
    active = model.active[branch]
    types = np.array([model.joint_types[branch][j] for j in active])
    return FailureCases(
        B=B,
        d=d,
        pose_index=np.repeat(np.arange(c_t), len(active)),
        joint=np.tile(np.array(active), c_t),
        branch=branch,
        location=location,
        jammed_type=np.tile(types, c_t),
        force=force,
    )


def _branch_cases(Jb, active, p, R, backup_type):
    """``B`` ``(c_t * n_ia, 3)``, ``d`` and ``|F|`` of a branch's Jacobians ``Jb`` ``(c_t, 6, 6)``.

    ``B`` and ``d`` as :func:`ftjam.failure.batched_failure_cases` computes them (its two
    steps), and the norm of the force part of each constraint wrench for the zero rule.
    """
    c_t = Jb.shape[0]
    B = np.empty((c_t, len(active), 3))
    d = np.empty((c_t, len(active)))
    F = np.empty((c_t, len(active)))
    for a, j in enumerate(active):
        N, d[:, a] = batched_constraint_wrenches(Jb, j)
        B[:, a] = batched_backup_rows(N, p, R, backup_type)
        F[:, a] = np.linalg.norm(N[:, 3:], axis=1)
    return B.reshape(-1, 3), d.reshape(-1), F.reshape(-1)
