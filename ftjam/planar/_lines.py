"""Force lines and distances: one planar failure case and its ratio, eqs. (5), (7), (12).

The constraint wrench ``N = [n_z; F_x; F_y]`` of a jammed planar branch is a force along a
line (:func:`force_line`); the backup's projection ``N^T c_r`` is affine in its location
(:func:`planar_backup_affine`), and the ratio of eq. (12) is a ratio of distances to that line
(:func:`planar_failure_case`, :func:`planar_ratio`, :func:`force_line_distance`).
"""

from __future__ import annotations

import numpy as np

from ..checks import TOL, check_array, check_vector
from ..failure import constraint_wrench, jammed_projection
from ..jacobians import (
    _check_square_branch,
    branch_jacobian,  # noqa: F401 (the example of planar_failure_case)
)

__all__ = [
    "cross2",
    "force_line",
    "force_line_distance",
    "planar_backup_affine",
    "planar_failure_case",
    "planar_ratio",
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


def _check_points(A, name="A"):
    """Points of the plane, shape (..., 2): the locations at which a planar ratio is evaluated."""
    A = check_array(A, name)
    if A.ndim == 0 or A.shape[-1] != 2:
        raise ValueError(f"{name} must have shape (..., 2), got {A.shape}")
    return A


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
    A = _check_points(A)
    out = np.abs(A @ w + b) / d
    return float(out) if out.ndim == 0 else out
