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

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.optimize import minimize

from .checks import TOL, canonical_axis, check_array, choose_axis, tied_with_best
from .combination import check_cases, combine, pruned_log_weights
from .study import CHUNK_COLUMNS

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

#: The methods of :func:`compare_methods`, in the order of the comparison table.
METHODS = ("paper", "robust", "weighted", "best_single", "global_max", "max_min", "lagrange")

#: Candidate axes evaluated at once by the bounds (rows of a chunk of ``B S``).
_ROWS = 8


@dataclass(frozen=True, eq=False)
class MethodResult:
    """One method's backup axis and how good it is on the failure cases.

    Attributes
    ----------
    name : str
    axis : numpy.ndarray, shape (3,)
        Unit axis (it stands for both senses).
    log_w : float
        ``sum_g log f_g(axis)``: eq. (20) at the axis (``-inf`` if a ratio is zero).
    min_f : float
        The worst-case ratio ``min_g f_g(axis)``.
    seconds : float
        Wall time of the method.
    upper_bound : float or None
        For ``global_max``: a certified upper bound on the largest ``log w`` over the sphere;
        for ``max_min``: on the largest worst-case ratio. ``None`` for the other methods.
    details : dict
        Method-specific information (iterations, triangles evaluated, ...).
    alternatives : tuple of numpy.ndarray, each shape (3,)
        Every axis tied with the method's answer by the tie rule (:mod:`ftjam.checks`), the
        answer first; a single entry when there is no tie.
    """

    name: str
    axis: np.ndarray
    log_w: float
    min_f: float
    seconds: float
    upper_bound: float | None = None
    details: dict = field(default_factory=dict)
    alternatives: tuple = ()

    def __post_init__(self):
        axis = canonical_axis(self.axis)
        object.__setattr__(self, "axis", axis)
        alts = tuple(canonical_axis(a, "alternatives") for a in self.alternatives)
        if not alts or 1.0 - abs(float(alts[0] @ axis)) > TOL:
            alts = (axis,) + alts
        object.__setattr__(self, "alternatives", alts)

    @property
    def tie(self):
        """Whether the answer was chosen among tied axes by the tie rule."""
        return len(self.alternatives) > 1

    @property
    def gap(self):
        """``upper_bound`` minus the method's own objective value (``None`` without a bound)."""
        if self.upper_bound is None:
            return None
        own = self.min_f if self.name == "max_min" else self.log_w
        return float(self.upper_bound - own)

    def to_dict(self):
        """A JSON-ready row (``-inf`` becomes ``None``)."""

        def num(x):
            return None if x is None or not np.isfinite(x) else float(x)

        return {
            "method": self.name,
            "axis": [float(x) for x in self.axis],
            "tie": self.tie,
            "alternatives": [[float(x) for x in a] for a in self.alternatives],
            "log_w": num(self.log_w),
            "min_f": float(self.min_f),
            "seconds": float(self.seconds),
            "upper_bound": num(self.upper_bound),
            "gap": num(self.gap),
        }


# ------------------------------------------------------------------------------------------
# Objectives
# ------------------------------------------------------------------------------------------


def _unit(s, name="s"):
    s = check_array(s, name, shape=(3,))
    n = float(np.linalg.norm(s))
    if n <= TOL:
        raise ValueError(f"{name} must be a nonzero axis")
    return s / n


def log_weight_of(B, d, s):
    r"""``log w(s) = sum_g log f_g(s)``: the log weight of eq. (20) at any unit axis ``s``.

    .. math::

        \log {}^{i}w(\mathbf{s}) = \sum_{g} \log\frac{|B_g\,\mathbf{s}|}{d_g}

    A ratio with ``|cos(B_g, s)| <= TOL`` counts as zero (``-inf``), the rule of
    :func:`ftjam.combination.log_weights`.

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10), one per case.
    d : array_like, shape (K,)
        The positive ``d_g = |N^T c_j|`` of the cases (the denominators of eq. 12).
    s : array_like, shape (3,)
        A unit backup axis (direction only; world frame of the design pose).

    Examples
    --------
    >>> float(log_weight_of([[0, 1.0, 0], [0, 0, 1.0]], [1, 1], [0, 1, 1]))
    -0.693147...
    """
    B, d = check_cases(B, d)
    s = _unit(s)
    cos = np.abs(B @ s) / np.linalg.norm(B, axis=1)
    if cos.min() <= TOL:
        return -np.inf
    return float(np.sum(np.log(np.abs(B @ s) / d)))


