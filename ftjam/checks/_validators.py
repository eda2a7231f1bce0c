"""The ``check_*`` validators: bad input fails early with a ``ValueError`` naming the argument."""

from __future__ import annotations

import numpy as np

from ._tolerances import TOL

__all__ = [
    "check_array",
    "check_vector",
    "check_matrix",
    "check_axis",
    "check_rotation",
    "check_index",
    "check_indices",
    "check_count",
    "check_seed",
    "check_number",
    "check_case",
    "check_cases",
    "zero_rows",
    "TWIST_DIMS",
    "check_twist_matrix",
    "check_polygon",
]


def check_array(x, name, ndim=None, shape=None):
    """Convert ``x`` to a finite float array and check its shape.

    Parameters
    ----------
    x : array_like
        The value to check.
    name : str
        The argument's name, used in the error message.
    ndim : int, optional
        Required number of dimensions.
    shape : tuple of (int or None), optional
        Required shape; ``None`` entries accept any length.

    Returns
    -------
    numpy.ndarray
        ``x`` as a float64 array.

    Raises
    ------
    ValueError
        If ``x`` is not numeric, has the wrong shape or holds NaN or infinite entries.

    Examples
    --------
    >>> check_array([1, 2, 3], "p", shape=(3,))
    array([1., 2., 3.])
    >>> check_array([1, 2], "p", shape=(3,))
    Traceback (most recent call last):
    ...
    ValueError: p must have shape (3,), got (2,)
    >>> check_array([1, 2], "S", ndim=2)
    Traceback (most recent call last):
    ...
    ValueError: S must have 2 dimensions, got shape (2,)
    """
    try:
        arr = np.asarray(x, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a numeric array, got {type(x).__name__}") from exc
    if shape is not None:
        ndim = len(shape)
    if ndim is not None and arr.ndim != ndim:
        if shape is not None:
            raise ValueError(f"{name} must have shape {_shape_str(shape)}, got {arr.shape}")
        raise ValueError(f"{name} must have {ndim} dimensions, got shape {arr.shape}")
    if shape is not None:
        for want, got in zip(shape, arr.shape, strict=True):
            if want is not None and want != got:
                raise ValueError(f"{name} must have shape {_shape_str(shape)}, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite (no NaN or infinite entries)")
    return arr


def _shape_str(shape):
    inner = ", ".join("n" if s is None else str(s) for s in shape)
    return f"({inner},)" if len(shape) == 1 else f"({inner})"


def check_vector(x, name, n=3):
    """Check a finite vector of length ``n``; return it as a float array of shape ``(n,)``.

    Parameters
    ----------
    x : array_like, shape (n,)
        The value to check.
    name : str
        The argument's name, used in the error message.
    n : int, optional
        Required length (3 by default: a point or a direction of R^3).

    Returns
    -------
    numpy.ndarray, shape (n,)
    """
    return check_array(x, name, shape=(n,))


def check_matrix(x, name, rows=None, cols=None):
    """Check a finite 2-D array with the given number of rows and columns (``None``: any).

    Parameters
    ----------
    x : array_like, shape (rows, cols)
        The value to check.
    name : str
        The argument's name, used in the error message.
    rows, cols : int or None, optional
        Required numbers of rows and columns; ``None`` accepts any.

    Returns
    -------
    numpy.ndarray, shape (rows, cols)
    """
    return check_array(x, name, shape=(rows, cols))


def check_axis(axis, name="axis"):
    """Check a direction vector in R^3 and return it normalized.

    Parameters
    ----------
    axis : array_like, shape (3,)
        A direction; any nonzero length.
    name : str, optional
        The argument's name, used in the error message.

    Returns
    -------
    numpy.ndarray, shape (3,)
        The unit vector along ``axis``.

    Raises
    ------
    ValueError
        If the axis has the wrong shape, non-finite entries or (near) zero length.

    Examples
    --------
    >>> check_axis([0, 0, 2])
    array([0., 0., 1.])
    >>> check_axis([0, 0, 0], "a_r")
    Traceback (most recent call last):
    ...
    ValueError: a_r must be a nonzero axis, got length 0
    """
    a = check_vector(axis, name, 3)
    norm = float(np.linalg.norm(a))
    if norm <= TOL:
        raise ValueError(f"{name} must be a nonzero axis, got length {norm:.3g}")
    return a / norm


def check_rotation(R, name="R"):
    """Check a 3x3 rotation matrix (orthonormal, determinant +1) within :data:`TOL`-scaled bounds.

    Parameters
    ----------
    R : array_like, shape (3, 3), or None
        The rotation; ``None`` stands for the identity.
    name : str, optional
        The argument's name, used in the error message.

    Returns
    -------
    numpy.ndarray, shape (3, 3)
    """
    if R is None:
        return np.eye(3)
    R = check_matrix(R, name, 3, 3)
    if not np.allclose(R @ R.T, np.eye(3), atol=1e3 * TOL) or np.linalg.det(R) < 0:
        raise ValueError(f"{name} must be a rotation matrix (orthonormal, det +1)")
    return R


def check_index(j, n, name="j", of="joints"):
    """Check a 0-based index into a sequence of length ``n``; return it as ``int``.

    Parameters
    ----------
    j : int
        The index (0-based: the paper's joint 1 is ``j = 0``).
    n : int
        Length of the sequence indexed.
    name : str, optional
        The argument's name, used in the error message.
    of : str, optional
        What the sequence holds, for the error message (``"joints"``, ``"branches"``).

    Returns
    -------
    int

    Examples
    --------
    >>> check_index(3, 3, "branch", of="branches")
    Traceback (most recent call last):
    ...
    ValueError: branch = 3 is out of range for 3 branches (valid: 0..2)
    """
    if isinstance(j, bool) or not isinstance(j, int | np.integer):
        raise ValueError(f"{name} must be an integer index, got {j!r}")
    if not 0 <= j < n:
        raise ValueError(f"{name} = {j} is out of range for {n} {of} (valid: 0..{n - 1})")
    return int(j)


def check_indices(indices, n, name="active", of="joints"):
    """Check a non-empty sequence of distinct 0-based indices below ``n``; return a tuple.

    Parameters
    ----------
    indices : sequence of int
        The indices; none repeated.
    n : int
        Length of the sequence indexed.
    name : str, optional
        The argument's name, used in the error message.
    of : str, optional
        What the sequence holds, for the error message.

    Returns
    -------
    tuple of int
    """
    try:
        items = list(indices)
    except TypeError as exc:
        raise ValueError(f"{name} must be a sequence of indices of {of}") from exc
    if not items:
        raise ValueError(f"{name} must name at least one of the {of}")
    out = tuple(check_index(j, n, name, of) for j in items)
    if len(set(out)) != len(out):
        raise ValueError(f"{name} must not repeat an index, got {list(out)}")
    return out


def check_count(n, name):
    """Check a positive integer count (of poses, samples, ...); return it as ``int``.

    Parameters
    ----------
    n : int
        The count, at least 1 (``bool`` is refused).
    name : str
        The argument's name, used in the error message.

    Returns
    -------
    int
    """
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise ValueError(f"{name} must be a positive integer, got {n!r}")
    return int(n)


def check_seed(seed, name="seed"):
    """Check a seed of :func:`numpy.random.default_rng`: a non-negative integer.

    Parameters
    ----------
    seed : int
        At least 0 (``bool`` is refused).
    name : str, optional
        The argument's name, used in the error message.

    Returns
    -------
    int

    Examples
    --------
    >>> check_seed("x")
    Traceback (most recent call last):
    ...
    ValueError: seed must be a non-negative integer, got 'x'
    """
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ValueError(f"{name} must be a non-negative integer, got {seed!r}")
    return int(seed)


def check_number(x, name, what="number", minimum=None):
    """Check a finite real number (at least ``minimum`` if given); return it as ``float``.

    Parameters
    ----------
    x : float
        The value (``bool`` and strings are refused).
    name : str
        The argument's name, used in the error message.
    what : str, optional
        What the number is, for the error message (``"number of degrees"``, ``"length"``).
    minimum : float, optional
        Smallest value accepted.

    Returns
    -------
    float
    """
    bad = isinstance(x, bool) or not isinstance(x, int | float | np.integer | np.floating)
    if bad or not np.isfinite(x) or (minimum is not None and x < minimum):
        qualifier = "a non-negative " if minimum == 0 else "a "
        raise ValueError(f"{name} must be {qualifier}{what}, got {x!r}")
    return float(x)


def check_case(B, d, allow_zero=True):
    """Validate one failure case ``(B, d)``: the row ``B`` (3,) and the positive ``d``.

    Parameters
    ----------
    B : array_like, shape (3,)
        The row ``B = N^T C(p_r) R_r`` of eq. (10).
    d : float
        ``d = |N^T c_j|``, the jammed joint's share of the constraint (the denominator of
        eq. 12).
    allow_zero : bool, optional
        Whether a zero ``B`` (no backup axis restores the case) is accepted.

    Returns
    -------
    B : numpy.ndarray, shape (3,)
    d : float

    Raises
    ------
    ValueError
        If ``B`` is not a finite 3-vector (or is zero and ``allow_zero`` is false), or ``d`` is
        not a positive finite number.

    Examples
    --------
    >>> check_case([0, 1, 0], 0.0)
    Traceback (most recent call last):
    ...
    ValueError: d must be positive and finite, got 0.0
    """
    B = check_vector(B, "B", 3)
    if not allow_zero and float(np.linalg.norm(B)) <= TOL:
        raise ValueError("B is zero: no backup axis at this location restores the failure case")
    try:
        value = np.asarray(d, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"d must be a positive number, got {d!r}") from exc
    if value.shape != ():
        raise ValueError(f"d must be a positive number, got shape {value.shape}")
    if not np.isfinite(value) or value <= 0:
        raise ValueError(f"d must be positive and finite, got {d!r}")
    return B, float(value)


def check_cases(B, d, allow_zero_rows=False):
    """Validate the failure cases ``(B, d)``: ``B`` shape (K, 3), ``d`` shape (K,), ``K >= 1``.

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10), one per case.
    d : array_like, shape (K,)
        The positive ``d_g = |N^T c_j|`` of the cases (the denominators of eq. 12).
    allow_zero_rows : bool, optional
        Whether a zero row of ``B`` (a case no backup axis restores: its ratio is 0 for every
        axis) is accepted, as a map of the ratios accepts it.

    Returns
    -------
    B : numpy.ndarray, shape (K, 3)
    d : numpy.ndarray, shape (K,)

    Raises
    ------
    ValueError
        On wrong shapes, non-finite entries, ``K = 0``, a zero row of ``B`` (unless
        ``allow_zero_rows``: no backup axis helps in that case) or ``d[g] <= 0`` (a singular
        branch or ``J_a``).

    Examples
    --------
    >>> check_cases([[0, 1, 0]], [0.0])
    Traceback (most recent call last):
    ...
    ValueError: d[0] = 0: the ratio of eq. (12) is undefined (singular branch or J_a)
    """
    B = check_array(B, "B", ndim=2)
    if B.shape[1] != 3:
        raise ValueError(f"B must have shape (K, 3), got {B.shape}")
    K = B.shape[0]
    if K == 0:
        raise ValueError("B must hold at least one failure case (K = 0)")
    d = check_array(d, "d", shape=(K,))
    bad = np.flatnonzero(d <= 0)
    if bad.size:
        g = int(bad[0])
        raise ValueError(
            f"d[{g}] = {d[g]:.3g}: the ratio of eq. (12) is undefined (singular branch or J_a)"
        )
    if not allow_zero_rows:
        zero = np.flatnonzero(zero_rows(B))
        if zero.size:
            g = int(zero[0])
            raise ValueError(f"B[{g}] is zero: no backup axis at this location restores case {g}")
    return B, d


def zero_rows(B):
    """The rows of ``B`` that count as zero: a case no backup axis at the location restores.

    A row is zero when its length is at most ``TOL`` times the largest row's length (or
    ``TOL``, when every row is shorter than 1): the one zero-row rule of the cases ``(B, d)``.

    Parameters
    ----------
    B : numpy.ndarray, shape (K, 3)
        Rows ``B_g`` of eq. (10), already validated.

    Returns
    -------
    numpy.ndarray of bool, shape (K,)

    Examples
    --------
    >>> zero_rows(np.array([[1.0, 0.0, 0.0], [1e-12, 0.0, 0.0]])).tolist()
    [False, True]
    """
    norms = np.linalg.norm(B, axis=1)
    return norms <= TOL * max(1.0, float(norms.max()))


#: The twist dimensions the package handles: 3 for a planar task ``[omega_z; v_x; v_y]``,
#: 6 for a spatial one ``[omega; v]``.
TWIST_DIMS = (3, 6)


def check_twist_matrix(x, name, cols=None):
    """Check a finite matrix of twist columns: ``m`` rows with ``m`` in :data:`TWIST_DIMS`.

    Returns the float array; ``cols`` (optional) is the required number of columns.

    Parameters
    ----------
    x : array_like, shape (m, n)
        The matrix to check, one twist per column (``m`` = 3 planar, 6 spatial).
    name : str
        The argument's name, used in the error messages.
    cols : int, optional
        The required number of columns ``n``; any by default.

    Examples
    --------
    >>> check_twist_matrix(np.eye(3), "J").shape
    (3, 3)
    >>> check_twist_matrix(np.eye(4), "J")
    Traceback (most recent call last):
    ...
    ValueError: J must have shape (3, n) or (6, n) (planar or spatial twists), got (4, 4)
    """
    arr = check_array(x, name, ndim=2)
    if arr.shape[0] not in TWIST_DIMS:
        raise ValueError(
            f"{name} must have shape (3, n) or (6, n) (planar or spatial twists), got {arr.shape}"
        )
    if cols is not None and arr.shape[1] != cols:
        raise ValueError(f"{name} must have shape ({arr.shape[0]}, {cols}), got {arr.shape}")
    return arr


def check_polygon(x, name="region"):
    """Check a convex polygon in the plane, vertices ``(V, 2)`` in order; return them CCW.

    Parameters
    ----------
    x : array_like, shape (V, 2)
        The vertices, in boundary order (either sense).
    name : str, optional
        The argument's name, used in the error messages.

    Raises
    ------
    ValueError
        If there are fewer than three vertices, the area is zero, or the polygon is not convex
        (or its vertices are not in boundary order).

    Examples
    --------
    >>> check_polygon([[0, 0], [0, 1], [1, 0]])  # clockwise in, counterclockwise out
    array([[1., 0.],
           [0., 1.],
           [0., 0.]])
    >>> check_polygon([[0, 0], [2, 0], [2, 2], [1, 0.5], [0, 2]])
    Traceback (most recent call last):
    ...
    ValueError: region must be a convex polygon with its vertices in boundary order
    """
    V = check_array(x, name, shape=(None, 2))
    if V.shape[0] < 3:
        raise ValueError(f"{name} must have at least 3 vertices, got {V.shape[0]}")
    edges = np.roll(V, -1, axis=0) - V
    area2 = float(np.sum(V[:, 0] * np.roll(V[:, 1], -1) - np.roll(V[:, 0], -1) * V[:, 1]))
    scale = float(np.max(np.abs(edges))) ** 2
    if abs(area2) <= TOL * max(scale, TOL):
        raise ValueError(f"{name} must enclose a nonzero area")
    if area2 < 0:
        V, edges = V[::-1].copy(), np.roll(V[::-1], -1, axis=0) - V[::-1]
    turns = edges[:, 0] * np.roll(edges[:, 1], -1) - edges[:, 1] * np.roll(edges[:, 0], -1)
    if np.any(turns < -TOL * scale):
        raise ValueError(f"{name} must be a convex polygon with its vertices in boundary order")
    return V
