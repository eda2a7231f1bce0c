r"""The certified searches over the sphere: branch and bound on geodesic triangles.

:func:`global_max_method` (the maximum of ``log w``) and :func:`max_min_method` (the axis of
the largest worst-case ratio) share one branch and bound, with the bounds of
``ftjam.maxmin._bounds``, the refinements of ``ftjam.maxmin._refine`` and the tie rule of
:mod:`ftjam.checks` for mirror twins (the notes of :mod:`ftjam.methods`).
"""

from __future__ import annotations

import time

import numpy as np

from ..checks import TOL, canonical_axis, check_cases, choose_axis
from ._bounds import (
    hemisphere_triangles,
    log_weight_bounds,
    subdivide_triangles,
    triangle_caps,
    worst_ratio_bounds,
)
from ._objectives import _result, _unit
from ._refine import refine_log_weight, refine_worst_ratio

__all__ = ["global_max_method", "max_min_method"]


#: Largest number of connected regions of the triangles left open at the end of a branch and
#: bound that are refined to look for tied optima (each region holds at least one triangle
#: whose bound reaches the best value within the tie tolerance).
MAX_TIE_REGIONS = 16


def _tie_margin(value):
    """The absolute tie tolerance of a score (:func:`ftjam.checks.tied_with_best`)."""
    return TOL * max(1.0, abs(value)) if np.isfinite(value) else 0.0


