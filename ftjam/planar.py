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

from dataclasses import dataclass, field

import numpy as np

from .checks import (
    TOL,
    check_array,
    check_index,
    check_polygon,
    check_vector,
    lexicographic_first,
    tied_with_best,
)
from .combination import log_weight_opt
from .failure import constraint_wrench, jammed_projection
from .jacobians import _check_square_branch, branch_jacobian, parallel_jacobian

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


def cross2(a, b):
    r"""The planar cross product ``a x b = a_x b_y - a_y b_x`` (the z-component), batched.

    .. math::

        \mathbf{a} \times \mathbf{b} = a_x b_y - a_y b_x

    Parameters
    ----------
    a, b : array_like, shape (..., 2)

    Returns
    -------
    numpy.ndarray or float, shape (...)

    Examples
    --------
    >>> float(cross2([1, 0], [0, 1]))
    1.0
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def _check_planar_wrench(N, name="N"):
    N = check_vector(N, name, 3)
    F = N[1:]
    normF = float(np.linalg.norm(F))
    if normF <= TOL * max(1.0, float(np.linalg.norm(N))):
        raise ValueError(
            f"{name} = [n_z; F_x; F_y] has no force part (F = 0): it is a pure moment, which has "
            "no line of action"
        )
    return N, F, normF


def force_line(N, P):
    r"""The line of action of a planar wrench ``N = [n_z; F_x; F_y]`` (moment ``n_z`` about P).

    The wrench is a force ``F`` through the points ``X`` with ``(X - P) x F = n_z``; the point of
    the line nearest to P is

    .. math::

        X_0 = P + \frac{n_z}{\|F\|^2}\begin{bmatrix} F_y \\ -F_x \end{bmatrix} .

    Parameters
    ----------
    N : array_like, shape (3,)
        A planar wrench, e.g. :func:`~ftjam.failure.constraint_wrench` of a 3x3 branch.
    P : array_like, shape (2,)
        The platform point about which ``n_z`` is taken.

    Returns
    -------
    X0 : numpy.ndarray, shape (2,)
        The point of the line nearest to P.
    u : numpy.ndarray, shape (2,)
        Unit direction of the line (the sense of ``F``).

    Raises
    ------
    ValueError
        If ``F = 0`` (a pure moment has no line) or the input is malformed.

    Examples
    --------
    >>> X0, u = force_line([0.08, 0.4, 0.0], [0.7, 0.6])  # a horizontal force below P
    >>> X0.round(12) + 0.0, u
    (array([0.7, 0.4]), array([1., 0.]))
    """
    N, F, normF = _check_planar_wrench(N)
    P = check_vector(P, "P", 2)
    X0 = P + N[0] * np.array([F[1], -F[0]]) / normF**2
    return X0, F / normF


def force_line_distance(N, P, X):
    r"""Distance of the point(s) ``X`` from the line of action of the planar wrench ``N``.

    .. math::

        \operatorname{dist}(X, \ell) = \frac{|(X - X_0) \times F|}{\|F\|}

    Parameters
    ----------
    N : array_like, shape (3,)
    P : array_like, shape (2,)
    X : array_like, shape (2,) or (n, 2)

    Returns
    -------
    float or numpy.ndarray, shape (n,)

    Examples
    --------
    >>> round(float(force_line_distance([0.08, 0.4, 0.0], [0.7, 0.6], [0.2, -0.2])), 12)
    0.6
    """
    X0, u = force_line(N, P)
    X = np.asarray(X, dtype=float)
    X = check_array(X, "X", shape=(2,)) if X.ndim == 1 else check_array(X, "X", shape=(None, 2))
    out = np.abs(cross2(X - X0, u))
    return float(out) if out.ndim == 0 else out


def planar_backup_affine(N, P):
    r"""``N^T c_r(A_r) = w . A_r + b``: the backup's projection, affine in its location.

    With ``c_r = [1; -p_y; p_x]`` and ``p = P - A_r`` (eq. (5) in the plane), and ``N = [n_z;
    F_x; F_y]``:

    .. math::

        N^T\mathbf{c}_r = n_z - F_x (P_y - A_y) + F_y (P_x - A_x)
        = \mathbf{w}\cdot A_r + b,\qquad \mathbf{w} = (-F_y, F_x),\quad
        b = n_z - F_x P_y + F_y P_x ,

    which is the moment ``(X - A_r) x F`` of the constraint force about ``A_r``. This is the
    planar counterpart of ``B = N^T C`` of eq. (10): there the unknown is the axis, here the
    location.

    Parameters
    ----------
    N : array_like, shape (3,)
    P : array_like, shape (2,)

    Returns
    -------
    w : numpy.ndarray, shape (2,)
    b : float

    Examples
    --------
    >>> w, b = planar_backup_affine([0.08, 0.4, 0.0], [0.7, 0.6])
    >>> w + 0.0, round(b, 12)
    (array([0. , 0.4]), -0.16)
    """
    N = check_vector(N, "N", 3)
    P = check_vector(P, "P", 2)
    n, Fx, Fy = N
    return np.array([-Fy, Fx]) + 0.0, float(n - Fx * P[1] + Fy * P[0])


def planar_failure_case(J, j, P):
    r"""One planar failure case: ``(w, b, d)`` with ``f(A_r) = |w . A_r + b| / d``, eqs. (7), (12).

    .. math::

        f(A_r) = \frac{|N^T\mathbf{c}_r(A_r)|}{|N^T\mathbf{c}_j|}
        = \frac{|\mathbf{w}\cdot A_r + b|}{d}

    Parameters
    ----------
    J : array_like, shape (3, 3)
        Healthy planar branch Jacobian (columns ``[1; -p_y; p_x]`` for revolute joints).
    j : int
        0-based index of the jammed joint.
    P : array_like, shape (2,)
        The platform point of the twists.

    Returns
    -------
    w : numpy.ndarray, shape (2,)
    b : float
    d : float
        ``|N^T c_j| > 0``.

    Raises
    ------
    ValueError
        If ``J`` is not 3x3, is singular, or ``j`` is out of range.

    Examples
    --------
    >>> J = branch_jacobian([1, 1, 1], [[0, 0], [0.3, 0.4], [0.7, 0.4]], [0.7, 0.6])
    >>> w, b, d = planar_failure_case(J, 0, [0.7, 0.6])
    >>> round(float(abs(w @ [0.2, -0.2] + b) / d), 12)
    1.5
    """
    J = check_array(J, "J", ndim=2)
    if J.shape != (3, 3):
        raise ValueError(f"J must have shape (3, 3) (a planar branch), got {J.shape}")
    J = _check_square_branch(J, "J")
    N = constraint_wrench(J, j)
    w, b = planar_backup_affine(N, P)
    return w, b, jammed_projection(J, j, N)


def planar_ratio(w, b, d, A):
    r"""The planar ratio of eq. (12) at backup location(s) ``A``: ``|w . A + b| / d``.

    Parameters
    ----------
    w : array_like, shape (2,)
    b : float
    d : float
        Positive.
    A : array_like, shape (..., 2)

    Returns
    -------
    float or numpy.ndarray, shape (...)

    Examples
    --------
    >>> float(planar_ratio([0, 0.4], -0.16, 0.16, [0.2, -0.2]))
    1.5
    """
    w = check_vector(w, "w", 2)
    b = float(check_array(b, "b", shape=()))
    d = float(check_array(d, "d", shape=()))
    if d <= 0:
        raise ValueError(f"d must be positive, got {d!r}")
    A = check_array(A, "A")
    if A.ndim == 0 or A.shape[-1] != 2:
        raise ValueError(f"A must have shape (..., 2), got {A.shape}")
    out = np.abs(A @ w + b) / d
    return float(out) if out.ndim == 0 else out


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
    A = check_array(A, "A")
    if A.ndim == 0 or A.shape[-1] != 2:
        raise ValueError(f"A must have shape (..., 2), got {A.shape}")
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
    k = int(tied[lexicographic_first(V[tied])])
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
        """``upper_bound - log_product >= 0``: how far the optimum can be from the true one."""
        return self.upper_bound - self.log_product


def _cell_maximum(V, W, b, d):
    """Maximize ``F(x) = sum_k log|w_k . x + b_k| - log d_k`` over the convex cell ``V``.

    ``F`` is concave on the cell, so its maximum lies in the relative interior of one face: the
    interior (a stationary point, by Newton's method), an edge (the root of the decreasing
    derivative along it, by bisection; this covers the vertices) or nothing else. Every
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
    # Edges (and, at their ends, the vertices): the derivative along an edge decreases.
    for k in range(len(V)):
        e = edges[k]
        g0, g1 = W @ V[k] + b, W @ (V[k] + e) + b
        if np.any((np.abs(g0) <= TOL * scale) & (np.abs(g1) <= TOL * scale)):
            continue  # the edge lies on a force line: F = -inf along it
        lo, hi = 0.0, 1.0
        for _ in range(64):
            mid = (lo + hi) / 2
            if float(grad(V[k] + mid * e) @ e) > 0:
                lo = mid
            else:
                hi = mid
        candidates.append(V[k] + (lo + hi) / 2 * e)
    values = np.array([F(y) for y in candidates])
    tied = np.flatnonzero(tied_with_best(values))
    best = int(tied[lexicographic_first(np.array(candidates)[tied])])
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
    root of the decreasing derivative along it, bisection; the vertices are the edges' ends).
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
    best = cells[int(tied[lexicographic_first(np.array([cells[k].A for k in tied]))])]
    f_opt = np.abs(W @ best.A + b) / d
    log_product = log_weight_opt(f_opt)  # eq. (20): log w_opt = sum_k log f_k
    return PlanarLocationResult(
        A_opt=best.A.copy(),
        log_product=log_product,
        f_opt=f_opt,
        upper_bound=max(log_product, *(cell.bound for cell in cells)),
        cells=tuple(cells),
    )