def worst_ratio_of(B, d, s):
    """The worst-case ratio ``min_g |B_g . s| / d_g`` at a unit axis ``s``.

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10), one per case.
    d : array_like, shape (K,)
        The positive ``d_g = |N^T c_j|`` of the cases (the denominators of eq. 12).
    s : array_like, shape (3,)
        A unit backup axis (direction only; world frame of the design pose).

    Examples
    --------
    >>> worst_ratio_of([[0, 2.0, 0], [0, 0, 1.0]], [1, 1], [0, 1, 0])
    0.0
    """
    B, d = check_cases(B, d)
    return float(np.min(np.abs(B @ _unit(s)) / d))


# ------------------------------------------------------------------------------------------
# A geodesic triangulation of the sphere and its caps
# ------------------------------------------------------------------------------------------

_PHI = (1.0 + 5.0**0.5) / 2.0
_ICO_VERTICES = np.array(
    [
        [-1, _PHI, 0],
        [1, _PHI, 0],
        [-1, -_PHI, 0],
        [1, -_PHI, 0],
        [0, -1, _PHI],
        [0, 1, _PHI],
        [0, -1, -_PHI],
        [0, 1, -_PHI],
        [_PHI, 0, -1],
        [_PHI, 0, 1],
        [-_PHI, 0, -1],
        [-_PHI, 0, 1],
    ]
)
_ICO_FACES = np.array(
    [
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ]
)


def _normalize_rows(V):
    return V / np.linalg.norm(V, axis=-1, keepdims=True)


def subdivide_triangles(T):
    """Split each spherical triangle in four at its (normalized) edge midpoints.

    Parameters
    ----------
    T : array_like, shape (n, 3, 3)
        Triangles as their three unit vertices.

    Returns
    -------
    numpy.ndarray, shape (4 n, 3, 3)
        The children exactly tile their parents.
    """
    T = check_array(T, "T", shape=(None, 3, 3))
    a, b, c = T[:, 0], T[:, 1], T[:, 2]
    ab, bc, ca = (_normalize_rows(x + y) for x, y in ((a, b), (b, c), (c, a)))
    kids = np.stack(
        [np.stack(v, axis=1) for v in ((a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca))],
        axis=1,
    )
    return kids.reshape(-1, 3, 3)


def hemisphere_triangles(level):
    """Geodesic triangles (an icosahedron split ``level`` times) that meet ``z >= 0``.

    A spherical triangle whose vertices all have ``z < 0`` lies in the open lower hemisphere,
    so the triangles kept cover the closed upper hemisphere, and with it every axis up to
    sense.

    Parameters
    ----------
    level : int
        Number of subdivisions; ``20 * 4**level`` triangles cover the sphere.

    Returns
    -------
    numpy.ndarray, shape (n, 3, 3)

    Examples
    --------
    >>> T = hemisphere_triangles(2)
    >>> T.shape[1:], bool(T.shape[0] < 20 * 4**2)
    ((3, 3), True)
    """
    if isinstance(level, bool) or not isinstance(level, int) or not 0 <= level <= 9:
        raise ValueError(f"level must be an integer in 0..9, got {level!r}")
    T = _normalize_rows(_ICO_VERTICES.astype(float))[_ICO_FACES]
    for _ in range(level):
        T = subdivide_triangles(T)
    return T[T[:, :, 2].max(axis=1) >= 0.0]


