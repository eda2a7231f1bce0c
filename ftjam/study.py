r"""Workspace-scale design study: every branch, active joint, pose and backup location at once.

The paper's method is meant for a manipulator that must be fault tolerant "in a workspace
represented by a large number of poses". This module runs it at that scale:

1. **Poses.** ``c_t`` task poses, sampled with a seed from the workspace box of the model's
   description (:data:`DEFAULT_WORKSPACE` around the example pose for the paper's example;
   only poses that every branch reaches without a singularity are kept, by the model's
   reachability mask) or read from a CSV file (:func:`read_poses`). Poses whose branch
   Jacobians or ``J_a`` are nearly singular (:data:`COND_MAX`) are left out and counted.
2. **Failure cases, batched.** For branch ``i``, active joint ``j`` and backup location ``r``
   the pair ``(B, d)`` of eqs. (7)-(10) is built for all poses at once, with no Python loop
   over poses, by :func:`ftjam.failure.batched_failure_cases`: the one implementation of
   eqs. (7)-(10), which the single-case functions of :mod:`ftjam.failure` call on a batch of
   one. Backups on a moving link use ``R_r`` of eq. (9).
3. **Combination.** The ``K = n_ia * c_t`` cases of each branch and location go through
   :func:`ftjam.combination.combine` (eqs. 13-20, log weights; above
   :data:`~ftjam.combination.PRUNE_FROM_K` cases on its exact pruned path, which evaluates only
   the columns of ``G`` within reach of the largest weight: no ``K x K`` array, memory linear in
   the poses).
4. **Ranking.** Per branch, the locations whose ``s_opt`` restores every failure case come
   first, ranked by ``log w_opt`` (eq. 20): the larger, the better the backup at that location
   serves every case. The others follow, by the number of cases they restore; the result says
   when no location restores every case (:meth:`StudyResult.restores_all`).

It runs on any :class:`~ftjam.kinematics.ParallelManipulator` (a catalogue entry or a
description file); every branch, active joint (revolute or prismatic) and backup location of
the description. Command line (:mod:`ftjam.cli.study`): ``python -m ftjam study --model
NAME_OR_FILE --poses N --seed S [--poses-file F] [--locations L ...] [--json]``.
"""

from __future__ import annotations

import math
import multiprocessing
import os
import sys
import time
import warnings
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from . import poses as _poses
from .checks import (
    check_array,
    check_count,
    check_index,
    rank_by_score,
    zero_rows,
)
from .combination import CombineResult, combine
from .failure import (  # the batched core lives in ftjam.failure; two names stay importable here
    batched_backup_rows,
    batched_constraint_wrenches,
    batched_failure_cases,
    ratio_unit,
)
from .model import (
    EXAMPLE_POSE,  # noqa: F401 (the doctests' pose)
    LOCATION_A,
    BackupLocation,
    ParallelManipulator,
    example_manipulator,
)
from .poses import Workspace, read_poses, sample_poses  # noqa: F401 (their home: ftjam.poses)

__all__ = [
    "POSE_COLUMNS",
    "CHUNK_COLUMNS",
    "COND_MAX",
    "pose_conditions",
    "Workspace",
    "DEFAULT_WORKSPACE",
    "sample_poses",
    "read_poses",
    "batched_constraint_wrenches",
    "batched_backup_rows",
    "FailureCases",
    "failure_cases",
    "LocationResult",
    "StudyResult",
    "location_table",
    "study_location",
    "run_study",
    "PARALLEL_FROM",
    "usable_cpus",
    "STUDY_BYTES_PER_POSE",
    "STUDY_BYTES_PER_POSE_AND_PAIR",
    "study_memory",
]

#: Column names of a pose, in order (angles in degrees, lengths in metres).
POSE_COLUMNS = _poses.POSE_COLUMNS

#: Columns of ``G`` (eq. 15) that the study's combination hands to the kernel of the log
#: weights at once. The kernel works in blocks of 16 candidates by 4096 cases whatever the
#: chunk (its memory does not grow with it); 64 columns fill its blocks and leave the pruned
#: path re-checking its margin often (measured at ``K = 10**5``: 4 columns take twice as long
#: as 16 to 128, which are within 10 % of each other). Speed only.
CHUNK_COLUMNS = 64

