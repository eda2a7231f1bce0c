r"""How good is the paper's answer? Other ways to choose the backup axis from the same cases.

Every method here takes the same failure cases ``(B, d)`` of one branch and location (eqs.
7-10; ``f_g(s) = |B_g . s| / d_g`` for a unit axis ``s``) and returns an axis, its log weight
``log w(s) = sum_g log f_g(s)`` (eq. 20 evaluated at ``s``), its worst-case ratio
``min_g f_g(s)`` and the wall time it took (:class:`MethodResult`):

``paper``
    Eqs. (13)-(18) literally: the resultant of the realigned single-case optima
    (:attr:`ftjam.combination.CombineResult.paper_s_opt`).
``robust``
    The library's combination (:func:`ftjam.combination.combine`): the paper's axis unless
    its realignment is fragile, with the guarantee that it restores every case when some axis
    does.
``weighted``
    The same with the weighted sum ``sum_k w_k s_k`` in eq. (18) (``combine(weighted=True)``).
``best_single``
    The single-case optimum ``s_k`` of largest weight ``w_k`` (eq. 16), found by
    :func:`ftjam.combination.pruned_log_weights`.

``global_max``
    The maximum of ``log w(s)`` over the whole unit sphere, by branch and bound on a geodesic
    triangulation, with local Newton refinement and a **certified gap** (below).
``max_min``
    The axis that maximizes the worst-case ratio ``min_g f_g(s)``, by the same branch and
    bound with an exact refinement inside each cell (a small quadratic programme).
``lagrange``
    Ref. [4]'s Lagrange-multiplier approach, through
    :func:`ftjam.symbolic.lagrange_backup_axis`, where it finishes within its time limit.

The first four need only the candidates within reach of the largest weight, so they take the
pruned path of :mod:`ftjam.combination` whatever ``K``: its axes, largest weight and index are
the full path's (see its module notes, "Pruning").

Certified bounds
----------------
The sphere is covered by spherical triangles (a subdivided icosahedron; since
``f_g(s) = f_g(-s)`` only the triangles that meet the upper hemisphere are needed). Each
triangle lies in the cap of angular radius ``rho`` about its normalized centroid ``c``. For
``s`` in that cap, ``|B_g . (s - c)| <= |B_g| 2 sin(rho/2)``, so

.. math::

    |B_g\,\mathbf{s}| \le \min\left(|B_g\,\mathbf{c}| + \|B_g\|\,2\sin\frac{\rho}{2},\;
    \|B_g\|\right).

That bounds every case whose great circle ``B_g . s = 0`` may cross the cap
(``|B_g . c| <= |B_g| sin rho``). For the other cases the sign of ``B_g . s`` is constant on
the cap and ``sum log|B_g . x|`` is concave on the cone over it; writing
``s = (s . c)(c + t)`` with ``t`` orthogonal to ``c`` and ``|t| <= tan rho``, the tangent-plane
inequality gives

.. math::

    \sum_{far} \log|B_g\,\mathbf{s}| \le \sum_{far}\log|B_g\,\mathbf{c}|
    + \left\|P_{\perp c}\sum_{far}\frac{B_g^T}{B_g\,\mathbf{c}}\right\|\tan\rho .

Triangles whose bound is below the best value found are discarded, the others are split in
four, until the largest remaining bound is within ``gap_tol`` of the best value or the
evaluation budget is spent. The global maximum then lies in ``[log_w, upper_bound]``. The
max-min bound uses the first inequality for every case.

Mirror twins and the tie rule
-----------------------------
Every axis returned is in the canonical sense of :func:`ftjam.checks.canonical_axis` (first
non-negligible component positive). A symmetric manipulator has tied optima: the paper's
example is mirror-symmetric about the plane of branch 1, so its max-min axis and its global
maximum each come as two mirror twins of equal value. The searches keep every triangle whose
bound is within the tie tolerance of the best value, refine once in each connected region of
the triangles left open at the end, and apply the tie rule of :mod:`ftjam.checks`
(:func:`~ftjam.checks.choose_axis`): the tied axes are listed in
:attr:`MethodResult.alternatives`, the chosen one first, so that the same axis is returned on
every machine whatever the order in which floating-point noise let the search find them.
"""

# The package's rooms: the certified searches live below the combination, in ftjam.maxmin (which
# does not import ftjam.combination); the methods that run the combination and the comparison
# live here, above it.
from ..maxmin import (
    MethodResult,
    global_max_method,
    hemisphere_triangles,
    log_weight_bounds,
    log_weight_of,
    max_min_method,
    refine_log_weight,
    refine_worst_ratio,
    subdivide_triangles,
    triangle_caps,
    worst_ratio_bounds,
    worst_ratio_of,
)
from ..maxmin._search import MAX_TIE_REGIONS  # noqa: F401  (its old path)
from ._combined import best_single_method, paper_method, robust_method, weighted_method
from ._comparison import METHODS, Comparison, compare_methods, lagrange_method

# Bound here with its doc comment, which the book's page of ftjam.methods reads from this file.

__all__ = [
    "METHODS",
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
    "paper_method",
    "robust_method",
    "weighted_method",
    "best_single_method",
    "global_max_method",
    "max_min_method",
    "lagrange_method",
    "Comparison",
    "compare_methods",
]