def triangle_caps(T):
    """Centre ``c`` and angular radius ``rho`` of a cap containing each spherical triangle.

    ``c`` is the normalized centroid; ``rho`` the largest angle from ``c`` to a vertex (a cap
    of radius below 90 degrees is spherically convex, so it holds the triangle when it holds
    the vertices), widened by a relative ``1e-9`` against rounding.

    Parameters
    ----------
    T : numpy.ndarray, shape (n, 3, 3)
        Spherical triangles, three unit vertices each (rows).

    Returns
    -------
    C : numpy.ndarray, shape (n, 3)
    rho : numpy.ndarray, shape (n,)
    """
    T = check_array(T, "T", shape=(None, 3, 3))
    C = _normalize_rows(T.sum(axis=1))
    chord = np.linalg.norm(T - C[:, None, :], axis=2).max(axis=1)
    rho = 2.0 * np.arcsin(np.minimum(chord / 2.0, 1.0))
    return C, rho * (1.0 + 1e-9) + 1e-15


# ------------------------------------------------------------------------------------------
# Values and certified bounds over caps
# ------------------------------------------------------------------------------------------


def log_weight_bounds(B, d, C, rho):
    r"""``log w`` at cap centres and a certified upper bound of ``log w`` over each cap.

    See the module notes for the bound.

    Parameters
    ----------
    B : array_like, shape (K, 3)
    d : array_like, shape (K,)
    C : array_like, shape (n, 3)
        Unit cap centres.
    rho : array_like, shape (n,)
        Angular radii (radians, below ``pi / 2``).

    Returns
    -------
    value : numpy.ndarray, shape (n,)
        ``log w(C[m])`` (``-inf`` where a ratio is zero by the ``TOL`` rule).
    upper : numpy.ndarray, shape (n,)
        ``upper[m] >= log w(s)`` for every unit ``s`` within ``rho[m]`` of ``C[m]``.

    Examples
    --------
    >>> B, d = np.array([[1.0, 0, 0], [0, 1.0, 0]]), np.ones(2)
    >>> v, u = log_weight_bounds(B, d, [[0.6, 0.8, 0]], [0.1])
    >>> bool(u[0] >= v[0]), bool(u[0] >= np.log(0.5))
    (True, True)
    """
    B, d = check_cases(B, d)
    C = check_array(C, "C", shape=(None, 3))
    rho = check_array(rho, "rho", shape=(C.shape[0],))
    if np.any(rho < 0) or np.any(rho >= np.pi / 2):
        raise ValueError("rho must lie in [0, pi/2)")
    nb = np.linalg.norm(B, axis=1)
    base = float(np.sum(np.log(d)))
    value = np.empty(C.shape[0])
    upper = np.empty(C.shape[0])
    BT = np.ascontiguousarray(B.T)
    for m0 in range(0, C.shape[0], _ROWS):
        c = C[m0 : m0 + _ROWS]
        r = rho[m0 : m0 + _ROWS, None]
        bc = c @ BT  # (m, K)
        a = np.abs(bc)
        near = a <= nb * np.sin(r)
        zero = (a <= TOL * nb).any(axis=1)
        arg = np.where(near, np.minimum(a + nb * (2.0 * np.sin(r / 2.0)), nb), a)
        with np.errstate(divide="ignore"):
            total = np.log(arg).sum(axis=1)
            rows, cols = np.nonzero(near)
            corr = np.log(a[rows, cols]) - np.log(arg[rows, cols])
        val = total + np.bincount(rows, weights=corr, minlength=c.shape[0])
        val[zero] = -np.inf
        with np.errstate(divide="ignore"):
            inv = np.where(near, 0.0, 1.0 / np.where(near, 1.0, bc))
        grad = inv @ B  # (m, 3)
        grad -= np.sum(grad * c, axis=1, keepdims=True) * c
        slack = 1e-12 * (np.abs(np.log(arg)).sum(axis=1) + 1.0)
        value[m0 : m0 + _ROWS] = val - base
        upper[m0 : m0 + _ROWS] = (
            total + np.linalg.norm(grad, axis=1) * np.tan(r[:, 0]) + slack - base
        )
    return value, upper