# ------------------------------------------------------------------------------------------
# A planar 3-RRR manipulator
# ------------------------------------------------------------------------------------------


def _rot2(phi):
    c, s = np.cos(phi), np.sin(phi)
    return np.array([[c, -s], [s, c]])


@dataclass(frozen=True)
class Planar3RRR:
    r"""A planar 3-RRR parallel manipulator: three R-R-R branches, base joints active.

    Frame and dimensions (lengths in metres):

    * base joints ``A_1 = (0, 0)``, ``A_2 = (L, 0)``, ``A_3 = (L/2, L sqrt(3)/2)``: an
      equilateral triangle of side ``L = base_side``;
    * platform joints ``C_i = P + R(phi) r_p (cos beta_i, sin beta_i)`` with
      ``beta = 210, 330, 90`` degrees, ``r_p = platform_radius`` (at ``phi = 0`` each points
      like its base joint from the base's centre);
    * proximal links ``|A_i E_i| = l1``, distal links ``|E_i C_i| = l2`` (``E_i`` the elbow).

    The pose is ``(x, y, phi)``: the platform point P in metres and the platform's rotation in
    degrees. Joint ``k`` of branch ``i`` is 0 (base, active), 1 (elbow) or 2 (platform), all
    revolute about ``+z``.

    Elbow mode: ``elbow[i] = +1`` puts ``E_i`` to the left of the directed line from ``A_i`` to
    ``C_i`` (counterclockwise from it, seen from ``+z``), ``-1`` to the right.

    Parameters
    ----------
    base_side : float, optional
        Side ``L`` of the base triangle, in metres.
    platform_radius : float, optional
        Radius ``r_p`` of the platform joints' circle about P, in metres.
    l1, l2 : float, optional
        Lengths of the proximal and distal links, in metres.
    elbow : tuple of int, optional
        The elbow mode ``+1`` or ``-1`` of each branch (see above).
    active : tuple of tuple of int, optional
        The active joints of each branch (0-based); the base joints by default.

    Examples
    --------
    >>> robot = Planar3RRR()
    >>> robot.joint_points([0.7, 0.6, 60.0])[0].round(12) + 0.0
    array([[0. , 0. ],
           [0.3, 0.4],
           [0.7, 0.4]])
    """

    base_side: float = 1.2
    platform_radius: float = 0.2
    l1: float = 0.5
    l2: float = 0.4
    elbow: tuple = (1, 1, 1)
    active: tuple = ((0,), (0,), (0,))

    def __post_init__(self):
        for name in ("base_side", "platform_radius", "l1", "l2"):
            value = float(check_array(getattr(self, name), name, shape=()))
            if value <= 0:
                raise ValueError(f"{name} must be positive, got {value!r}")
        if len(self.elbow) != 3 or any(e not in (1, -1) for e in self.elbow):
            raise ValueError(f"elbow must be three entries +1 or -1, got {self.elbow!r}")

    def base_points(self):
        """The base joints ``A_i``, shape (3, 2)."""
        L = float(self.base_side)
        return np.array([[0.0, 0.0], [L, 0.0], [L / 2, L * np.sqrt(3) / 2]])

    def _pose(self, pose):
        pose = check_vector(pose, "pose", 3)
        return pose[:2], np.radians(pose[2])

    def platform_points(self, pose):
        """The platform joints ``C_i`` in the world frame at ``pose``, shape (3, 2).

        Parameters
        ----------
        pose : array_like, shape (3,)
            The pose ``(x, y, phi)``: P in metres, the platform's rotation in degrees.
        """
        P, phi = self._pose(pose)
        beta = np.radians([210.0, 330.0, 90.0])
        local = self.platform_radius * np.column_stack([np.cos(beta), np.sin(beta)])
        return P + local @ _rot2(phi).T

    def elbow_points(self, pose):
        r"""Inverse kinematics: the elbows ``E_i``, shape (3, 2), in the documented elbow modes.

        With ``D = C_i - A_i``, ``r = |D|``, the base angle is
        ``theta_1 = atan2(D) + elbow_i * alpha``, ``cos alpha = (l1^2 + r^2 - l2^2) / (2 l1 r)``
        (law of cosines), and ``E_i = A_i + l1 (cos theta_1, sin theta_1)``.

        Parameters
        ----------
        pose : array_like, shape (3,)
            The pose ``(x, y, phi)``: P in metres, the platform's rotation in degrees.

        Raises
        ------
        ValueError
            If a platform joint is out of reach of its branch (``r`` outside
            ``[|l1 - l2|, l1 + l2]``).
        """
        A = self.base_points()
        C = self.platform_points(pose)
        out = np.empty((3, 2))
        for i in range(3):
            D = C[i] - A[i]
            r = float(np.linalg.norm(D))
            lo, hi = abs(self.l1 - self.l2), self.l1 + self.l2
            if not (lo + TOL < r < hi - TOL):
                raise ValueError(
                    f"pose {list(np.round(np.asarray(pose, dtype=float), 6))} is unreachable for "
                    f"branch {i}: |C_{i + 1} - A_{i + 1}| = {r:.6g} must lie strictly between "
                    f"{lo:.6g} and {hi:.6g}"
                )
            cos_alpha = (self.l1**2 + r**2 - self.l2**2) / (2 * self.l1 * r)
            theta = np.arctan2(D[1], D[0]) + self.elbow[i] * np.arccos(np.clip(cos_alpha, -1, 1))
            out[i] = A[i] + self.l1 * np.array([np.cos(theta), np.sin(theta)])
        return out

    def joint_points(self, pose):
        """The joint centres ``[A_i, E_i, C_i]`` of each branch, shape (3, 3, 2).

        Parameters
        ----------
        pose : array_like, shape (3,)
            The pose ``(x, y, phi)``: P in metres, the platform's rotation in degrees.
        """
        A, E, C = self.base_points(), self.elbow_points(pose), self.platform_points(pose)
        return np.stack([A, E, C], axis=1)

    def joint_angles(self, pose):
        """Joint angles in radians, shape (3, 3): base, elbow (relative), platform (relative).

        Parameters
        ----------
        pose : array_like, shape (3,)
            The pose ``(x, y, phi)``: P in metres, the platform's rotation in degrees.
        """
        pts = self.joint_points(pose)
        _, phi = self._pose(pose)
        out = np.empty((3, 3))
        for i, (A, E, C) in enumerate(pts):
            t1 = np.arctan2(*(E - A)[::-1])
            t12 = np.arctan2(*(C - E)[::-1])
            out[i] = [t1, t12 - t1, phi - t12]
        return np.angle(np.exp(1j * out))

    def branch_jacobians(self, pose):
        """The 3x3 branch Jacobians at ``pose`` (twists of P), shape (3, 3, 3).

        Parameters
        ----------
        pose : array_like, shape (3,)
            The pose ``(x, y, phi)``: P in metres, the platform's rotation in degrees.
        """
        P, _ = self._pose(pose)
        return np.stack([branch_jacobian([1, 1, 1], pts, P) for pts in self.joint_points(pose)])

    def parallel_jacobian(self, pose):
        """``J_a`` of eq. (6) at ``pose``, shape (3, 3).

        Parameters
        ----------
        pose : array_like, shape (3,)
            The pose ``(x, y, phi)``: P in metres, the platform's rotation in degrees.
        """
        return parallel_jacobian(self.branch_jacobians(pose), self.active)

    def failure_case(self, pose, i=0, j=0):
        """The case ``(w, b, d)`` of a jam of joint ``j`` of branch ``i`` (backup on the base).

        Parameters
        ----------
        pose : array_like, shape (3,)
            The pose ``(x, y, phi)``: P in metres, the platform's rotation in degrees.
        i : int, optional
            The branch (0-based).
        j : int, optional
            The jammed joint of branch ``i`` (0-based; an active joint).
        """
        i = check_index(i, 3, "i")
        P, _ = self._pose(pose)
        return planar_failure_case(self.branch_jacobians(pose)[i], j, P)
