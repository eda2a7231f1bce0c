r"""One failure case: constraint wrench, backup row ``B``, optimal axis and the ratio of eq. (12).

Equations (7)-(12). A *failure case* is the jam of one active joint ``j`` of one branch at one
pose, seen from one backup location. All that the combination of eqs. (13)-(20) needs from it is
the pair ``(B, d)``:

* ``B = N^T C(p_r) R_r`` (eq. 10), a row in R^3, and
* ``d = |N^T c_j|``, the projection of the jammed joint's column on the constraint wrench,

because by the branch identity (proved in the book) the ratio of eq. (12) for any unit backup
axis ``a`` is ``|B a| / d``. When a case counts as restored, for a designer, is
:class:`RestorationRule`'s: the zero rule within the description's precision and the actuator
band, three classes (restored, marginal, unrestorable).

Several joints of one branch jammed at once (``k`` of them) leave a ``k``-dimensional space of
wrenches ``N`` (:func:`jam_wrenches`) and the ratio of eq. (12) becomes
``|det(N^T C_r)| / |det(N^T C_j)|`` (:func:`jams_ratio`, against the literal determinants
:func:`jams_ratio_det`); jams in several branches multiply (:func:`jams_ratio_branches`). For
two backups the determinant is the bilinear form ``s1^T M s2`` (:func:`jam_pair_matrix`) whose
optimum is the SVD of ``M`` (:func:`optimal_backup_pair`).
"""

from __future__ import annotations

from ._batched import (
    BACKUP_TYPES,
    batched_backup_rows,
    batched_constraint_wrenches,
    batched_failure_cases,
    batched_jammed_projections,
)
from ._case import (
    backup_row,
    constraint_wrench,
    failure_case,
    jammed_projection,
    optimal_backup_axis,
    relative_rotation,
)
from ._jams import (
    batched_jam_wrenches,
    batched_jammed_determinants,
    batched_jams_ratio,
    jam_wrenches,
    jammed_determinant,
    jams_ratio,
    jams_ratio_branches,
    jams_ratio_det,
)
from ._pairs import (
    BackupPair,
    batched_pair_cases,
    jam_pair_matrix,
    optimal_backup_pair,
    pair_ratios,
)
from ._ratios import (
    RATIO_UNITS,
    axis_ratio,
    axis_ratios,
    fault_tolerance_ratio,
    fault_tolerance_ratio_det,
    leg_force_ratio,
    log_weight,
    ratio_unit,
    zero_ratio,
)
from ._restoration import (
    CASE_CLASSES,
    MARGINAL,
    RESTORED,
    UNRESTORABLE,
    RestorationRule,
    class_counts,
    torque_ratios,
    unit_free_ratios,
)

__all__ = [
    "batched_constraint_wrenches",
    "batched_jammed_projections",
    "batched_backup_rows",
    "batched_failure_cases",
    "BACKUP_TYPES",
    "constraint_wrench",
    "relative_rotation",
    "backup_row",
    "optimal_backup_axis",
    "jammed_projection",
    "failure_case",
    "zero_ratio",
    "axis_ratio",
    "axis_ratios",
    "log_weight",
    "fault_tolerance_ratio",
    "fault_tolerance_ratio_det",
    "RATIO_UNITS",
    "ratio_unit",
    "leg_force_ratio",
    "CASE_CLASSES",
    "UNRESTORABLE",
    "MARGINAL",
    "RESTORED",
    "class_counts",
    "RestorationRule",
    "unit_free_ratios",
    "torque_ratios",
    "jam_wrenches",
    "batched_jam_wrenches",
    "jammed_determinant",
    "batched_jammed_determinants",
    "jams_ratio",
    "batched_jams_ratio",
    "jams_ratio_det",
    "jams_ratio_branches",
    "jam_pair_matrix",
    "batched_pair_cases",
    "pair_ratios",
    "BackupPair",
    "optimal_backup_pair",
]