#: Largest condition number (2-norm, of each studied branch Jacobian ``iJ`` and of the parallel
#: Jacobian ``J_a``, in radians and metres) of a pose that the study uses by default; poses above
#: it are *nearly singular*, excluded and counted (``run_study(..., keep_near_singular=True)``
#: keeps them). What such a pose does: as a branch nears a singularity, ``d = |N^T c_j|`` of a
#: jammed joint falls like ``1 / kappa`` while ``N`` and ``B`` (of the five healthy columns) stay
#: regular, so the ratios ``|B a| / d`` of that pose grow without bound for every axis. But
#: ``d`` is common to every candidate axis and to every backup location of its case: it adds the
#: same ``-log d`` to every ``log w_k`` of eq. (16) and to every location's ``log w_opt``, so it
#: cancels in the ratios of the weights, in ``u1``, in the senses, in ``s_opt`` and in the ranking
#: of the locations that restore every case; and the max-min axis ignores the pose, whose ratios
#: are never the smallest (the test suite makes a pose of the example singular and checks each
#: of these). What it does change is the score: ``log w_opt`` and ``log w_opt / K`` grow by the
#: pose's large ``log f``, which says that the healthy branch is poor there, not that a backup is
#: good. Near a singularity of ``J_a`` (a parallel singularity: the platform moves with the
#: actuators locked) the pose is not a usable task pose at all, and the literal two-determinant
#: path of eq. (12) loses about ``log10 kappa`` digits. ``10^4`` lies far above the branch
#: Jacobians of the catalogue's manipulators in their documented workspaces and below the inverse
#: kinematics' singularity cut-off (``1 / sqrt(TOL)``), so it separates the poses that are merely
#: reachable from the ones that are usable.
COND_MAX = 1e4


# ------------------------------------------------------------------------------------------
# Poses (defined in ftjam.poses; importable and documented here too)
# ------------------------------------------------------------------------------------------

#: The default workspace of the study: rotations up to 15 degrees about each axis, the
#: platform point within 0.1 m of the central axis and 0.33 m to 0.50 m above the base (the
#: example pose has ``p_z = 0.416``). Nearly every pose of this box is reachable.
DEFAULT_WORKSPACE = _poses.DEFAULT_WORKSPACE


# ------------------------------------------------------------------------------------------
# Batched failure cases
# ------------------------------------------------------------------------------------------


def pose_conditions(model, poses, branches=None, J=None):
    r"""Condition numbers of the studied branch Jacobians and of ``J_a`` at every pose.

    .. math::

        \kappa_i = \frac{\sigma_{\max}({}^{i}J)}{\sigma_{\min}({}^{i}J)},\qquad
        \kappa_a = \frac{\sigma_{\max}(J_a)}{\sigma_{\min}(J_a)},\qquad
        \kappa = \max\left(\max_i \kappa_i,\ \kappa_a\right)

    Parameters
    ----------
    model : ParallelManipulator
    poses : array_like, shape (c_t, 6)
    branches : sequence of int, optional
        The branches whose Jacobians count (all if omitted).
    J : array_like, shape (c_t, n_branches, 6, 6), optional
        The branch Jacobians, if already computed.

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
    branches = list(range(model.n_branches)) if branches is None else list(branches)
    kappa_b = np.linalg.cond(J[:, branches]).max(axis=1)
    # J_a^{-1} stacks the active rows of the branch inverses (eq. 6): the same condition number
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
    """

    B: np.ndarray
    d: np.ndarray
    pose_index: np.ndarray
    joint: np.ndarray
    branch: int
    location: BackupLocation
    jammed_type: np.ndarray = None

    def __post_init__(self):
        if self.jammed_type is None:
            object.__setattr__(self, "jammed_type", np.full(self.B.shape[0], "R"))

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
    B, d = _branch_cases(J[:, branch], model.active[branch], p, R, location.type)
    return _failure_cases_of(model, branch, location, B, d, poses.shape[0])