def worst_ratio_bounds(B, d, C, rho):
    r"""The worst-case ratio at cap centres and a certified upper bound over each cap.

    .. math::

        \min_g f_g(\mathbf{s}) \le \min_g \frac{\min\left(|B_g\,\mathbf{c}| +
        \|B_g\|\,2\sin(\rho/2),\ \|B_g\|\right)}{d_g}

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10), one per case.
    d : array_like, shape (K,)
        The positive ``d_g = |N^T c_j|`` of the cases (the denominators of eq. 12).
    C : array_like, shape (n, 3)
        Unit centres of the caps.
    rho : array_like, shape (n,)
        Angular radii of the caps, in radians (0 to pi).

    Returns
    -------
    value : numpy.ndarray, shape (n,)
    upper : numpy.ndarray, shape (n,)
    """
    B, d = check_cases(B, d)
    C = check_array(C, "C", shape=(None, 3))
    rho = check_array(rho, "rho", shape=(C.shape[0],))
    A = B / d[:, None]
    na = np.linalg.norm(A, axis=1)
    AT = np.ascontiguousarray(A.T)
    value = np.empty(C.shape[0])
    upper = np.empty(C.shape[0])
    for m0 in range(0, C.shape[0], _ROWS):
        c = C[m0 : m0 + _ROWS]
        r = rho[m0 : m0 + _ROWS, None]
        a = np.abs(c @ AT)
        value[m0 : m0 + _ROWS] = a.min(axis=1)
        bound = np.minimum(a + na * (2.0 * np.sin(r / 2.0)), na).min(axis=1)
        upper[m0 : m0 + _ROWS] = bound * (1.0 + 1e-12)
    return value, upper


# ------------------------------------------------------------------------------------------
# Local refinement
# ------------------------------------------------------------------------------------------


def _tangent_basis(s):
    e = np.eye(3)[int(np.argmin(np.abs(s)))]
    e1 = np.cross(s, e)
    e1 /= np.linalg.norm(e1)
    return np.column_stack([e1, np.cross(s, e1)])


def refine_log_weight(B, d, s0, max_iter=60):
    r"""Newton ascent of ``log w(s)`` on the sphere from ``s0``, inside ``s0``'s cell.

    On a cell of the arrangement of the great circles ``B_g . s = 0`` the function is the
    restriction of a concave function on a cone, so its maximum there is unique; the
    Riemannian Newton step (gradient ``P sum_g B_g^T / (B_g s)``, Hessian
    ``-P (sum_g B_g^T B_g / (B_g s)^2 + K I) P``) with backtracking converges to it.

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10), one per case.
    d : array_like, shape (K,)
        The positive ``d_g = |N^T c_j|`` of the cases (the denominators of eq. 12).
    s0 : array_like, shape (3,)
        The starting unit axis, inside a cell (no ``B_g . s0 = 0``).
    max_iter : int, optional
        Largest number of Newton steps.

    Returns
    -------
    s : numpy.ndarray, shape (3,)
        Never worse than ``s0`` (to rounding: the final polish may trade 1e-12 of ``log w``
        for an axis accurate to rounding).
    value : float
        ``log w(s)``.
    """
    B, d = check_cases(B, d)
    s = _unit(s0, "s0")
    F = log_weight_of(B, d, s)
    if not np.isfinite(F):
        return s, F
    K = B.shape[0]

    def newton(s):
        """The Riemannian gradient (tangent coordinates), its size scale and the Newton step."""
        b = B @ s
        w = 1.0 / b
        E = _tangent_basis(s)
        g2 = E.T @ (w @ B)
        H = -(B * (w * w)[:, None]).T @ B
        Hr = E.T @ H @ E - K * np.eye(2)
        return g2, np.abs(w) @ np.linalg.norm(B, axis=1) + K, E @ np.linalg.solve(Hr, -g2)

    for _ in range(max_iter):
        g2, scale, step = newton(s)
        if np.linalg.norm(g2) <= 1e-13 * scale:
            break
        alpha, improved = 1.0, False
        while alpha > 1e-12:
            cand = s + alpha * step
            cand /= np.linalg.norm(cand)
            Fc = log_weight_of(B, d, cand)
            if Fc > F:
                s, F, improved = cand, Fc, True
                break
            alpha /= 2.0
        if not improved:
            break
    # Polish: near the maximum log w changes by the square of a step, below its rounding, so the
    # ascent above stops with the axis accurate to about 1e-8 only. Full Newton steps that shrink
    # the gradient (quadratic convergence) bring it to rounding: the tie rule compares axes of
    # mirror twins component by component, and they must agree to far better than TOL.
    for _ in range(8):
        g2, scale, step = newton(s)
        if np.linalg.norm(g2) <= 1e-15 * scale:
            break
        cand = (s + step) / np.linalg.norm(s + step)
        Fc = log_weight_of(B, d, cand)
        if not (np.isfinite(Fc) and Fc >= F - 1e-12 * max(1.0, abs(F))):
            break
        if np.linalg.norm(newton(cand)[0]) >= np.linalg.norm(g2):
            break
        s, F = cand, Fc
    return s, F


