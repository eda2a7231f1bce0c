r"""Combining many failure cases into one backup axis, eqs. (13)-(20).

A branch with ``n_ia`` active joints, studied at ``c_t`` poses, has ``K = n_ia * c_t`` failure
cases. Case ``g`` is given by its row ``B[g]`` (eq. 10) and ``d[g] = |N_g^T c_j|``, so that the
ratio of eq. (12) for a unit axis ``s`` is ``f_g(s) = |B[g] . s| / d[g]``.

Numerics
--------
* Weights (eq. 16) are products of ``K`` ratios; for large ``K`` they under- or overflow, so the
  module works with ``log w``. Only ratios of weights matter for the SVD of eq. (17).
* ``G`` (eq. 15) is never needed whole: ``log w_k = sum_g log|cos(s_g, s_k)| + sum_g log f_g``
  is accumulated over chunks of columns.
* A ratio ``f_{g,k}`` counts as exactly zero when ``|cos(s_g, s_k)| <= TOL``, so rounding noise
  in an orthogonal pair cannot produce a tiny but "nonzero" weight.

Ties (the ``degenerate`` flag)
------------------------------
The sense choice after eq. (17) keeps, of ``+-s_k``, the sense with a non-negative product with
``u1(S_w)``. It is undetermined when (a) every weight is zero (``S_w = 0``), (b) the two largest
singular values of ``S_w`` are equal within ``TOL`` (``u1`` not unique), or (c) ``|u1 . s_k| <=
TOL`` for some ``k``. In each of these cases the paper's rule is: **a vector whose sense is
undetermined keeps the sense it was given** (the sense of ``B[g]``, which
:func:`~ftjam.failure.failure_case` fixes by the sign rule of
:func:`~ftjam.failure.constraint_wrench`), and ``degenerate`` is set. If the realigned vectors
sum to zero, the paper's ``s_opt`` falls back to ``u1`` (or, with ``u1`` undefined, to the axis
of largest weight, lowest index first among tied weights). This is the paper's ``s_opt``,
:attr:`CombineResult.paper_s_opt`, kept unchanged for the reproduction of Section 4.

Fragile realignments and the guarantee
--------------------------------------
The paper's choice of senses can be *fragile* without being a tie: when the two largest
singular values of ``S_w`` are close, or some ``|u1 . s_k|`` is small, within
:data:`~ftjam.checks.REALIGN_TOL` (relative), ``u1`` and with it the senses can swing under a
change of the inputs far below their accuracy. Near the paper's example (two mirror-image poses
a degree apart), two candidates that are the same axis up to sense then keep opposite senses and
cancel in eq. (18): the paper's ``s_opt`` restores none of the cases they came from.
:func:`combine` therefore returns, as ``s_opt``:

1. the paper's ``s_opt`` when its realignment is not fragile;
2. otherwise the **robust realignment**: the senses that are not fragile are kept, and the
   fragile candidates are taken in decreasing order of weight (weights within ``REALIGN_TOL``
   in index order) and each is given the sense that agrees with the resultant of the vectors
   already placed ("clustered towards the vectors with the highest weights", the paper's
   stated objective, without the SVD's fragile vote); a candidate orthogonal to that resultant
   within ``REALIGN_TOL`` keeps its given sense and the choice is listed in
   :attr:`CombineResult.ambiguous`, its other resolution in
   :attr:`CombineResult.alternatives`;
3. and, **the guarantee**: if the axis of 1-2 leaves a case unrestored (a ratio that is zero by
   the zero rule) while an axis exists that restores every case, that axis is returned
   instead: the best single-case axis when its weight is nonzero, else the max-min axis of the
   certified search (:func:`ftjam.methods.max_min_method`); ``fallback`` names it and
   ``reasons`` says why. Every field then describes that axis: ``f_opt``, ``log_w_opt`` and
   ``restores_all`` are its own (the zero rule of :func:`ftjam.failure.axis_ratios`),
   ``S_aligned`` holds the candidates turned towards it, ``ambiguous`` is empty and
   ``alternatives`` holds it alone. If no axis is found that restores every case, the result
   says so (``restores_all`` is false, a :class:`UserWarning` unless the search proved that
   none exists).

The zero rule: a ratio with ``|cos(B_g, s)| <= TOL`` is exactly 0 (the case is not restored).

Pruning (the exact pruned path)
-------------------------------
``combine(method="full")`` evaluates every entry of ``G``: ``K**2`` ratios. Eqs. (16)-(20)
need far less. Write ``log w_k = sum_g log|cos(u_g, s_k)| + sum_g log(|B_g| / d_g)`` with
``u_g = B_g / |B_g|``; then:

* ``S_w`` enters only through its SVD, and a column whose weight is below
  ``exp(-PRUNE_MARGIN) / K`` of the largest changes no sum of the SVD (nor of the weighted
  variant of eq. 18) in double precision: all such columns together weigh less than
  ``exp(-40) = 4.2e-18``, below half an ulp of the largest column, which is 1. Only the
  candidates within :data:`PRUNE_MARGIN` ``+ log K`` of the largest ``log w`` need their exact
  weights; the others' columns of ``S_w`` are set to 0.
* The realignment and eq. (18) sum the **unweighted** unit vectors of every case, with the sense
  given by ``u1 . s_k``: once ``u1`` is known, the paper's ``s_opt``, ``f_opt`` and
  ``log w_opt`` (eqs. 18-20), the fragility test and the guarantee's best single axis (the
  largest weight, exact) cost ``O(K)``.
* The robust realignment places the fragile candidates in decreasing order of weight, and that
  order needs their weights exactly. Two fragile weights more than ``2 REALIGN_TOL`` apart
  come in the order of their values whatever lies between them; only a fragile weight within
  that of another (*near-tied*, as mirror twins are) can share a group of weights within
  ``REALIGN_TOL`` with it, and that group is set by the run of weights, each within
  ``REALIGN_TOL`` of the next, that holds it: at most ``K`` steps, so within ``K REALIGN_TOL``
  above the near-tied weight (a candidate below it comes after it in the scan and cannot move
  it). The pruned path evaluates exactly the fragile candidates, then only the dropped ones
  whose upper bound reaches such a window and whose lower bound (the angular bound of each
  cell the plane ``s^perp`` misses) does not pass it, each left as soon as its partial sum
  falls below the window. So **a fragile candidate costs one column of ``G``** (``K``
  terms), a near-tied pair in addition the candidates whose weights may lie next to theirs
  (``pruning["order_candidates"]``), usually none; a fragile *gap* (the two largest singular
  values of ``S_w`` within ``REALIGN_TOL``) makes every candidate fragile, and the pruned path
  then evaluates every weight, at the full path's cost (still without a ``K x K`` array).
  ``pruning["kept_by_pruning"]`` counts the candidates the pruning kept, ``pruning["kept"]``
  all those evaluated exactly.
* Ties with the largest weight (:func:`~ftjam.checks.tied_with_best`: within ``TOL *
  max(1, |log w|)``) lie far inside the margin unless ``|log w|`` exceeds ``4e10``; should it,
  the candidates within the tie tolerance are evaluated too.
* **Cases on one line** (as the restorable cases of a location on the example's forearm, where
  every row ``B`` is the jam of one joint along one direction) tie every weight: no bound can
  prune them. With every unit row within ``theta`` of the line of ``s_0`` (``sin theta`` the
  largest ``|u_g x s_0|`` and the rounding), every term of every sum lies in ``[log(cos 2 theta
  - DOT_ROUNDING), 1e-15]`` and every log weight, as the kernel computes it, in an interval
  ``[lo, hi]``; when it is narrower than half the tie rule's tolerance (``TOL max(1, |log
  w|)``), every weight is tied with the largest whatever the rounding. The pruned path then
  evaluates candidate 0 (the tie rule's pick) exactly, gives every other candidate the bound
  ``hi``, and weighs every column of ``S_w`` (and of the weighted sum) alike: ``K`` terms.
  The SVD sees columns that differ from the full path's by their weights, all within
  ``hi - lo`` (``pruning["line_width"]``) of one another, and the senses, ``s_opt``,
  ``f_opt``, ``log w_opt``, the flags and the tie rule's pick are the full path's
  (``pruning["line"]``).
* Upper bounds of ``log w_k`` are cheap. The candidates are grouped into cells of a cube map of
  lines (each face of the cube, a ``grid x grid`` division of its members' range in gnomonic
  coordinates); a cell has ``n`` members, a centre ``c`` (their normalized mean) and an angular
  radius ``rho``. If the plane ``s^perp`` misses the cell's cap (``|c . s| > sin rho``), every
  ``u_g . s`` of the cell has one sign, ``log|x . s|`` is concave there, and with
  ``x_g = u_g / (u_g . c)`` Jensen's inequality gives

  .. math::

      \sum_{g \in \text{cell}} \log|\mathbf{u}_g\cdot\mathbf{s}| \le L + n\log|\mathbf{m}\cdot
      \mathbf{s}|,\qquad L = \sum_g \log(\mathbf{u}_g\cdot\mathbf{c}),\quad
      \mathbf{m} = \frac{1}{n}\sum_g \mathbf{x}_g ,

  tight to second order in ``rho``. A cell the plane cuts gives ``n log(|c . s| + 2 sin(rho /
  2))`` or, where cheap, its members' exact terms. For a whole cell of candidates (every ``s`` in
  a cap), the sum of Jensen's bounds is bounded again by its tangent plane (concave in ``s``
  once ``s`` is scaled onto the plane tangent at the cap's centre, as in
  :mod:`ftjam.methods`), and the pairs of cells that may hold perpendicular lines by the
  angular bound ``|u . s| <= cos(max(0, phi - rho_A - rho_B))``.

The pruned path (:func:`pruned_log_weights`) bounds every cell, visits the cells best bound
first, bounds their candidates one by one, and evaluates exactly, best bound first, each
candidate whose bound is within the margin of the largest exact ``log w`` found so far; the
rest are dropped. An exact evaluation goes through the full path's kernel, a few candidates
at a time, block of cases after block: a partial sum of ``log|cos|`` is itself an upper bound
of the whole (every term is at most a rounding above 0), so a candidate whose partial sum
falls below the margin is dropped there with that bound (``pruning["stopped"]``). A sum run
to the end is the full path's, the same operations in the same order (the cosines are
``s_0 u_0 + s_1 u_1 + s_2 u_2`` left to right, without the BLAS, whose threads also made the
kernel many times slower on a loaded machine and in worker processes), so
the largest ``log w``, its index and every column of ``S_w`` that is not 0 are the full path's,
the SVD sees the same matrix up to columns below half an ulp, and ``u1``,
the singular values, the tie and fragility decisions, the senses (the paper's and the robust
ones), the paper's and the returned ``s_opt``, the alternatives, the guarantee's fallback,
``f_opt``, ``log w_opt`` and the reasons are the same. The zero rule is the same (it
is part of the kernel): a candidate with a zero ratio is exactly ``-inf`` when evaluated, and
never dropped for being ``-inf`` otherwise (a dropped candidate's ``log_w`` is its finite
bound even when its weight is 0). When many candidates have nearly equal weights nothing can be
dropped (an all-equal set keeps every candidate; so does a single tight cluster of directions,
as the cases of a location whose restorable cases all lie on one line, and a cluster in one
plane keeps a sizeable fraction) and the pruned path costs what the full path costs; no
``K x K`` array is ever held (memory linear in ``K``). The bounds hold in exact arithmetic;
the rounding of the full path's cosines, at most 3.3 in ``log w`` up to ``K = 5 * 10**6``
(:data:`PRUNE_MARGIN`), is absorbed by the factor ``exp(3.3)`` between ``exp(-40)`` and half an
ulp.
The results say which path ran (``method``), which log weights are exact (``log_w_exact``;
the others hold their upper bounds, so ``log_w`` bounds the true weights everywhere) and how
much work it took (``pruning``).

Two backups for two jams (:func:`combine_pair`)
-----------------------------------------------
Two jams of one branch restored by two backups have at each pose the ratio
``|s1^T M_p s2| / d_p`` (:func:`ftjam.failure.jam_pair_matrix`); for a fixed ``s1`` the product
over the poses is the single-backup problem in ``s2`` with the rows ``M_p^T s1``, to which eqs.
(13)-(20) apply. :func:`combine_pair` alternates the two axes and certifies an upper bound of
``log w`` over every pair of axes by branch and bound over pairs of hemisphere triangles (the
bound and what it certifies are in its room's notes, ``ftjam.combination._pairs``).
"""