def _open_regions(C, rho, val):
    """Start points of the connected regions of open triangles, best centre first.

    Single linkage: two triangles are in one region when their centres are closer than a
    linking distance, first a little more than two cap radii (neighbours), multiplied by four
    until at most :data:`MAX_TIE_REGIONS` regions are left, so that the fragments around one
    optimum merge before distinct optima do. Returns the centre of each region's best
    triangle, ordered by that centre's value (ties by position in ``C``).
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    n = C.shape[0]
    if n == 0:
        return np.zeros((0, 3))
    tree = cKDTree(C)
    radius = 2.2 * float(rho.max())
    while True:
        pairs = tree.query_pairs(r=radius, output_type="ndarray")
        graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
        count, label = connected_components(graph, directed=False)
        if count <= MAX_TIE_REGIONS or radius >= 2.0:
            break
        radius *= 4.0
    starts = []
    for comp in range(count):
        members = np.flatnonzero((label == comp) & np.isfinite(val))
        if members.size:
            m = members[np.argmax(val[members])]
            starts.append((-float(val[m]), int(m)))
    starts.sort()
    return C[[m for _, m in starts[:MAX_TIE_REGIONS]]]


def _branch_and_bound(B, d, bounds, refine, seeds, level, gap_tol, relative, max_entries, starts):
    """Maximize an objective over the sphere by branch and bound; see the module notes.

    Returns the tied optima (the tie rule of :mod:`ftjam.checks`; the chosen one first), the
    certified upper bound and the search's statistics.
    """
    K = B.shape[0]
    found_s, found_v = [], []
    cells = set()

    def try_start(s0):
        s, v = refine(B, d, s0)
        found_s.append(np.asarray(s, dtype=float))
        found_v.append(float(v))

    for s in seeds:
        try_start(s)
    T = hemisphere_triangles(level)
    entries, rounds, evaluated = 0, 0, 0
    upper = np.inf
    while True:
        C, rho = triangle_caps(T)
        val, ub = bounds(B, d, C, rho)
        entries += K * C.shape[0]
        evaluated += C.shape[0]
        rounds += 1
        finite = np.flatnonzero(np.isfinite(val))
        tried = 0
        for m in finite[np.argsort(-val[finite], kind="stable")]:
            cell = np.signbit(B @ C[m]).tobytes()  # one refinement per cell: its optimum
            if cell in cells:
                continue
            cells.add(cell)
            try_start(C[m])
            tried += 1
            if tried >= starts:
                break
        best = max(found_v, default=-np.inf)
        # keep what may hold a value tied with the best, not only what may beat it
        keep = ub >= best - _tie_margin(best)
        T, C, rho, val, ub = T[keep], C[keep], rho[keep], val[keep], ub[keep]
        upper = float(ub.max()) if ub.size else best
        tol = gap_tol * max(abs(best), 1.0) if relative else gap_tol
        if not ub.size or upper - best <= tol or entries + 4 * K * T.shape[0] > max_entries:
            break
        T = subdivide_triangles(T)
    # Tied optima elsewhere on the sphere (a mirror twin): refine once in each open region.
    regions = _open_regions(C, rho, val)
    for c in regions:
        cell = np.signbit(B @ c).tobytes()
        if cell not in cells:
            cells.add(cell)
            try_start(c)
    best = max(found_v, default=-np.inf)
    if found_s and np.isfinite(best):
        alternatives = choose_axis(np.array(found_s), np.array(found_v))
    else:  # every candidate had a zero ratio: fall back to the best centre
        alternatives = canonical_axis(C[int(np.argmax(val))] if C.size else [0, 0, 1.0])[None]
    details = {
        "rounds": rounds,
        "triangles": evaluated,
        "entries": entries,
        "open_triangles": int(T.shape[0]),
        "open_regions": int(regions.shape[0]),
    }
    return alternatives, max(upper, best), details


def _search(name, B, d, bounds, refine, seeds, level, gap_tol, relative, max_entries, starts):
    """The cases and seeds checked, the branch and bound run and timed: a ``MethodResult``.

    The body of :func:`global_max_method` and :func:`max_min_method`, which differ only in the
    objective's bounds, its refinement and whether ``gap_tol`` is relative.
    """
    t0 = time.perf_counter()
    B, d = check_cases(B, d)
    seeds = [_unit(s, "seeds") for s in seeds]
    alts, upper, details = _branch_and_bound(
        B, d, bounds, refine, seeds, level, gap_tol, relative, max_entries, starts
    )
    return _result(
        name, B, d, alts[0], t0, upper_bound=upper, details=details, alternatives=tuple(alts)
    )


def global_max_method(B, d, seeds=(), level=4, gap_tol=1e-6, max_entries=5 * 10**8, starts=4):
    r"""The global maximum of ``log w(s)`` over the unit sphere, with a certified gap.

    .. math::

        \mathbf{s}^* = \arg\max_{\|\mathbf{s}\| = 1} \sum_g \log\frac{|B_g\,\mathbf{s}|}{d_g}

    Branch and bound over geodesic triangles (module notes), Newton refinement
    (:func:`refine_log_weight`) from the best triangle centres of each round and from
    ``seeds``.

    Parameters
    ----------
    B : array_like, shape (K, 3)
    d : array_like, shape (K,)
    seeds : sequence of array_like, shape (3,), optional
        Axes to refine as well (for instance the other methods' answers).
    level : int, optional
        Subdivisions of the starting icosahedron.
    gap_tol : float, optional
        Stop when the certified gap is at most ``gap_tol`` (absolute, in ``log w``).
    max_entries : int, optional
        Budget of ``(case, candidate)`` evaluations.
    starts : int, optional
        Newton starts per round.

    Returns
    -------
    MethodResult
        ``upper_bound`` bounds ``log w`` over the whole sphere; ``gap = upper_bound - log_w``.

    Examples
    --------
    >>> B = np.array([[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]])
    >>> r = global_max_method(B, np.ones(3))
    >>> np.round(np.abs(r.axis), 6), round(r.log_w, 6), bool(r.gap <= 1e-6)
    (array([0.57735, 0.57735, 0.57735]), -1.647918, True)
    """
    return _search(
        "global_max", B, d, log_weight_bounds, refine_log_weight, seeds, level, gap_tol, False,
        max_entries, starts,
    )  # fmt: skip


def max_min_method(B, d, seeds=(), level=4, gap_tol=1e-6, max_entries=5 * 10**8, starts=4):
    r"""The axis that maximizes the worst-case ratio, with a certified upper bound.

    .. math::

        \mathbf{s}^* = \arg\max_{\|\mathbf{s}\| = 1}\ \min_g \frac{|B_g\,\mathbf{s}|}{d_g}

    Branch and bound over geodesic triangles with :func:`worst_ratio_bounds`, exact
    refinement in a cell by :func:`refine_worst_ratio`.

    Parameters
    ----------
    B, d, seeds, level, max_entries, starts
        As for :func:`global_max_method`.
    gap_tol : float, optional
        Stop when the certified gap is at most ``gap_tol`` times the best worst-case ratio.

    Returns
    -------
    MethodResult
        ``upper_bound`` bounds the worst-case ratio over the sphere.

    Examples
    --------
    >>> r = max_min_method(np.eye(3), np.ones(3))
    >>> round(r.min_f, 6), bool(r.gap <= 1e-6)
    (0.57735, True)
    """
    return _search(
        "max_min", B, d, worst_ratio_bounds, refine_worst_ratio, seeds, level, gap_tol, True,
        max_entries, starts,
    )  # fmt: skip