def refine_worst_ratio(B, d, s0, max_rounds=60):
    r"""The best worst-case ratio in ``s0``'s cell, by a cutting-plane quadratic programme.

    With the signs ``sigma_g`` of ``B_g . s0`` fixed and ``a_g = sigma_g B_g / d_g``, the
    largest ``min_g a_g . s`` over unit ``s`` of the cell is ``1 / |x*|`` for

    .. math::

        x^* = \arg\min \|x\|^2 \quad\text{s.t.}\quad a_g\,x \ge 1\ (\text{all } g),

    solved on a growing working set of constraints (the most violated are added) until no
    constraint is violated.

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10), one per case.
    d : array_like, shape (K,)
        The positive ``d_g = |N^T c_j|`` of the cases (the denominators of eq. 12).
    s0 : array_like, shape (3,)
        The starting unit axis; its signs ``sigma_g`` fix the cell.
    max_rounds : int, optional
        Largest number of working-set rounds of the quadratic programme.

    Returns
    -------
    s : numpy.ndarray, shape (3,)
        Never worse than ``s0``.
    value : float
        ``min_g f_g(s)``.
    """
    B, d = check_cases(B, d)
    s0 = _unit(s0, "s0")
    A = B / d[:, None]
    m0 = float(np.min(np.abs(A @ s0)))
    if m0 <= TOL * float(np.linalg.norm(A, axis=1).min()):
        return s0, m0
    A = A * np.sign(A @ s0)[:, None]
    x = s0 / m0
    work = list(np.argsort(A @ s0)[:8])
    for _ in range(max_rounds):
        Aw = A[work]
        res = minimize(
            lambda y: y @ y,
            x,
            jac=lambda y: 2.0 * y,
            constraints=[
                {"type": "ineq", "fun": lambda y, Aw=Aw: Aw @ y - 1.0, "jac": lambda y, Aw=Aw: Aw}
            ],
            method="SLSQP",
            options={"ftol": 1e-15, "maxiter": 200},
        )
        x_new = res.x
        margin = A @ x_new - 1.0
        viol = np.flatnonzero(margin < -1e-12)
        x = x_new
        if viol.size == 0:
            break
        worst = viol[np.argsort(margin[viol])[:8]]
        work.extend(int(g) for g in worst if g not in work)
    x = _polish_min_norm(A, x)
    s = x / np.linalg.norm(x)
    m = float(np.min(np.abs(B @ s) / d))
    return (s, m) if m > m0 else (s0, m0)