def _failure_cases_of(model, branch, location, B, d, c_t):
    """:class:`FailureCases` of ``B``, ``d`` (ordered pose by pose) of ``c_t`` poses."""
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
    )


def _branch_cases(Jb, active, p, R, backup_type):
    """``B`` ``(c_t * n_ia, 3)`` and ``d`` of a branch's Jacobians ``Jb`` ``(c_t, 6, 6)``."""
    c_t = Jb.shape[0]
    B = np.empty((c_t, len(active), 3))
    d = np.empty((c_t, len(active)))
    for a, j in enumerate(active):
        B[:, a], d[:, a] = batched_failure_cases(Jb, j, p, R, backup_type)
    return B.reshape(-1, 3), d.reshape(-1)


# ------------------------------------------------------------------------------------------
# The study
# ------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class LocationResult:
    """The combined backup axis of one branch at one location, and how well it serves.

    A case whose row ``B`` is zero (within ``TOL`` of the largest row) cannot be restored by
    any backup axis at this location: the constraint wrench passes through the backup's point
    as a pure force (on the example manipulator, a jam of joint 1 leaves a force along the
    forearm, so no backup on the forearm's line or at joint 2 helps). Such cases have ratio
    0 at every axis; eqs. (13)-(18) combine the other cases, and ``log w_opt = -inf``.

    Attributes
    ----------
    branch : int
    location : BackupLocation
    cases : FailureCases
    combined : CombineResult or None
        Eqs. (13)-(20) on the restorable cases (``None`` if there is none).
    restorable : numpy.ndarray of bool, shape (K,)
        Cases with a nonzero row ``B``.
    seconds : float
        Wall time to build the cases and combine them.
    """

    branch: int
    location: BackupLocation
    cases: FailureCases
    combined: CombineResult | None
    restorable: np.ndarray
    seconds: float

    @property
    def n_unrestorable(self):
        """Number of cases that no axis at this location restores."""
        return int(np.count_nonzero(~self.restorable))

    @property
    def n_restored(self):
        """Number of cases that ``s_opt`` restores: a ratio of eq. (19) above zero.

        Zero by the zero rule of :mod:`ftjam.combination` means the jammed joint stays jammed
        for the platform (no motion lost by the jam is regained); unrestorable cases count as
        not restored.
        """
        return int(np.count_nonzero(self.f_opt > 0))

    @property
    def restores_all(self):
        """Whether ``s_opt`` restores every one of the ``K`` cases (``n_restored == K``)."""
        return self.n_restored == self.cases.K

    @property
    def log_w_restored(self):
        """Sum of ``log f_opt`` over the restored cases (``-inf`` if none is restored).

        Equal to ``log_w_opt`` (eq. 20) when the location restores every case; for the others
        it is the score that orders locations restoring the same number of cases
        (:meth:`StudyResult.ranking`).
        """
        f = self.f_opt[self.f_opt > 0]
        return float(np.sum(np.log(f))) if f.size else -np.inf

    @property
    def s_opt(self):
        """Backup axis of eq. (18), in world coordinates at the design pose, shape (3,).

        ``None`` when no case is restorable.
        """
        return None if self.combined is None else self.combined.s_opt

    @cached_property
    def f_opt(self):
        """Ratios of every case at ``s_opt``, eq. (19), shape (K,); 0 for unrestorable cases."""
        f = np.zeros(self.cases.K)
        if self.combined is not None:
            f[self.restorable] = self.combined.f_opt
        return f

    @property
    def log_w_opt(self):
        """Log weight of ``s_opt``, eq. (20) (``-inf`` if a ratio is zero)."""
        if self.combined is None or not self.restorable.all():
            return -np.inf
        return self.combined.log_w_opt

    @property
    def min_f_opt(self):
        """The worst-case ratio at ``s_opt``."""
        return float(self.f_opt.min())

    @property
    def worst_case(self):
        """Index of the case with the smallest ratio at ``s_opt`` (lowest index on ties)."""
        return int(np.argmin(self.f_opt))

    @property
    def pose_ratios(self):
        """Ratios at ``s_opt`` by pose and active joint, shape (c_t, n_ia)."""
        n_ia = len(np.unique(self.cases.joint))
        return self.f_opt.reshape(-1, n_ia)

    @property
    def worst_joint(self):
        """0-based jammed joint of the worst case."""
        return int(self.cases.joint[self.worst_case])

    @property
    def worst_pose_index(self):
        """Index, among the study's poses, of the worst case's pose."""
        return int(self.cases.pose_index[self.worst_case])

    @property
    def unit(self):
        """The unit of the ratios of this branch and location, ``"1"``, ``"m"`` or ``"mixed"``.

        ``"m"`` when every jammed joint is prismatic (the Gough-Stewart's legs: each ratio is a
        lever arm, :func:`ftjam.failure.leg_force_ratio`), ``"1"`` when every one is revolute,
        ``"mixed"`` otherwise (then ``log w`` adds logarithms of lengths and of pure numbers;
        ``s_opt`` and the ranking are unaffected by the unit, see
        :func:`ftjam.failure.ratio_unit`).
        """
        units = sorted(set(self.cases.unit))
        return units[0] if len(units) == 1 else "mixed"


