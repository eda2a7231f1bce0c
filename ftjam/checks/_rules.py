"""The sense rule and the tie rule: the decisions that floating-point noise must not flip."""

from __future__ import annotations

import warnings

import numpy as np

from ._tolerances import TOL
from ._validators import check_array, check_axis

__all__ = [
    "canonical_sign",
    "canonical_axis",
    "tied_with_best",
    "lexicographic_largest",
    "lexicographic_first",
    "choose_axis",
    "distinct_axes",
    "rank_by_score",
]


def canonical_sign(v, tol=TOL):
    """Return ``v`` with the sign that makes its first non-negligible component positive.

    A component counts as non-negligible when its magnitude exceeds ``tol`` times the largest
    magnitude. This is the deterministic sense rule for null-space bases: the basis vector of a
    one-dimensional null space is defined only up to sign, and this rule fixes it.

    Parameters
    ----------
    v : array_like, shape (..., n)
        One vector, or a batch with the vectors along the last axis (each signed on its own).
    tol : float, optional
        Relative size below which a component counts as negligible (:data:`TOL`).

    Returns
    -------
    numpy.ndarray, shape (..., n)
        A zero vector stays zero; ``-0.0`` becomes ``0.0``.

    Examples
    --------
    >>> canonical_sign([0.0, -0.5, 0.2])
    array([ 0. ,  0.5, -0.2])
    >>> canonical_sign([[0.0, -0.5, 0.2], [1.0, 2.0, 0.0]])
    array([[ 0. ,  0.5, -0.2],
           [ 1. ,  2. ,  0. ]])
    """
    v = np.asarray(v, dtype=float)
    if v.size == 0:
        return v.copy()
    mag = np.abs(v)
    scale = mag.max(axis=-1, keepdims=True)
    first = np.argmax(mag > tol * scale, axis=-1)[..., None]
    lead = np.take_along_axis(v, first, axis=-1)
    return v * np.where(lead < 0, -1.0, 1.0) + 0.0  # + 0.0 turns -0.0 into 0.0


def canonical_axis(axis, name="axis"):
    """The unit axis along ``axis`` in the canonical sense of :func:`canonical_sign`.

    Parameters
    ----------
    axis : array_like, shape (3,)
        A nonzero direction (any length, either sense).
    name : str, optional
        The argument's name, used in the error message.

    Returns
    -------
    numpy.ndarray, shape (3,)

    Examples
    --------
    >>> canonical_axis([0, -2, 0])
    array([0., 1., 0.])
    """
    return canonical_sign(check_axis(axis, name))


def tied_with_best(values, tol=TOL):
    """Mask of the scores tied with the largest: within ``tol * max(1, |best|)`` of it.

    Scores may be ``-inf`` (a zero weight); when every score is ``-inf`` they are all tied.

    Parameters
    ----------
    values : array_like, shape (n,)
        Scores, larger is better (NaN and ``+inf`` are refused).
    tol : float, optional
        Relative tolerance (:data:`TOL`).

    Returns
    -------
    numpy.ndarray of bool, shape (n,)

    Examples
    --------
    >>> tied_with_best([1.0, 1.0 + 1e-13, 0.5])
    array([ True,  True, False])
    >>> tied_with_best([-np.inf, -np.inf])
    array([ True,  True])
    """
    v = np.asarray(values, dtype=float)
    if v.ndim != 1 or v.size == 0:
        raise ValueError(f"values must be a non-empty 1-D array, got shape {v.shape}")
    if np.any(np.isnan(v)) or np.any(v == np.inf):
        raise ValueError("values must not hold NaN or +inf")
    top = float(v.max())
    if top == -np.inf:
        return np.ones(v.size, dtype=bool)
    return v >= top - tol * max(1.0, abs(top))


def lexicographic_largest(vectors, tol=TOL):
    """Index of the lexicographically largest row, components within ``tol`` counting as equal.

    The tie rule's deterministic choice (the largest, not the first, in lexicographic order):
    keep the rows whose first component is within ``tol``
    (times the largest magnitude) of the largest first component, then the same on the second
    component among them, and so on; of the rows left (equal within ``tol``), the first.

    Parameters
    ----------
    vectors : array_like, shape (n, m)
    tol : float, optional
        Relative tolerance (:data:`TOL`).

    Returns
    -------
    int

    Examples
    --------
    >>> lexicographic_largest([[0.5, -0.8, 0.1], [0.5, 0.8, 0.1], [0.4, 0.9, 0.0]])
    1
    """
    V = check_array(vectors, "vectors", ndim=2)
    if V.shape[0] == 0:
        raise ValueError("vectors must hold at least one row")
    scale = max(float(np.abs(V).max()), 1e-300)
    keep = np.arange(V.shape[0])
    for c in range(V.shape[1]):
        col = V[keep, c]
        keep = keep[col >= col.max() - tol * scale]
    return int(keep[0])