def _polish_min_norm(A, x):
    """The exact minimum-norm point of the active constraints ``A_act x = 1`` near ``x``.

    The quadratic programme's solver stops within its tolerance; at the optimum the active
    constraints hold with equality, and the minimum-norm solution of those equations, ``x* =
    A_act^T (A_act A_act^T)^+ 1``, is the exact answer when it is feasible and its multipliers
    are non-negative. Polishing matters for the sense rule: an axis that is exactly ``y`` by
    symmetry must come out with zero ``x`` and ``z`` components to rounding, not with the
    solver's ``1e-9``, which the sense rule would read.
    """
    margin = A @ x - 1.0
    active = np.flatnonzero(margin <= 1e-7 * max(1.0, float(np.abs(A @ x).max())))
    if active.size == 0:
        return x
    Aa = A[active]
    lam = np.linalg.pinv(Aa @ Aa.T) @ np.ones(active.size)
    x_star = Aa.T @ lam
    feasible = np.all(A @ x_star >= 1.0 - 1e-12) and np.all(lam >= -1e-12)
    if feasible and float(x_star @ x_star) <= float(x @ x) * (1.0 + 1e-9):
        return x_star
    return x


# ------------------------------------------------------------------------------------------
# Methods
# ------------------------------------------------------------------------------------------


def _result(name, B, d, s, t0, **kw):
    return MethodResult(
        name=name,
        axis=np.asarray(s, dtype=float) + 0.0,
        log_w=log_weight_of(B, d, s),
        min_f=worst_ratio_of(B, d, s),
        seconds=time.perf_counter() - t0,
        **kw,
    )


def paper_method(B, d):
    """The paper's ``s_opt`` of eq. (18), literally
    (:attr:`ftjam.combination.CombineResult.paper_s_opt`).

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10), one per case.
    d : array_like, shape (K,)
        The positive ``d_g = |N^T c_j|`` of the cases (the denominators of eq. 12).

    Examples
    --------
    >>> r = paper_method([[0, -0.428, 0], [0.409, 0, -0.098]], [0.331, 0.2443])
    >>> r.name, np.round(r.axis, 3)
    ('paper', array([ 0.688, -0.707, -0.165]))
    """
    t0 = time.perf_counter()
    B, d = check_cases(B, d)
    r = combine(B, d, guarantee=False, chunk_entries=CHUNK_COLUMNS * B.shape[0], method="pruned")
    details = {"degenerate": r.degenerate, "kept": r.pruning["kept"]}
    return _result("paper", B, d, r.paper_s_opt, t0, details=details)


def robust_method(B, d):
    """The library's combination: eqs. (13)-(18) with the robust realignment and the guarantee.

    :func:`ftjam.combination.combine`'s ``s_opt``: the paper's axis unless its realignment is
    fragile, and never an axis that restores fewer cases than some other axis could (the
    module notes of :mod:`ftjam.combination`).

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10), one per case.
    d : array_like, shape (K,)
        The positive ``d_g = |N^T c_j|`` of the cases (the denominators of eq. 12).
    """
    t0 = time.perf_counter()
    B, d = check_cases(B, d)
    r = combine(B, d, chunk_entries=CHUNK_COLUMNS * B.shape[0], method="pruned")
    details = {
        "degenerate": r.degenerate,
        "fragile": r.fragile,
        "fallback": r.fallback,
        "kept": r.pruning["kept"],
    }
    return _result("robust", B, d, r.s_opt, t0, details=details, alternatives=r.alternatives)


def weighted_method(B, d):
    """The weighted-sum variant of eq. (18): ``sum_k w_k s_k`` (``combine(weighted=True)``).

    The paper's steps otherwise (its realignment, no guarantee): a variant of eq. (18), not of
    the library's combination.

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10), one per case.
    d : array_like, shape (K,)
        The positive ``d_g = |N^T c_j|`` of the cases (the denominators of eq. 12).
    """
    t0 = time.perf_counter()
    B, d = check_cases(B, d)
    r = combine(
        B, d, weighted=True, guarantee=False, chunk_entries=CHUNK_COLUMNS * B.shape[0],
        method="pruned",
    )  # fmt: skip
    details = {"degenerate": r.degenerate, "kept": r.pruning["kept"]}
    return _result("weighted", B, d, r.paper_s_opt, t0, details=details)