@dataclass(frozen=True, eq=False)
class StudyResult:
    """A design study: poses, the result of every branch and location, and the ranking.

    Attributes
    ----------
    poses : numpy.ndarray, shape (c_t, 6)
        The poses studied (without the nearly singular ones unless they were kept).
    results : dict of (int, str) to LocationResult
        Keyed by branch and location name.
    timing : dict of str to float
        Wall times in seconds (``"jacobians"``, ``"cases_and_combine"``, ``"total"``).
    near_singular : numpy.ndarray of int
        Indices, among the poses given to :func:`run_study`, of the poses whose condition
        number (:func:`pose_conditions`) exceeds ``cond_max``.
    kept_near_singular : bool
        Whether those poses were studied (``True``) or excluded (``False``, the default).
    cond_max : float
        The threshold used (:data:`COND_MAX` by default).
    model_name : str
        The manipulator's name.
    """

    poses: np.ndarray
    results: dict
    timing: dict = field(default_factory=dict)
    near_singular: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    kept_near_singular: bool = False
    cond_max: float = COND_MAX
    model_name: str = ""

    @property
    def n_excluded(self):
        """Number of nearly singular poses left out of the study."""
        return 0 if self.kept_near_singular else int(self.near_singular.size)

    @property
    def c_t(self):
        """Number of task poses."""
        return self.poses.shape[0]

    @property
    def branches(self):
        """The branches studied, in order."""
        return sorted({b for b, _ in self.results})

    def ranking(self, branch):
        """Location names of one branch, best first.

        The order: first the locations whose ``s_opt`` restores every case
        (:attr:`LocationResult.restores_all`), by ``log w_opt`` of eq. (20); then the others, by
        the number of cases they restore (more first) and, among equal numbers, by
        :attr:`LocationResult.log_w_restored`. Scores within the tie tolerance count as equal
        and are ordered by name (the tie rule of :func:`ftjam.checks.rank_by_score`), so that
        rounding noise and the order the locations were given in cannot reorder them;
        :meth:`ties` lists the tied groups and :meth:`restores_all` says whether the first
        location restores every case.

        Parameters
        ----------
        branch : int
            0-based branch that was studied.
        """
        return self._ranked(branch)[0]

    def ties(self, branch):
        """The groups of locations of one branch that are tied in :meth:`ranking`, best first.

        Parameters
        ----------
        branch : int
            0-based branch that was studied.

        Returns
        -------
        list of tuple of str
            Only the groups of two or more locations (the same number of restored cases and
            scores within the tolerance).
        """
        return [g for g in self._ranked(branch)[1] if len(g) > 1]

    def _items(self, branch):
        items = [(name, r) for (b, name), r in self.results.items() if b == branch]
        if not items:
            raise ValueError(f"branch = {branch!r} was not studied")
        return items

    def _ranked(self, branch):
        strata = {}
        for name, r in self._items(branch):
            strata.setdefault((r.restores_all, r.n_restored), []).append((name, r))
        order, groups = [], []
        for key in sorted(strata, reverse=True):  # restoring every case first, then by count
            items = strata[key]
            o, g = rank_by_score([n for n, _ in items], [r.log_w_restored for _, r in items])
            order += o
            groups += g
        return order, groups

    def restoring_locations(self, branch):
        """The locations of one branch whose ``s_opt`` restores every case, best first.

        Parameters
        ----------
        branch : int
            0-based branch that was studied.

        Returns
        -------
        list of str
            Empty when no location studied restores every case of the branch.
        """
        return [n for n in self.ranking(branch) if self.results[branch, n].restores_all]

    def restores_all(self, branch):
        """Whether some location of one branch restores every case (its best location does).

        Parameters
        ----------
        branch : int
            0-based branch that was studied.
        """
        return bool(self.restoring_locations(branch))

    def best_location(self, branch):
        """The first location of :meth:`ranking` (among tied locations, the first by name).

        It restores every case whenever some location does; :meth:`restores_all` says whether
        it does.

        Parameters
        ----------
        branch : int
            0-based branch that was studied.
        """
        return self.ranking(branch)[0]

    def to_dict(self):
        """A JSON-ready summary (``-inf`` log weights become ``None``)."""
        rows = []
        for (b, name), r in self.results.items():
            rows.append(
                {
                    "branch": b,
                    "location": name,
                    "link": r.location.link,
                    "K": r.cases.K,
                    "unit": r.unit,
                    "s_opt": None if r.s_opt is None else [float(x) for x in r.s_opt],
                    "log_w_opt": _finite_or_none(r.log_w_opt),
                    "min_f_opt": r.min_f_opt,
                    "degenerate": None if r.combined is None else bool(r.combined.degenerate),
                    "unrestorable_cases": r.n_unrestorable,
                    "n_restored": r.n_restored,
                    "restores_all": r.restores_all,
                    "worst_case": {
                        "joint": r.worst_joint,
                        "pose": [float(x) for x in self.poses[r.worst_pose_index]],
                        "f_opt": r.min_f_opt,
                    },
                    "seconds": r.seconds,
                }
            )
        return {
            "model": self.model_name,
            "c_t": self.c_t,
            "near_singular": {
                "cond_max": self.cond_max,
                "count": int(self.near_singular.size),
                "excluded": self.n_excluded,
                "kept": bool(self.kept_near_singular),
                "pose_indices": [int(m) for m in self.near_singular],
            },
            "results": rows,
            "best_location": {str(b): self.best_location(b) for b in self.branches},
            "restores_all": {str(b): self.restores_all(b) for b in self.branches},
            "ranking": {str(b): self.ranking(b) for b in self.branches},
            "ties": {str(b): [list(g) for g in self.ties(b)] for b in self.branches},
            "timing": dict(self.timing),
        }


