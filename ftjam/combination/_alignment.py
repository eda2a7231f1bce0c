"""Eqs. (17)-(19): the weighted axis set, its principal direction, the realignment, ``s_opt``."""

from __future__ import annotations

import numpy as np

from ..checks import (
    TOL,
    canonical_sign,
    check_array,
    check_cases,
)
from ..failure import axis_ratios
from ._weights import _check_axes

__all__ = [
    "weighted_axis_set",
    "principal_direction",
    "realign_axes",
    "resultant_axis",
    "optimal_ratios",
    "log_weight_opt",
]


def weighted_axis_set(S, log_w):
    r"""The weighted axis set of eq. (17), scaled so that the largest weight is 1.

    .. math::

        {}^{i}S_w = \pm\begin{bmatrix} {}^{i}w_1\,{}^{i}\mathbf{s}_1 & \cdots &
        {}^{i}w_k\,{}^{i}\mathbf{s}_k & \cdots \end{bmatrix}

    Columns are ``exp(log_w_k - max log_w) s_k``; scaling all weights by one factor changes no
    singular vector. If every weight is zero the result is the zero matrix.

    Parameters
    ----------
    S : array_like, shape (3, K)
    log_w : array_like, shape (K,)
        May contain ``-inf`` (zero weights), not NaN or ``+inf``.

    Returns
    -------
    numpy.ndarray, shape (3, K)
    """
    S = _check_axes(S, "S")
    log_w = np.asarray(log_w, dtype=float)
    if log_w.shape != (S.shape[1],):
        raise ValueError(f"log_w must have shape ({S.shape[1]},), got {log_w.shape}")
    if np.any(np.isnan(log_w)) or np.any(log_w == np.inf):
        raise ValueError("log_w must not contain NaN or +inf")
    top = float(log_w.max())
    if top == -np.inf:
        return np.zeros_like(S)
    return S * np.exp(log_w - top)


def principal_direction(S_w, tol=TOL):
    r"""The left singular vector ``u1(S_w)`` of the largest singular value, after eq. (17).

    .. math::

        {}^{i}S_w = U\,\Sigma\,V^{T},\qquad \mathbf{u}_1({}^{i}S_w) = U_{:,1}

    Parameters
    ----------
    S_w : array_like, shape (3, K)
    tol : float, optional
        ``u1`` is undetermined if ``sigma_1 = 0`` or ``sigma_1 - sigma_2 <= tol * sigma_1``.

    Returns
    -------
    u1 : numpy.ndarray, shape (3,)
        Unit vector with its first non-negligible component positive; the zero vector when
        undetermined.
    determined : bool
        False when ``u1`` is not unique (a tie).

    Examples
    --------
    >>> principal_direction(np.zeros((3, 2)))
    (array([0., 0., 0.]), False)
    """
    S_w = check_array(S_w, "S_w", shape=(3, None))
    if S_w.shape[1] == 0:
        raise ValueError("S_w must have at least one column")
    U, s, _ = np.linalg.svd(S_w, full_matrices=False)
    if s[0] <= 0.0:
        return np.zeros(3), False
    second = s[1] if s.size > 1 else 0.0
    if s[0] - second <= tol * s[0]:
        return np.zeros(3), False
    return canonical_sign(U[:, 0]), True