from __future__ import annotations

from ..checks import check_cases  # re-exported: ftjam.combination.check_cases keeps working
from ._alignment import (
    log_weight_opt,
    optimal_ratios,
    principal_direction,
    realign_axes,
    resultant_axis,
    weighted_axis_set,
)
from ._combine import (
    MAX_ALTERNATIVES,
    CombineResult,
    _fragile_order,  # noqa: F401
    _robust_senses,  # noqa: F401
    _weight_order,  # noqa: F401
    combine,
)
from ._pairs import PairCombination, combine_pair, pair_log_weight
from ._pruning import (
    ANGLE_SLACK,
    COMBINE_METHODS,
    DOT_ROUNDING,
    PRUNE_CELL_CASES,
    PRUNE_FROM_K,
    PRUNE_GRID_MAX,
    PRUNE_MARGIN,
    default_grid,
    pruned_log_weights,
)
from ._weights import (
    CHUNK_ENTRIES,  # noqa: F401
    axis_set,
    log_weights,
    ratio_matrix,
    single_case_ratios,
)

__all__ = [
    "PRUNE_MARGIN",
    "PRUNE_FROM_K",
    "PRUNE_GRID_MAX",
    "PRUNE_CELL_CASES",
    "DOT_ROUNDING",
    "ANGLE_SLACK",
    "COMBINE_METHODS",
    "CombineResult",
    "check_cases",
    "axis_set",
    "single_case_ratios",
    "ratio_matrix",
    "log_weights",
    "default_grid",
    "pruned_log_weights",
    "weighted_axis_set",
    "principal_direction",
    "realign_axes",
    "resultant_axis",
    "optimal_ratios",
    "log_weight_opt",
    "combine",
    "MAX_ALTERNATIVES",
    "PairCombination",
    "pair_log_weight",
    "combine_pair",
]