def location_table(study, branch):
    """The ranking of one branch's backup locations as a text table, best first.

    One row per location, in the order of :meth:`StudyResult.ranking`: its rank (``2=`` marks
    locations tied by the tie rule, ordered by name), how many of the ``K`` cases its
    ``s_opt`` restores, ``log w_opt / K`` (eq. 20 per case), the worst ratio ``min f_opt``,
    the unit of the ratios and the number of cases no axis at the location restores. A last
    line says so when no location restores every case of the branch.

    Parameters
    ----------
    study : StudyResult
        A study (:func:`run_study`).
    branch : int
        0-based branch that was studied.

    Returns
    -------
    str

    Examples
    --------
    >>> study = run_study([EXAMPLE_POSE], locations=[LOCATION_A])
    >>> print(location_table(study, 0))
    rank  location          restored   log w_opt/K   min f_opt   unit   unrestorable cases
    1     A                      2/2        +0.052      0.9150   1          0
    """
    if not isinstance(study, StudyResult):
        raise ValueError(f"study must be a StudyResult, got {type(study).__name__}")
    order, groups = study._ranked(branch)
    rank = {}
    for g in groups:
        first = 1 + len(rank)
        for name in g:
            rank[name] = f"{first}=" if len(g) > 1 else f"{first}"
    lines = [
        "rank  location          restored   log w_opt/K   min f_opt   unit   unrestorable cases"
    ]
    for name in order:
        r = study.results[branch, name]
        score = r.log_w_opt / r.cases.K
        score = "-inf" if not np.isfinite(score) else f"{score:+.3f}"
        restored = f"{r.n_restored}/{r.cases.K}"
        lines.append(
            f"{rank[name]:5s} {name:16s} {restored:>9s}  {score:>12s}   {r.min_f_opt:9.4f}   "
            f"{r.unit:4s}   {r.n_unrestorable:5d}"
        )
    if not study.restores_all(branch):
        lines.append(f"no location restores every case of branch {branch}")
    return "\n".join(lines)


