"""The certified location search: many planar failure cases, one backup location, eqs. (16)-(20).

The log of the product of the ratios is concave in each cell of the arrangement of the force
lines (:func:`arrangement_cells`); :func:`best_location` maximizes it over a convex region
cell by cell, each cell's optimum with a certified upper bound. :func:`best_location_single`
is the exact answer for one case: a vertex of the region.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

from ..checks import (
    TOL,
    check_array,
    check_polygon,
    check_vector,
    lexicographic_largest,
    tied_with_best,
)
from ..combination import log_weight_opt
from ._lines import _check_points, cross2, planar_ratio

__all__ = [
    "check_planar_cases",
    "log_ratio_product",
    "box_region",
    "best_location_single",
    "arrangement_cells",
    "CellOptimum",
    "PlanarLocationResult",
    "best_location",
]

# The root of the derivative along an edge, in the edge's parameter t in [0, 1]: an absolute
# tolerance of 2**-64, the width of [0, 1] halved 64 times (with brentq's default relative
# tolerance, its smallest: four machine epsilons). At that tolerance Brent's method resolves
# the derivative down to its rounding noise, which can take as many steps as bisection (up to
# about 95 on random cases): it may take 200, and its estimate after them, still bracketed, is
# a candidate like any other (the cell's bound certifies the answer).
_EDGE_XTOL = 2.0**-64
_EDGE_MAXITER = 200


def check_planar_cases(W, b, d):
    """Validate planar failure cases: ``W`` (K, 2), ``b`` (K,), ``d`` (K,) with ``d > 0``.

    Parameters
    ----------
    W : array_like, shape (K, 2)
        The gradients ``w_k`` of the affine forms ``N_k . c_r(A_r) = w_k . A_r + b_k``.
    b : array_like, shape (K,)
        Their constant terms ``b_k``.
    d : array_like, shape (K,)
        The jammed joints' moments ``d_k = |N_k . c_j|``, all positive.

    Raises
    ------
    ValueError
        On wrong shapes, non-finite entries, ``K = 0``, ``d[k] <= 0``, or a case with
        ``w_k = 0`` and ``b_k = 0`` (the ratio is 0 at every location).

    Examples
    --------
    >>> check_planar_cases([[0, 0]], [0], [1])
    Traceback (most recent call last):
    ...
    ValueError: case 0 has w = 0 and b = 0: no backup location restores it (f = 0 everywhere)
    """
    W = check_array(W, "W", shape=(None, 2))
    K = W.shape[0]
    if K == 0:
        raise ValueError("W must hold at least one failure case (K = 0)")
    b = check_array(b, "b", shape=(K,))
    d = check_array(d, "d", shape=(K,))
    bad = np.flatnonzero(d <= 0)
    if bad.size:
        k = int(bad[0])
        raise ValueError(f"d[{k}] = {d[k]:.3g}: the ratio is undefined (singular branch or J_a)")
    scale = max(1.0, float(np.max(np.abs(W))), float(np.max(np.abs(b))))
    dead = np.flatnonzero((np.linalg.norm(W, axis=1) <= TOL * scale) & (np.abs(b) <= TOL * scale))
    if dead.size:
        k = int(dead[0])
        raise ValueError(
            f"case {k} has w = 0 and b = 0: no backup location restores it (f = 0 everywhere)"
        )
    return W, b, d


def log_ratio_product(W, b, d, A):
    r"""Log of the product of the planar ratios at location(s) ``A``: eq. (16)'s weight, planar.

    .. math::

        \log \prod_k f_k(A) = \sum_k \log|\mathbf{w}_k\cdot A + b_k| - \log d_k

    ``-inf`` on a force line (where a ratio is 0).

    Parameters
    ----------
    W : array_like, shape (K, 2)
    b, d : array_like, shape (K,)
    A : array_like, shape (..., 2)

    Returns
    -------
    float or numpy.ndarray, shape (...)

    Examples
    --------
    >>> float(log_ratio_product([[0, 1], [1, 0]], [0, 0], [1, 1], [np.e, np.e]))
    2.0
    """
    W, b, d = check_planar_cases(W, b, d)
    A = _check_points(A)
    with np.errstate(divide="ignore"):
        out = np.sum(np.log(np.abs(A @ W.T + b)) - np.log(d), axis=-1)
    return float(out) if out.ndim == 0 else out


def box_region(x_min, x_max, y_min, y_max):
    """The box ``[x_min, x_max] x [y_min, y_max]`` as a counterclockwise polygon, shape (4, 2).

    Parameters
    ----------
    x_min, x_max : float
        The box's extent along x (``x_min < x_max``), in metres.
    y_min, y_max : float
        The box's extent along y (``y_min < y_max``), in metres.

    Examples
    --------
    >>> box_region(0, 2, 0, 1)
    array([[0., 0.],
           [2., 0.],
           [2., 1.],
           [0., 1.]])
    """
    lo = check_vector([x_min, y_min], "(x_min, y_min)", 2)
    hi = check_vector([x_max, y_max], "(x_max, y_max)", 2)
    if np.any(hi <= lo):
        raise ValueError(
            f"the box must have x_min < x_max and y_min < y_max, got x in [{lo[0]}, {hi[0]}], "
            f"y in [{lo[1]}, {hi[1]}]"
        )
    return np.array([[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]])


def best_location_single(w, b, d, region):
    r"""The best backup location for one planar failure case, exactly: a vertex of the region.

    ``f(A) = |w . A + b| / d`` is convex, so its maximum over a convex polygon is at a vertex
    (the vertex farthest from the force line). This is the planar eq. (11).

    .. math::

        A_{r,opt} = \arg\max_{V \in \text{vertices}} |\mathbf{w}\cdot V + b|

    Parameters
    ----------
    w : array_like, shape (2,)
    b, d : float
    region : array_like, shape (V, 2)
        A convex polygon (see :func:`~ftjam.checks.check_polygon`), e.g. :func:`box_region`.

    Returns
    -------
    A_opt : numpy.ndarray, shape (2,)
    f_opt : float

    Examples
    --------
    >>> A, f = best_location_single([0, 0.4], -0.16, 0.16, box_region(-0.5, 1.5, -0.5, 1.5))
    >>> float(A[1]), round(f, 12)  # a top vertex: 1.1 from the line y = 0.4, which is 0.4 from A_j
    (1.5, 2.75)
    """
    V = check_polygon(region)
    f = planar_ratio(w, b, d, V)
    # the tie rule: vertices equally far from the force line (a region symmetric about it) are
    # tied; the lexicographically largest is returned, whatever rounding noise says
    tied = np.flatnonzero(tied_with_best(f))
    k = int(tied[lexicographic_largest(V[tied])])
    return V[k].copy(), float(f[k])


def _clip(V, w, b, sign):
    """The part of the convex polygon V where ``sign * (w . x + b) >= 0`` (Sutherland-Hodgman)."""
    s = sign * (V @ w + b)
    out = []
    n = len(V)
    for k in range(n):
        a, c = V[k], V[(k + 1) % n]
        sa, sc = s[k], s[(k + 1) % n]
        if sa >= 0:
            out.append(a)
        if (sa > 0 > sc) or (sa < 0 < sc):
            out.append(a + (sa / (sa - sc)) * (c - a))
    return np.array(out).reshape(-1, 2)


def _area(V):
    if len(V) < 3:
        return 0.0
    return 0.5 * abs(float(np.sum(cross2(V, np.roll(V, -1, axis=0)))))


def arrangement_cells(W, b, region):
    r"""The cells of the arrangement of the force lines ``w_k . A + b_k = 0`` inside ``region``.

    Each cell is a convex polygon on which every ``w_k . A + b_k`` has one sign ``s_k``; there
    the log-product of ratios is ``sum_k log(s_k (w_k . A + b_k)) - log d_k``, a concave
    function. The cells are made by cutting the region with one line after the other; cells of
    area below ``TOL`` times the region's are dropped (a line through a vertex, lines that
    coincide).

    Parameters
    ----------
    W : array_like, shape (K, 2)
    b : array_like, shape (K,)
    region : array_like, shape (V, 2)
        Convex polygon.

    Returns
    -------
    list of (numpy.ndarray (n_v, 2), numpy.ndarray (K,))
        Each cell's vertices (counterclockwise) and its sign vector (entries ``+-1``).

    Examples
    --------
    >>> cells = arrangement_cells([[1, 0], [0, 1]], [-1, -1], box_region(0, 2, 0, 2))
    >>> len(cells), sorted(tuple(int(x) for x in s) for _, s in cells)
    (4, [(-1, -1), (-1, 1), (1, -1), (1, 1)])
    """
    region = check_polygon(region)
    W = check_array(W, "W", shape=(None, 2))
    b = check_array(b, "b", shape=(W.shape[0],))
    min_area = TOL * _area(region)
    cells = [(region, [])]
    for w, bk in zip(W, b, strict=True):
        new = []
        for V, signs in cells:
            for sign in (1.0, -1.0):
                part = _clip(V, w, bk, sign)
                if _area(part) > min_area:
                    new.append((part, [*signs, sign]))
        cells = new
    return [(V, np.array(signs)) for V, signs in cells]


@dataclass(frozen=True, eq=False)
class CellOptimum:
    """The maximum of the log-product of ratios in one cell of the arrangement.

    Attributes
    ----------
    vertices : numpy.ndarray, shape (n_v, 2)
    signs : numpy.ndarray, shape (K,)
    A : numpy.ndarray, shape (2,)
        The maximizer found (interior-point method).
    log_product : float
        The objective at ``A``.
    bound : float
        A certified upper bound on the cell's maximum, from concavity:
        ``log_product + max_v grad . (v - A)`` over the cell's vertices ``v``.
    """

    vertices: np.ndarray
    signs: np.ndarray
    A: np.ndarray
    log_product: float
    bound: float


@dataclass(frozen=True, eq=False)
class PlanarLocationResult:
    """The best backup location for many planar failure cases over a region.

    Attributes
    ----------
    A_opt : numpy.ndarray, shape (2,)
    log_product : float
        ``sum_k log f_k(A_opt)`` (eq. (20)'s ``log w_opt`` in the plane).
    f_opt : numpy.ndarray, shape (K,)
        Every case's ratio at ``A_opt``.
    upper_bound : float
        The largest certified cell bound: no location of the region does better.
    cells : tuple of CellOptimum
    """

    A_opt: np.ndarray
    log_product: float
    f_opt: np.ndarray
    upper_bound: float
    cells: tuple = field(repr=False)

    @property
    def gap(self):
        """How far the optimum can be from the true one, ``upper_bound - log_product >= 0``."""
        return self.upper_bound - self.log_product


def _cell_maximum(V, W, b, d):
    """Maximize ``F(x) = sum_k log|w_k . x + b_k| - log d_k`` over the convex cell ``V``.

    ``F`` is concave on the cell, so its maximum lies in the relative interior of one face: the
    interior (a stationary point, by Newton's method), an edge (the root of the decreasing
    derivative along it, by Brent's method; this covers the vertices) or nothing else. Every
    candidate is evaluated and the best kept. The bound follows from concavity: for every ``y``
    of the cell ``F(y) <= F(x) + grad F(x) . (y - x) <= F(x) + max_v grad F(x) . (v - x)`` over
    the cell's vertices ``v``.
    """
    centre = V.mean(axis=0)  # strictly inside: the cell is convex with a nonzero area
    sign = np.sign(W @ centre + b)
    logd = float(np.sum(np.log(d)))
    edges = np.roll(V, -1, axis=0) - V
    normal = np.column_stack([edges[:, 1], -edges[:, 0]])  # outward, counterclockwise polygon
    offset = np.sum(normal * V, axis=1)
    scale = float(np.max(np.abs(edges)))

    def F(y):
        with np.errstate(divide="ignore"):
            return float(np.sum(np.log(sign * (W @ y + b)))) - logd

    def grad(y):
        return W.T @ (1.0 / (W @ y + b))

    def in_cell(y):
        inside = np.all(normal @ y - offset <= TOL * scale**2)
        return bool(np.all(sign * (W @ y + b) > 0) and inside)

    # Interior: Newton's method on the concave F over its domain (the cell's sign region). The
    # centre and the last Newton point inside the cell are kept as candidates: any point of the
    # cell is a valid candidate, the bound below makes the answer exact or says how far it is.
    candidates = [centre]
    x = centre.copy()
    for _ in range(100):
        g = W @ x + b
        H = (W.T * (1.0 / g**2)) @ W
        if np.linalg.cond(H) > 1e12:  # parallel lines: F is constant along them, no isolated max
            break
        step = np.linalg.solve(H, grad(x))
        dec = float(grad(x) @ step)
        s = 1.0
        while s > 1e-12 and not (
            np.all(sign * (W @ (x + s * step) + b) > 0) and F(x + s * step) >= F(x) + s * dec / 4
        ):
            s /= 2
        if s <= 1e-12 or dec <= 1e-20:
            break
        x = x + s * step
    if in_cell(x):
        candidates.append(x.copy())

    # Edges (and, at their ends, the vertices): the derivative along an edge decreases, so the
    # edge's maximum is its root, found by Brent's method on [0, 1]. The ends count as rising
    # (t = 0) and falling (t = 1): when the derivative keeps one sign along the whole edge, the
    # root is that end (the maximum is at the vertex), and the ends themselves, which may lie
    # on a force line, are never evaluated.
    def edge_slope(t, start, e):
        if t <= 0.0:
            return 1.0
        if t >= 1.0:
            return -1.0
        return float(grad(start + t * e) @ e)

    for k in range(len(V)):
        e = edges[k]
        g0, g1 = W @ V[k] + b, W @ (V[k] + e) + b
        if np.any((np.abs(g0) <= TOL * scale) & (np.abs(g1) <= TOL * scale)):
            continue  # the edge lies on a force line: F = -inf along it
        t = brentq(
            edge_slope,
            0.0,
            1.0,
            args=(V[k], e),
            xtol=_EDGE_XTOL,
            maxiter=_EDGE_MAXITER,
            disp=False,
        )
        candidates.append(V[k] + t * e)
    values = np.array([F(y) for y in candidates])
    tied = np.flatnonzero(tied_with_best(values))
    best = int(tied[lexicographic_largest(np.array(candidates)[tied])])
    x, value = candidates[best], float(values[best])
    slope = float(np.max((V - x) @ grad(x))) if np.isfinite(value) else np.inf
    return x, value, value + max(slope, 0.0)


def best_location(W, b, d, region):
    r"""The backup location that maximizes the product of planar ratios over a convex region.

    Planar eqs. (13)-(20): with the axis fixed, the combination of many failure cases (jams and
    poses) becomes the choice of one location ``A_r`` maximizing the product of the ratios,

    .. math::

        \max_{A_r \in \text{region}} \sum_k \log f_k(A_r),\qquad
        \log f_k(A_r) = \log|\mathbf{w}_k\cdot A_r + b_k| - \log d_k .

    In each cell of the arrangement of the force lines (:func:`arrangement_cells`) the
    objective is concave and the problem is convex. Its maximum lies in the relative interior
    of one face of the cell: the interior (a stationary point, Newton's method) or an edge (the
    root of the decreasing derivative along it, Brent's method of
    :func:`scipy.optimize.brentq`; the vertices are the edges' ends).
    Each cell's best candidate ``x`` comes with a certified bound from concavity,
    ``F(y) <= F(x) + max_v grad F(x) . (v - x)`` over the cell's vertices ``v``. The best cell
    gives the optimum; the largest bound certifies it: no location of the region has a larger
    objective than ``upper_bound``.

    Parameters
    ----------
    W : array_like, shape (K, 2)
    b, d : array_like, shape (K,)
        The cases ``(w_k, b_k, d_k)`` of :func:`planar_failure_case`.
    region : array_like, shape (V, 2)
        Convex polygon, e.g. :func:`box_region`.

    Returns
    -------
    PlanarLocationResult

    Raises
    ------
    ValueError
        On malformed cases or region (:func:`check_planar_cases`,
        :func:`~ftjam.checks.check_polygon`).

    Examples
    --------
    >>> res = best_location([[1, 0], [0, 1]], [0, 0], [1, 1], box_region(-1, 2, -1, 2))
    >>> res.A_opt.round(6), round(res.log_product, 6), res.gap < 1e-9
    (array([2., 2.]), 1.386294, True)
    """
    W, b, d = check_planar_cases(W, b, d)
    region = check_polygon(region)
    cells = []
    for V, signs in arrangement_cells(W, b, region):
        x, value, bound = _cell_maximum(V, W, b, d)
        cells.append(CellOptimum(V, signs, x, value, bound))
    # the tie rule: cells whose optima are tied (a symmetric arrangement) give way to the
    # lexicographically largest location, so rounding noise cannot pick among mirror images
    tied = np.flatnonzero(tied_with_best([cell.log_product for cell in cells]))
    best = cells[int(tied[lexicographic_largest(np.array([cells[k].A for k in tied]))])]
    f_opt = np.abs(W @ best.A + b) / d
    log_product = log_weight_opt(f_opt)  # eq. (20): log w_opt = sum_k log f_k
    return PlanarLocationResult(
        A_opt=best.A.copy(),
        log_product=log_product,
        f_opt=f_opt,
        upper_bound=max(log_product, *(cell.bound for cell in cells)),
        cells=tuple(cells),
    )
