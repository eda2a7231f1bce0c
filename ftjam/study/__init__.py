r"""Workspace-scale design study: every branch, active joint, pose and backup location at once.

The paper's method is meant for a manipulator that must be fault tolerant "in a workspace
represented by a large number of poses". This module runs it at that scale:

1. **Poses.** ``c_t`` task poses, sampled with a seed from the workspace box of the model's
   description (:data:`DEFAULT_WORKSPACE` around the example pose for the paper's example;
   only poses that every branch reaches without a singularity are kept, by the model's
   reachability mask) or read from a CSV file (:func:`read_poses`). Poses whose branch
   Jacobians or ``J_a`` are nearly singular (:data:`COND_MAX`, on the condition numbers of
   the unit-free Jacobians of :func:`pose_conditions`: twist rows ``[omega; v / L]``,
   prismatic columns times ``L``, with ``L`` the model's ``length_scale``, so the same
   manipulator in millimetres leaves out the same poses) are left out and counted.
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
4. **Restored, marginal, unrestorable.** Each case at ``s_opt`` is classified by
   :class:`ftjam.failure.RestorationRule`: *unrestorable* when its ratio is zero within the
   description's precision (six significant digits unless it says otherwise), *restored*
   when the backup turns at most ``max_speed_ratio`` times the jammed joint's rate and
   carries at most ``max_torque_ratio`` times its torque (eq. 23 of "After the jam"; unit-free
   ratios), *marginal* when restored outside that band.
5. **Ranking.** Per branch, by the number of cases restored within the band, then restored or
   marginal, then the unit-free ``log w_opt`` (eq. 20, every ratio divided by ``L^e``; the
   raw ``log w_opt`` order when the ratios have one unit): the larger, the better the backup
   at that location serves every case. The result says when no location restores every case
   within the band (:meth:`StudyResult.restores_all`) and states its ranking rule
   (:meth:`StudyResult.ranking_rule`).

It runs on any :class:`~ftjam.kinematics.ParallelManipulator` (a catalogue entry or a
description file); every branch, active joint (revolute or prismatic) and backup location of
the description. Command line (:mod:`ftjam.cli.study`): ``python -m ftjam study --model
NAME_OR_FILE --poses N --seed S [--poses-file F] [--locations L ...] [--max-speed-ratio X]
[--max-torque-ratio Y] [--jams 2] [--json]``.

**Two jams at once** (:func:`run_pair_study`, ``study --jams 2``): every pair of active joints,
in one branch (two backups there, at every unordered pair of the locations, the same one twice
included: the ratio of 2 x 2 determinants of :func:`ftjam.failure.jams_ratio`, combined over
the poses by :func:`ftjam.combination.combine_pair`) and across branches (the product of the two
single ratios, whose combination is each branch's own ``s_opt``), classified by the same
restoration rule for two columns; the study says which pairs no location pair restores
(:func:`across_pair` and :func:`branch_pair` derive the product, the rule and the band).
"""

from __future__ import annotations

from .. import poses as _poses
from ..failure import batched_backup_rows, batched_constraint_wrenches  # importable here too
from ..poses import Workspace, read_poses, sample_poses  # their home: ftjam.poses
from ..workers import usable_cpus  # noqa: F401 (its old path; home: ftjam.workers)
from ._cases import (
    CHUNK_COLUMNS,
    COND_MAX,
    FailureCases,
    failure_cases,
    pose_conditions,
)
from ._pair_study import PAIR_SCORE_HEADER, PairStudyResult, pair_table, run_pair_study
from ._pairs import (
    JAM_COUNTS,
    PAIR_MAX_CELLS,
    PairResult,
    across_pair,
    branch_pair,
    joint_pairs,
    location_pairs,
    pair_unit,
    rank_pairs,
)
from ._results import (
    SCORE_HEADER,
    LocationResult,
    StudyResult,
    format_number,
    location_table,
)
from ._run import (
    PARALLEL_FROM,
    STUDY_BYTES_PER_POSE,
    STUDY_BYTES_PER_POSE_AND_PAIR,
    run_study,
    study_location,
    study_memory,
)

#: Column names of a pose, in order (angles in degrees, lengths in metres).
POSE_COLUMNS = _poses.POSE_COLUMNS

#: The default workspace of the study, the example's box (what it samples, in words:
#: :data:`ftjam.model.EXAMPLE_WORKSPACE_TEXT`; the example pose has ``p_z = 0.416``). Nearly
#: every pose of this box is reachable.
DEFAULT_WORKSPACE = _poses.DEFAULT_WORKSPACE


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
    "SCORE_HEADER",
    "location_table",
    "format_number",
    "study_location",
    "run_study",
    "PARALLEL_FROM",
    "STUDY_BYTES_PER_POSE",
    "STUDY_BYTES_PER_POSE_AND_PAIR",
    "study_memory",
    "JAM_COUNTS",
    "PAIR_MAX_CELLS",
    "PairResult",
    "joint_pairs",
    "location_pairs",
    "pair_unit",
    "across_pair",
    "branch_pair",
    "rank_pairs",
    "PairStudyResult",
    "run_pair_study",
    "pair_table",
    "PAIR_SCORE_HEADER",
]