def _finite_or_none(x):
    x = float(x)
    return x if math.isfinite(x) else None


def study_location(model, poses, branch, location=LOCATION_A, J=None, design_pose=None):
    """Build and combine the failure cases of one branch and location.

    Parameters
    ----------
    model : ParallelManipulator
    poses : array_like, shape (c_t, 6)
    branch : int
    location : BackupLocation, optional
    J : array_like, shape (c_t, 3, 6, 6), optional
        Branch Jacobians, if already computed.
    design_pose : array_like, shape (6,), optional

    Returns
    -------
    LocationResult
    """
    t0 = time.perf_counter()
    cases = failure_cases(model, poses, branch, location, design_pose, J)
    restorable, combined = _combine_cases(cases.B, cases.d)
    return LocationResult(branch, location, cases, combined, restorable, time.perf_counter() - t0)


def _combine_cases(B, d):
    """The restorable cases (a mask, by the zero-row rule) and their combination (or None)."""
    restorable = ~zero_rows(B)
    combined = None
    if restorable.any():
        Br, dr = B[restorable], d[restorable]
        combined = combine(Br, dr, chunk_entries=CHUNK_COLUMNS * Br.shape[0])
    return restorable, combined


def _own_peak_kb():
    """This process's peak resident memory (``VmHWM``) in kB, NaN where ``/proc`` is missing."""
    try:
        with open("/proc/self/status", encoding="ascii") as fh:
            return float(next(line.split()[1] for line in fh if line.startswith("VmHWM:")))
    except (OSError, StopIteration, ValueError):
        return float("nan")


def _pair_worker(Jb, active, p, R, backup_type):
    """One (branch, location) pair in a worker process: its cases and their combination.

    Returns ``B``, ``d``, the restorable mask, the :class:`CombineResult` (or None), the
    warnings raised (re-raised by the caller), the seconds spent, the process id and its peak
    memory in kB.
    """
    t0 = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        B, d = _branch_cases(Jb, active, p, R, backup_type)
        restorable, combined = _combine_cases(B, d)
    raised = [(w.category, str(w.message)) for w in caught]
    return B, d, restorable, combined, raised, time.perf_counter() - t0, os.getpid(), _own_peak_kb()


#: Poses times (branch, location) pairs from which :func:`run_study` spreads the pairs over
#: worker processes by default (below it, starting the workers costs more than they save).
PARALLEL_FROM = 200_000


