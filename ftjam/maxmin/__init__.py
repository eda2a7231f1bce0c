r"""The certified searches over the sphere of axes: the max-min axis and the global maximum.

For the failure cases ``(B, d)`` of one branch and location (eqs. 7-10, ``f_g(s) =
|B_g . s| / d_g``), :func:`max_min_method` finds the axis that maximizes the worst-case ratio
``min_g f_g(s)`` and :func:`global_max_method` the maximum of ``log w(s) = sum_g log f_g(s)``,
each with a certified upper bound, by branch and bound on a geodesic triangulation of the
sphere. The derivation of the bounds and the tie rule for mirror twins are in the notes of
:mod:`ftjam.methods`, which compares these searches with the other ways to choose the axis and
re-exports every name of this package.

This package uses only the cases, the checks of :mod:`ftjam.checks` and NumPy/SciPy: it does not
import :mod:`ftjam.combination`, whose guarantee calls :func:`max_min_method`.

Its private rooms, re-exported here:

* ``_objectives``: :func:`log_weight_of`, :func:`worst_ratio_of` and
  :class:`~ftjam.methods.MethodResult`;
* ``_bounds``: the triangulation, its caps and the certified bounds over a cap;
* ``_refine``: the exact refinement inside one cell;
* ``_search``: the branch and bound, :func:`global_max_method` and
  :func:`max_min_method`.
"""

from ._bounds import (
    hemisphere_triangles,
    log_weight_bounds,
    subdivide_triangles,
    triangle_caps,
    worst_ratio_bounds,
)
from ._objectives import MethodResult, log_weight_of, worst_ratio_of
from ._refine import refine_log_weight, refine_worst_ratio
from ._search import global_max_method, max_min_method

__all__ = [
    "MethodResult",
    "log_weight_of",
    "worst_ratio_of",
    "hemisphere_triangles",
    "subdivide_triangles",
    "triangle_caps",
    "log_weight_bounds",
    "worst_ratio_bounds",
    "refine_log_weight",
    "refine_worst_ratio",
    "global_max_method",
    "max_min_method",
]