def lexicographic_first(vectors, tol=TOL):
    """Deprecated name of :func:`lexicographic_largest` (which it calls), kept for old code.

    The name said "first" of a rule that returns the lexicographically *largest* row; it warns
    with a :class:`DeprecationWarning`.

    Parameters
    ----------
    vectors : array_like, shape (n, m)
    tol : float, optional

    Returns
    -------
    int
    """
    warnings.warn(
        "lexicographic_first is deprecated; use lexicographic_largest (the same rule: the "
        "lexicographically largest row)",
        DeprecationWarning,
        stacklevel=2,
    )
    return lexicographic_largest(vectors, tol)


def distinct_axes(axes, tol=TOL):
    """The axes as distinct lines, canonical sense, in order of first appearance.

    Two axes are the same line when ``1 - |a . b| <= tol``.

    Parameters
    ----------
    axes : array_like, shape (n, 3)
        Nonzero directions (normalized here).
    tol : float, optional
        Tolerance (:data:`TOL`).

    Returns
    -------
    numpy.ndarray, shape (n_distinct, 3)

    Examples
    --------
    >>> distinct_axes([[0, 0, 1], [0, 0, -1], [1, 0, 0]])
    array([[0., 0., 1.],
           [1., 0., 0.]])
    """
    A = check_array(axes, "axes", shape=(None, 3))
    out = []
    for k, a in enumerate(A):
        u = canonical_axis(a, f"axes[{k}]")
        if all(1.0 - abs(float(u @ v)) > tol for v in out):
            out.append(u)
    return np.array(out).reshape(-1, 3)


def choose_axis(axes, values=None, tol=TOL):
    """The tie rule for axes: the tied alternatives, the chosen one first.

    With ``values``, the candidates are the axes whose value is tied with the best
    (:func:`tied_with_best`); they are reduced to distinct lines (:func:`distinct_axes`) and
    ordered by :func:`lexicographic_largest` in the canonical sense: the first row is the one
    the package returns, the others are its tied alternatives (e.g. mirror twins of a
    symmetric manipulator).

    Parameters
    ----------
    axes : array_like, shape (n, 3)
        Candidate axes.
    values : array_like, shape (n,), optional
        Their scores, larger is better; all candidates are tied if omitted.
    tol : float, optional
        Tolerance (:data:`TOL`).

    Returns
    -------
    numpy.ndarray, shape (n_tied, 3)
        Unit axes in the canonical sense; row 0 is the choice.

    Examples
    --------
    >>> choose_axis([[0.6, -0.8, 0.0], [-0.6, -0.8, 0.0], [1.0, 0.0, 0.0]], [1.0, 1.0, 0.2])
    array([[ 0.6,  0.8,  0. ],
           [ 0.6, -0.8,  0. ]])
    """
    A = check_array(axes, "axes", shape=(None, 3))
    if A.shape[0] == 0:
        raise ValueError("axes must hold at least one axis")
    if values is not None:
        v = np.asarray(values, dtype=float)  # -inf (a zero weight) is a valid score
        if v.shape != (A.shape[0],):
            raise ValueError(f"values must have shape ({A.shape[0]},), got {v.shape}")
        A = A[tied_with_best(v, tol)]
    U = distinct_axes(A, tol)
    order = []
    rest = list(range(U.shape[0]))
    while rest:
        k = rest[lexicographic_largest(U[rest], tol)]
        order.append(k)
        rest.remove(k)
    return U[order]


def rank_by_score(names, scores, tol=TOL):
    """Rank named items by score, best first, with the tie rule: tied scores go by name.

    Scores are compared with a tolerance: walking down the sorted scores, an item whose score
    is within ``tol * max(1, |s|)`` of the first score of the current group joins that group
    (all ``-inf`` scores form one group). Within a group the items are ordered by name, so the
    ranking cannot depend on rounding noise or on the order the items were given in.

    Parameters
    ----------
    names : sequence of str
        Distinct names of the items.
    scores : array_like, shape (n,)
        Their scores, larger is better (``-inf`` allowed).
    tol : float, optional
        Relative tolerance (:data:`TOL`).

    Returns
    -------
    order : list of str
        The names, best first.
    groups : list of tuple of str
        The groups of tied items (score within tolerance), in rank order; a group of one is
        an item without a tie.

    Examples
    --------
    >>> rank_by_score(["b", "a", "c"], [1.0, 1.0 + 1e-14, 2.0])
    (['c', 'a', 'b'], [('c',), ('a', 'b')])
    """
    names = [str(n) for n in names]
    v = np.asarray(scores, dtype=float)
    if v.shape != (len(names),):
        raise ValueError(f"scores must have shape ({len(names)},), got {v.shape}")
    if len(set(names)) != len(names):
        raise ValueError(f"names must be distinct, got {names}")
    if np.any(np.isnan(v)) or np.any(v == np.inf):
        raise ValueError("scores must not hold NaN or +inf")
    order = sorted(range(len(names)), key=lambda k: (-v[k], names[k]))
    groups, top = [], None
    for k in order:
        same = groups and (
            (top == -np.inf and v[k] == -np.inf)
            or (top != -np.inf and v[k] >= top - tol * max(1.0, abs(top)))
        )
        if same:
            groups[-1].append(names[k])
        else:
            groups.append([names[k]])
            top = v[k]
    groups = [tuple(sorted(g)) for g in groups]
    return [n for g in groups for n in g], groups
