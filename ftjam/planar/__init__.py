r"""The method in the plane (``m = 3``): force lines, ratios of distances, and the best location.

A planar platform has twists ``[omega_z; v_x; v_y]`` (``v`` the velocity of the platform point
P) and every revolute joint has its axis normal to the plane. Eqs. (1)-(7) and (12) hold as they
are with 3x3 branch Jacobians (the core functions accept them); what changes is the design
variable. The backup's axis is fixed (``e_z``), so eqs. (8)-(11) have nothing to choose: the
unknown is the backup's **location** ``A_r``.

The constraint wrench ``N = [n_z; F_x; F_y]`` of a jammed planar branch is a force ``F`` along a
line (its moment about P is ``n_z``). The backup column ``c_r = [1; -p_y; p_x]``,
``p = P - A_r``, gives

.. math::

    N^T \mathbf{c}_r(A_r) = (X - A_r) \times F = \mathbf{w}\cdot A_r + b,
    \qquad \mathbf{w} = (-F_y, F_x),\quad b = n_z - F_x P_y + F_y P_x ,

the moment of the force about the backup's centre (``X`` any point of the line; ``a x b`` is
``a_x b_y - a_y b_x``). So the ratio of eq. (12) is affine in ``A_r`` inside an absolute value
and is a ratio of distances to the force line:

.. math::

    f(A_r) = \frac{|N^T\mathbf{c}_r(A_r)|}{|N^T\mathbf{c}_j|}
    = \frac{\operatorname{dist}(A_r, \ell)}{\operatorname{dist}(A_j, \ell)} .

For many failure cases ``k`` (jams and poses) the product of ratios, eq. (16)/(20), has the log
``sum_k log|w_k . A_r + b_k| - log d_k``: concave in each cell of the arrangement of the force
lines, so :func:`best_location` maximizes it over a convex region cell by cell, each cell a
convex problem solved to a certified gap.

A backup on the fixed base keeps its world location ``A_r`` at every pose; that is the case
treated here (``R_r`` of eq. (9) is the identity).
"""

from __future__ import annotations

# The package's parts, imported one way: _lines (one case: force lines, distances, the ratio)
# <- _location (many cases: the certified location search) and _robot (the planar 3-RRR).
from ._lines import (
    cross2,
    force_line,
    force_line_distance,
    planar_backup_affine,
    planar_failure_case,
    planar_ratio,
)
from ._location import (
    CellOptimum,
    PlanarLocationResult,
    arrangement_cells,
    best_location,
    best_location_single,
    box_region,
    check_planar_cases,
    log_ratio_product,
)
from ._robot import Planar3RRR

__all__ = [
    "cross2",
    "force_line",
    "force_line_distance",
    "planar_backup_affine",
    "planar_failure_case",
    "planar_ratio",
    "check_planar_cases",
    "log_ratio_product",
    "box_region",
    "best_location_single",
    "arrangement_cells",
    "CellOptimum",
    "PlanarLocationResult",
    "best_location",
    "Planar3RRR",
]