def realign_axes(S, u1, determined=True, tol=TOL):
    r"""Choose the sense of every ``s_k`` from ``u1``, the realignment after eq. (17).

    .. math::

        {}^{i}\mathbf{s}_k \leftarrow \operatorname{sign}\left(\mathbf{u}_1^{T}\,
        {}^{i}\mathbf{s}_k\right)\,{}^{i}\mathbf{s}_k

    Of ``+-s_k``, the sense with a negative product with ``u1(S_w)`` is eliminated. A vector
    with ``|u1 . s_k| <= tol``, or every vector when ``u1`` is undetermined, keeps the sense it
    was given (see the module notes on ties).

    Parameters
    ----------
    S : array_like, shape (3, K)
    u1 : array_like, shape (3,)
    determined : bool, optional
        Whether ``u1`` is unique (from :func:`principal_direction`).
    tol : float, optional

    Returns
    -------
    S_aligned : numpy.ndarray, shape (3, K)
    tied : numpy.ndarray of bool, shape (K,)
        The vectors whose sense could not be decided by ``u1``.

    Examples
    --------
    >>> S_al, tied = realign_axes(np.array([[1.0, -1.0], [0.0, 0.0], [0.0, 0.0]]), [1, 0, 0])
    >>> S_al[0], tied
    (array([1., 1.]), array([False, False]))
    """
    S = _check_axes(S, "S")
    K = S.shape[1]
    if not determined:
        return S.copy(), np.ones(K, dtype=bool)
    u1 = check_array(u1, "u1", shape=(3,))
    dots = u1 @ S
    tied = np.abs(dots) <= tol
    sense = np.where(dots < 0, -1.0, 1.0)
    sense[tied] = 1.0
    return S * sense, tied


def resultant_axis(S_aligned, weights=None):
    r"""The resultant of the realigned axes, eq. (18).

    .. math::

        {}^{i}\mathbf{s}_{opt} = \frac{\sum_k {}^{i}\mathbf{s}_k}{\left\|\sum_k {}^{i}\mathbf{s}_k
        \right\|}

    Parameters
    ----------
    S_aligned : array_like, shape (3, K)
    weights : array_like, shape (K,), optional
        Weighted-sum variant ``sum_k w_k s_k`` (not the paper's method; offered for comparison).

    Returns
    -------
    s : numpy.ndarray, shape (3,)
        Unit vector, or the zero vector when the sum vanishes (the caller decides the fallback).
    """
    S = _check_axes(S_aligned, "S_aligned")
    if weights is None:
        total = S.sum(axis=1)
    else:
        w = check_array(weights, "weights", shape=(S.shape[1],))
        total = S @ w
    norm = float(np.linalg.norm(total))
    scale = float(S.shape[1]) if weights is None else max(float(np.abs(w).sum()), TOL)
    if norm <= TOL * scale:
        return np.zeros(3)
    return total / norm


def optimal_ratios(B, d, s):
    r"""Ratios of every case for one backup axis ``s``, eq. (19): ``f_{k,opt} = |B_k . s| / d_k``.

    .. math::

        {}^{i}\mathbf{f}_{opt} = \begin{bmatrix} {}^{i}f_{1,opt} & \cdots &
        {}^{i}f_{n_{ia}\times c_t, opt}\end{bmatrix}^T

    A ratio with ``|cos(B_k, s)| <= TOL`` is exactly 0 (the zero rule of the module notes).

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
    >>> optimal_ratios([[0, -0.5, 0], [1, 0, 0]], [1, 1], [0, 1, 0])
    array([0.5, 0. ])
    """
    B, d = check_cases(B, d)
    s = check_array(s, "s", shape=(3,))
    if abs(float(np.linalg.norm(s)) - 1.0) > 1e3 * TOL:
        raise ValueError("s must be a unit axis")
    return axis_ratios(B, d, s)  # the one zero rule (ftjam.failure)


def log_weight_opt(f_opt):
    r"""Log of the weight of ``s_opt``, eq. (20): ``log w_opt = sum_k log f_{k,opt}``.

    .. math::

        {}^{i}w_{opt} = \prod_{k=1}^{n_{ia}\times c_t} {}^{i}f_{k,opt}

    Parameters
    ----------
    f_opt : array_like, shape (K,)
        The non-negative ratios ``f_{k,opt}`` of eq. (19); a zero gives ``-inf``.

    Examples
    --------
    >>> float(log_weight_opt([1.0, np.e]))
    1.0
    """
    f = check_array(f_opt, "f_opt", ndim=1)
    if np.any(f < 0):
        raise ValueError("f_opt must be non-negative")
    with np.errstate(divide="ignore"):
        return float(np.sum(np.log(f)))
