r"""A geodesic triangulation of the sphere, the caps that hold its triangles, and certified
upper bounds of both objectives over a cap.

The triangles (a subdivided icosahedron, :func:`hemisphere_triangles`, split in four by
:func:`subdivide_triangles`) cover every axis up to sense; :func:`triangle_caps` gives the cap
of each; :func:`log_weight_bounds` and :func:`worst_ratio_bounds` bound ``log w`` and the
worst-case ratio over a cap (the inequalities are derived in the notes of :mod:`ftjam.methods`,
"Certified bounds").
"""

from __future__ import annotations

import numpy as np

from ..checks import check_array, check_cases
from ..failure import zero_ratio

__all__ = [
    "hemisphere_triangles",
    "subdivide_triangles",
    "triangle_caps",
    "log_weight_bounds",
    "worst_ratio_bounds",
]

#: Candidate axes evaluated at once by the bounds (rows of a chunk of ``B S``).
_ROWS = 8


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
        zero = zero_ratio(a, nb).any(axis=1)  # the one zero rule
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
        value[m0 : m0 + _ROWS] = np.where(zero_ratio(a, na), 0.0, a).min(axis=1)  # zero rule
        bound = np.minimum(a + na * (2.0 * np.sin(r / 2.0)), na).min(axis=1)
        upper[m0 : m0 + _ROWS] = bound * (1.0 + 1e-12)
    return value, upper