def usable_cpus():
    """The processors this process may run on (at least 1)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - platforms without sched_getaffinity
        return max(1, os.cpu_count() or 1)


def _check_workers(workers, c_t, n_pairs):
    if workers is None:
        if c_t * n_pairs < PARALLEL_FROM:
            return 1
        return max(1, min(usable_cpus(), n_pairs))
    if isinstance(workers, bool) or not isinstance(workers, int | np.integer) or workers < 1:
        raise ValueError(f"workers must be a positive integer or None, got {workers!r}")
    return int(min(workers, n_pairs))


def run_study(
    poses,
    model=None,
    branches=None,
    locations=None,
    design_pose=None,
    progress=False,
    keep_near_singular=False,
    cond_max=COND_MAX,
    workers=None,
):
    """The design study over poses, branches and backup locations.

    Poses whose condition number (of a studied branch Jacobian or of ``J_a``, see
    :func:`pose_conditions`) exceeds ``cond_max`` are nearly singular: they are excluded by
    default, and counted in :attr:`StudyResult.near_singular` (see :data:`COND_MAX` for why
    one such pose can dominate ``log w``).

    Parameters
    ----------
    poses : array_like, shape (c_t, 6)
        Task poses; every branch must reach each without a singularity.
    model : ParallelManipulator, optional
        The example manipulator if omitted.
    branches : sequence of int, optional
        0-based branches to study, distinct (every branch of the model if omitted).
    locations : sequence of BackupLocation, optional
        The model's ``backup_locations`` if omitted (for the example
        :func:`~ftjam.model.default_backup_locations`).
    design_pose : array_like, shape (6,), optional
        The pose ``c_0`` of eq. (9) (the model's home pose if omitted).
    progress : bool, optional
        Show a progress bar on standard error (only where it is a terminal).
    keep_near_singular : bool, optional
        Study the nearly singular poses too (they are still counted).
    cond_max : float, optional
        The threshold of the condition number (:data:`COND_MAX`).
    workers : int, optional
        Processes that build and combine the failure cases of the (branch, location) pairs
        at once. By default one per usable processor (:func:`usable_cpus`) when the poses
        times the pairs reach :data:`PARALLEL_FROM`, else 1 (this process only). The result
        does not depend on it beyond the last bit: each pair is computed by the same
        functions whichever process runs it, and the decisions (senses, ties, restored cases,
        ranking) are the same (tested); warnings raised in a worker are raised again here.

    Returns
    -------
    StudyResult

    Raises
    ------
    ValueError
        If a pose is unreachable or singular, or every pose is nearly singular and none is
        kept.

    Examples
    --------
    >>> res = run_study([EXAMPLE_POSE], branches=[0], locations=[LOCATION_A])
    >>> r = res.results[0, "A"]
    >>> np.round(r.f_opt, 3), res.best_location(0)  # the paper prints 0.915 and 1.214
    (array([0.915, 1.213]), 'A')
    """
    t0 = time.perf_counter()
    model = example_manipulator() if model is None else model
    if not isinstance(model, ParallelManipulator):
        raise ValueError(f"model must be a ParallelManipulator, got {type(model).__name__}")
    poses = check_array(poses, "poses", shape=(None, 6))
    branches = range(model.n_branches) if branches is None else branches
    try:
        branches = list(branches)
    except TypeError as exc:
        raise ValueError(f"branches must be a sequence of indices, got {branches!r}") from exc
    branches = [check_index(b, model.n_branches, "branch", of="branches") for b in branches]
    if not branches:
        raise ValueError("branches must name at least one branch")
    if len(set(branches)) != len(branches):
        raise ValueError(f"branches must not repeat a branch, got {branches}")
    locations = model.backup_locations if locations is None else locations
    try:
        locations = list(locations)
    except TypeError as exc:
        raise ValueError(f"locations must be a sequence, got {locations!r}") from exc
    if not locations:
        raise ValueError("locations must name at least one backup location")
    for k, loc in enumerate(locations):
        if not isinstance(loc, BackupLocation):
            raise ValueError(
                f"locations[{k}] must be a BackupLocation (e.g. ftjam.model.LOCATION_A), got "
                f"{type(loc).__name__} {loc!r}"
            )
    names = [loc.name for loc in locations]
    if len(set(names)) != len(names):
        raise ValueError(f"locations must have distinct names, got {names}")
    cond_max = float(cond_max)
    if not cond_max > 1.0:
        raise ValueError(f"cond_max must be a number above 1, got {cond_max!r}")
    J = model.branch_jacobians(poses)
    near = np.flatnonzero(pose_conditions(model, poses, branches, J) > cond_max)
    if near.size and not keep_near_singular:
        if near.size == poses.shape[0]:
            raise ValueError(
                f"every one of the {poses.shape[0]} poses is nearly singular (condition number "
                f"above cond_max = {cond_max:g}); choose poses farther from the singularities or "
                "keep them with keep_near_singular=True"
            )
        keep = np.ones(poses.shape[0], dtype=bool)
        keep[near] = False
        poses, J = poses[keep], J[keep]
    t1 = time.perf_counter()
    pairs = [(b, loc) for b in branches for loc in locations]
    workers = _check_workers(workers, poses.shape[0], len(pairs))
    show = progress and poses.shape[0] * len(pairs) >= 20_000
    if workers == 1:
        results = {}
        for b, loc in _progress(pairs, show):
            results[b, loc.name] = study_location(model, poses, b, loc, J, design_pose)
        peaks = {}
    else:
        results, peaks = _study_pairs_in_workers(model, poses, J, pairs, design_pose, workers, show)
    t2 = time.perf_counter()
    timing = {"jacobians": t1 - t0, "cases_and_combine": t2 - t1, "total": t2 - t0}
    timing["workers"] = workers
    timing["worker_peak_mb"] = sum(peaks.values()) / 1024.0
    return StudyResult(
        poses=poses,
        results=results,
        timing=timing,
        near_singular=near,
        kept_near_singular=bool(keep_near_singular),
        cond_max=cond_max,
        model_name=model.name,
    )


def _study_pairs_in_workers(model, poses, J, pairs, design_pose, workers, show):
    """The pairs of :func:`run_study` over ``workers`` spawned processes, in order.

    This process computes each pair's backup geometry (``p_r``, ``R_r``: forward kinematics,
    which needs the model's inverse kinematics of the poses) and sends it with the branch's
    Jacobians; a worker builds the cases and combines them (:func:`_pair_worker`). Returns the
    results and each worker's peak memory in kB.
    """
    context = multiprocessing.get_context("spawn")
    results, peaks, jobs = {}, {}, []
    with ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
        for b, loc in pairs:
            g0 = time.perf_counter()
            p, R = loc.p_r_and_R_r(model, poses, design_pose, b)
            geometry = time.perf_counter() - g0
            args = (J[:, b], model.active[b], p, R, loc.type)
            jobs.append((b, loc, geometry, pool.submit(_pair_worker, *args)))
        for b, loc, geometry, job in _progress(jobs, show):
            B, d, restorable, combined, raised, seconds, pid, peak = job.result()
            for category, message in raised:
                warnings.warn(message, category, stacklevel=3)
            peaks[pid] = (
                max(peaks.get(pid, 0.0), peak) if np.isfinite(peak) else peaks.get(pid, 0.0)
            )
            cases = _failure_cases_of(model, b, loc, B, d, poses.shape[0])
            results[b, loc.name] = LocationResult(
                b, loc, cases, combined, restorable, geometry + seconds
            )
    return results, peaks


#: Bytes per task pose the study holds at its peak, beyond the interpreter: a part for the
#: poses, their Jacobians and the sampling, and a part per (branch, location) pair for its
#: failure cases and results. About 1.3 times what ``tracemalloc`` measures at 1,000 and 4,000
#: poses (``tests/test_study.py`` checks that the estimate stays above the measured peak).
STUDY_BYTES_PER_POSE = 23_000
#: Bytes per task pose and per (branch, location) pair studied: see :data:`STUDY_BYTES_PER_POSE`.
STUDY_BYTES_PER_POSE_AND_PAIR = 400


def study_memory(c_t, n_pairs):
    """Estimated peak memory of :func:`run_study` (with the sampling of its poses), in bytes.

    .. math::

        M \\approx c_t \\, (m_0 + m_1 \\, n_{\\text{pairs}})

    with :data:`STUDY_BYTES_PER_POSE` ``m_0`` and :data:`STUDY_BYTES_PER_POSE_AND_PAIR` ``m_1``.

    Parameters
    ----------
    c_t : int
        Number of task poses (at least 1).
    n_pairs : int
        Number of (branch, backup location) pairs studied (at least 1; 3 branches times 6
        candidate locations by default).

    Returns
    -------
    int
        Bytes.

    Examples
    --------
    >>> study_memory(10_000, 18) / 1e6  # megabytes
    302.0
    """
    c_t, n_pairs = check_count(c_t, "c_t"), check_count(n_pairs, "n_pairs")
    return c_t * (STUDY_BYTES_PER_POSE + STUDY_BYTES_PER_POSE_AND_PAIR * n_pairs)


def _progress(items, show):
    if not show:
        return items
    from tqdm import tqdm

    return tqdm(items, desc="study", unit="location", file=sys.stderr, disable=None)