def best_single_method(B, d):
    """The single-case optimum ``s_k`` (eq. 13) with the largest weight ``w_k`` (eq. 16).

    Weights tied with the largest (the tie rule of :mod:`ftjam.checks`) are alternatives; the
    axis returned is chosen among them by :func:`~ftjam.checks.choose_axis`, and
    ``details["k"]`` is the lowest index of a case with that axis. The weights come from
    :func:`ftjam.combination.pruned_log_weights`: every weight tied with the largest is exact
    and the same as on the full path (the others lie more than ``PRUNE_MARGIN`` below it);
    ``details["kept"]`` counts the candidates evaluated exactly.

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10), one per case.
    d : array_like, shape (K,)
        The positive ``d_g = |N^T c_j|`` of the cases (the denominators of eq. 12).
    """
    t0 = time.perf_counter()
    B, d = check_cases(B, d)
    lw, _, stats = pruned_log_weights(B, d, chunk_entries=CHUNK_COLUMNS * B.shape[0])
    S = B / np.linalg.norm(B, axis=1, keepdims=True)
    alts = choose_axis(S, lw)
    tied = np.flatnonzero(tied_with_best(lw))
    k = int(tied[np.argmax(np.abs(S[tied] @ alts[0]) >= 1.0 - TOL)])
    details = {"k": k, "kept": stats["kept"]}
    return _result("best_single", B, d, alts[0], t0, details=details, alternatives=tuple(alts))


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
    t0 = time.perf_counter()
    B, d = check_cases(B, d)
    seeds = [_unit(s, "seeds") for s in seeds]
    alts, upper, details = _branch_and_bound(
        B,
        d,
        log_weight_bounds,
        refine_log_weight,
        seeds,
        level,
        gap_tol,
        False,
        max_entries,
        starts,
    )
    return _result(
        "global_max", B, d, alts[0], t0, upper_bound=upper, details=details,
        alternatives=tuple(alts),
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
    t0 = time.perf_counter()
    B, d = check_cases(B, d)
    seeds = [_unit(s, "seeds") for s in seeds]
    alts, upper, details = _branch_and_bound(
        B,
        d,
        worst_ratio_bounds,
        refine_worst_ratio,
        seeds,
        level,
        gap_tol,
        True,
        max_entries,
        starts,
    )
    return _result(
        "max_min", B, d, alts[0], t0, upper_bound=upper, details=details,
        alternatives=tuple(alts),
    )  # fmt: skip


def lagrange_method(B, d, timeout=30.0):
    """Ref. [4]'s Lagrange-multiplier approach, where it finishes within ``timeout`` seconds.

    Calls :func:`ftjam.symbolic.lagrange_backup_axis` (exact solution of the Lagrange
    conditions of ``prod_g (B_g a / d_g)^2`` on the unit sphere, in a worker process).
    ``seconds`` is the time of the symbolic work measured by the worker.

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10), one per case.
    d : array_like, shape (K,)
        The positive ``d_g = |N^T c_j|`` of the cases (the denominators of eq. 12).
    timeout : float or None, optional
        Seconds allowed to the symbolic solution (``None``: no limit).

    Returns
    -------
    result : MethodResult or None
        ``None`` when the symbolic solution did not finish (or failed).
    status : str
        ``"ok"``, ``"timeout"`` or ``"failed"`` (the reason, when it did not finish).
    """
    B, d = check_cases(B, d)
    from .symbolic import lagrange_backup_axis

    out = lagrange_backup_axis(B, d, timeout=timeout)
    if out.status != "ok" or out.axis is None:
        return None, out.status
    s = _unit(out.axis, "axis")
    res = MethodResult(
        name="lagrange",
        axis=s,
        log_w=log_weight_of(B, d, s),
        min_f=worst_ratio_of(B, d, s),
        seconds=float(out.seconds),
        details={"n_candidates": out.n_candidates, "n_real": out.n_real},
        alternatives=tuple(out.alternatives),
    )
    return res, "ok"


class Comparison(dict):
    """The results of :func:`compare_methods` by method name, and why any are missing.

    Parameters
    ----------
    *args, **kw
        As for :class:`dict`: method name to :class:`MethodResult`.
    skipped : dict of str to str, optional
        Method name to the reason it has no result.

    Attributes
    ----------
    skipped : dict of str to str
        Method name to the reason it has no result (``"timeout"``, ``"failed"``,
        ``"not attempted"``).
    """

    def __init__(self, *args, skipped=None, **kw):
        super().__init__(*args, **kw)
        self.skipped = dict(skipped or {})


def compare_methods(B, d, methods=METHODS, lagrange_timeout=30.0, **search):
    """Every method on the same cases; the searches are seeded with the others' axes.

    Parameters
    ----------
    B : array_like, shape (K, 3)
    d : array_like, shape (K,)
    methods : sequence of str, optional
        Names from :data:`METHODS`.
    lagrange_timeout : float or None, optional
        Time limit of the Lagrange approach; ``None`` skips it.
    **search
        Passed to :func:`global_max_method` and :func:`max_min_method` (``level``,
        ``max_entries``, ...).

    Returns
    -------
    Comparison
        A dict of :class:`MethodResult` by name, in the order of ``methods``; a method without
        a result (``lagrange`` when it does not finish) is named in ``skipped``.

    Examples
    --------
    >>> res = compare_methods([[0, -0.428, 0], [0.409, 0, -0.098]], [0.331, 0.2443],
    ...                       lagrange_timeout=None)
    >>> all(res["global_max"].log_w >= r.log_w for r in res.values()), res.skipped
    (True, {'lagrange': 'not attempted'})
    """
    methods = list(methods)
    unknown = [m for m in methods if m not in METHODS]
    if unknown:
        raise ValueError(f"unknown method(s) {unknown}; choose from {list(METHODS)}")
    B, d = check_cases(B, d)
    out = {}
    simple = {
        "paper": paper_method,
        "robust": robust_method,
        "weighted": weighted_method,
        "best_single": best_single_method,
    }
    for name in methods:
        if name in simple:
            out[name] = simple[name](B, d)
    skipped = {}
    if "lagrange" in methods:
        if lagrange_timeout is None:
            skipped["lagrange"] = "not attempted"
        else:
            r, status = lagrange_method(B, d, lagrange_timeout)
            if r is None:
                skipped["lagrange"] = status
            else:
                out["lagrange"] = r
    seeds = [r.axis for r in out.values()]
    if "max_min" in methods:
        out["max_min"] = max_min_method(B, d, seeds=seeds, **search)
        seeds.append(out["max_min"].axis)
    if "global_max" in methods:
        out["global_max"] = global_max_method(B, d, seeds=seeds, **search)
    if "max_min" in out and "global_max" in out:
        # the global maximum's axis is one more start for the max-min refinement
        t0 = time.perf_counter()
        s, v = refine_worst_ratio(B, d, out["global_max"].axis)
        mm = out["max_min"]
        if v >= mm.min_f - _tie_margin(mm.min_f):
            axes = np.array([*mm.alternatives, s])
            values = [worst_ratio_of(B, d, a) for a in axes]
            alts = choose_axis(axes, values)
            out["max_min"] = replace(
                mm,
                axis=alts[0],
                log_w=log_weight_of(B, d, alts[0]),
                min_f=worst_ratio_of(B, d, alts[0]),
                seconds=mm.seconds + time.perf_counter() - t0,
                alternatives=tuple(alts),
            )
    return Comparison({name: out[name] for name in methods if name in out}, skipped=skipped)
