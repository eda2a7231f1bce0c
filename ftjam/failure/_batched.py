"""The batched core of eqs. (7)-(10): constraint wrenches, projections and rows over many poses."""

from __future__ import annotations

import numpy as np

from ..checks import (
    TOL,
    canonical_sign,
    check_array,
    check_index,
)

__all__ = [
    "BACKUP_TYPES",
    "batched_constraint_wrenches",
    "batched_jammed_projections",
    "batched_backup_rows",
    "batched_failure_cases",
]

# ------------------------------------------------------------------------------------------
# The batched core: every single-case function below calls these on a batch of one
# ------------------------------------------------------------------------------------------


def _labels(M, single):
    """Names of the batch members in error messages: ``J`` alone, or ``J[k]``."""
    return (lambda k: "J") if single else (lambda k: f"J[{k}]")


def _null_wrenches(J, j, single=False):
    """Core of eq. (7) on validated ``J`` of shape (M, m, n): unit ``N``, shape (M, m).

    One SVD per member of the jammed branch (``J`` without column ``j``); the last left
    singular vector spans the null space of its transpose when that space is one-dimensional.
    """
    M, m, n = J.shape
    label = _labels(M, single)
    Jr = np.delete(J, j, axis=2)
    U, s, _ = np.linalg.svd(Jr, full_matrices=True)
    if s.shape[1]:
        rank = np.sum(s > TOL * np.maximum(s[:, :1], 1.0), axis=1)
    else:
        rank = np.zeros(M, dtype=int)
    nullity = m - rank
    bad = np.flatnonzero(nullity != 1)
    if bad.size:
        k = int(bad[0])
        raise ValueError(
            f"{label(k)} is singular: the null space of {label(k)} without column j={j} must be "
            f"one-dimensional, but it has dimension {int(nullity[k])} (healthy columns: {n - 1}, "
            f"rank {int(rank[k])}); the branch is singular or does not have {m} joints"
        )
    return canonical_sign(U[:, :, -1])


def _projections(J, j, N, single=False):
    """``d = |N^T c_j|`` on validated ``J`` (M, m, n) and ``N`` (M, m); zero is an error."""
    c = J[:, :, j]
    d = np.abs(np.einsum("mk,mk->m", N, c))
    bad = np.flatnonzero(d <= TOL * np.maximum(1.0, np.linalg.norm(c, axis=1)))
    if bad.size:
        k = int(bad[0])
        raise ValueError(
            f"{_labels(J.shape[0], single)(k)} is singular: N^T c_j = 0 for j={j}, so J_a does "
            "not exist at that pose"
        )
    return d


def _rows(N, p, R=None, backup="R"):
    """``B = (N_omega + p x N_f) R`` on validated ``N`` (M, 6), ``p`` (M, 3), ``R`` (M, 3, 3).

    For a prismatic backup (column ``[0; u]``) the row is ``N_f R``: the force, without ``p``.
    """
    row = N[:, 3:].copy() if backup == "P" else N[:, :3] + np.cross(p, N[:, 3:])
    return row if R is None else np.einsum("mi,mij->mj", row, R)


#: The backup joint types: ``"R"`` (revolute, column ``[a; a x p]``, the paper's) and ``"P"``
#: (prismatic, column ``[0; u]``).
BACKUP_TYPES = ("R", "P")


def _check_backup_type(backup):
    if backup not in BACKUP_TYPES:
        raise ValueError(f"backup must be a joint type 'R' or 'P', got {backup!r}")
    return backup


def _check_batch(J, name="J"):
    J = check_array(J, name, ndim=3)
    if J.shape[0] == 0:
        raise ValueError(f"{name} must hold at least one branch Jacobian, got shape {J.shape}")
    if J.shape[1] not in (3, 6):
        raise ValueError(
            f"{name} must have shape (M, 6, n) (or (M, 3, n) in the plane), got {J.shape}"
        )
    return J


def batched_constraint_wrenches(J, j):
    r"""Constraint wrenches ``N`` (eq. 7) and ``d = |N^T c_j|`` of a batch of branches.

    .. math::

        N\left({}^{i}_{-j}J^{T}\right) \in nsp\left({}^{i}_{-j}J^{T}\right),\qquad
        d = \left|N^{T}\mathbf{c}_j\right|

    for every member of the batch at once (one SVD per member of the jammed branch), with the
    sense of :func:`~ftjam.checks.canonical_sign`. This is the one implementation of eq. (7):
    :func:`~ftjam.failure.constraint_wrench` and :func:`~ftjam.failure.jammed_projection` call
    it on a batch of one. The
    jammed joint may be revolute (column ``[a; a x p]``) or prismatic (``[0; u]``).

    Parameters
    ----------
    J : array_like, shape (M, 6, 6)
        Healthy branch Jacobians, one per pose (``(M, 3, 3)`` for planar branches).
    j : int
        0-based index of the jammed joint.

    Returns
    -------
    N : numpy.ndarray, shape (M, 6)
        Unit wrenches.
    d : numpy.ndarray, shape (M,)

    Raises
    ------
    ValueError
        If a member is singular (the null space is not one-dimensional, or ``d = 0``); the
        message names the member, ``J[k]``.

    Examples
    --------
    >>> N, d = batched_constraint_wrenches(np.eye(6)[None], 4)
    >>> N, d
    (array([[0., 0., 0., 0., 1., 0.]]), array([1.]))
    """
    J = _check_batch(J)
    j = check_index(j, J.shape[2], "j")
    N = _null_wrenches(J, j)
    return N, _projections(J, j, N)


def batched_jammed_projections(J, j, N):
    r"""``d = |N^T c_j|`` for a batch of branches and their constraint wrenches.

    .. math::

        d = \left|N\left({}^{i}_{-j}J^{T}\right)^{T}\mathbf{c}_j\right|

    Parameters
    ----------
    J : array_like, shape (M, 6, 6)
    j : int
    N : array_like, shape (M, 6)

    Returns
    -------
    numpy.ndarray, shape (M,)

    Raises
    ------
    ValueError
        If some ``d`` is zero within tolerance (a singular branch); the message names it.
    """
    J = _check_batch(J)
    j = check_index(j, J.shape[2], "j")
    N = check_array(N, "N", shape=(J.shape[0], J.shape[1]))
    return _projections(J, j, N)


def batched_backup_rows(N, p, R=None, backup="R"):
    r"""The rows ``B = N^T C(p_r) R_r`` of eqs. (9)-(10) for a batch of poses.

    .. math::

        {}^{i}_{-j+r}B_c = N^{T} C\,{}^{i}(R_r)_{c_0,c},\qquad
        N^{T} C(\mathbf{p}) = \mathbf{N}_\omega + \mathbf{p}\times\mathbf{N}_f

    with ``N = [N_omega; N_f]``. A backup on the fixed base has ``R_r = I``; one on a moving
    link has the rotation of that link from the design pose, eq. (9).

    A **prismatic** backup (``backup="P"``) has the column ``c_r = [0; u]`` (eq. 5 with the
    rotation part zero), so ``N^T c_r = N_f . (R_r u)`` and its row is ``B = N_f^T R_r``: the
    constraint force, independent of ``p``. Its best direction (eq. 11) lies along the force,
    wherever the slider is.

    Parameters
    ----------
    N : array_like, shape (M, 6)
    p : array_like, shape (M, 3)
        ``p_r = P - A_r`` at each pose (unused by a prismatic backup).
    R : array_like, shape (M, 3, 3), optional
        ``(R_r)_{c_0,c}`` at each pose; identity (a backup on the base) if omitted.
    backup : {"R", "P"}, optional
        The backup joint's type: revolute (the paper's) or prismatic.

    Returns
    -------
    numpy.ndarray, shape (M, 3)

    Examples
    --------
    >>> batched_backup_rows([[0, 0, 0, 0, 1, 0]], [[0.3, 0, 0.4]])
    array([[-0.4,  0. ,  0.3]])
    >>> batched_backup_rows([[0, 0, 0, 0, 1, 0]], [[0.3, 0, 0.4]], backup="P")
    array([[0., 1., 0.]])
    """
    N = check_array(N, "N", shape=(None, 6))
    p = check_array(p, "p", shape=(N.shape[0], 3))
    if R is not None:
        R = check_array(R, "R", shape=(N.shape[0], 3, 3))
    return _rows(N, p, R, _check_backup_type(backup))


def batched_failure_cases(J, j, p, R=None, backup="R"):
    r"""The pairs ``(B, d)`` of eqs. (7)-(10) for a batch of poses of one branch and joint.

    .. math::

        B = N^{T} C(\mathbf{p}_r)\,R_r,\qquad d = \left|N^{T}\mathbf{c}_j\right|,\qquad
        {}^{i}f(\mathbf{a}) = \frac{|B\,\mathbf{a}|}{d}

    Parameters
    ----------
    J : array_like, shape (M, 6, 6)
        Healthy branch Jacobians (any joint types; the jammed one revolute or prismatic).
    j : int
        0-based index of the jammed joint.
    p : array_like, shape (M, 3)
        ``p_r = P - A_r`` of the backup location at each pose.
    R : array_like, shape (M, 3, 3), optional
        ``(R_r)_{c_0,c}`` of eq. (9) (a backup on a moving link); identity if omitted.
    backup : {"R", "P"}, optional
        The backup joint's type (:func:`batched_backup_rows`): for ``"P"``, ``B = N_f^T R_r``.

    Returns
    -------
    B : numpy.ndarray, shape (M, 3)
    d : numpy.ndarray, shape (M,)

    Examples
    --------
    >>> B, d = batched_failure_cases(np.eye(6)[None], 4, [[0.3, 0, 0.4]])
    >>> B, d
    (array([[-0.4,  0. ,  0.3]]), array([1.]))
    """
    J = _check_batch(J)
    if J.shape[1] != 6:
        raise ValueError(f"J must have shape (M, 6, 6) for a backup row, got {J.shape}")
    N, d = batched_constraint_wrenches(J, j)
    return batched_backup_rows(N, p, R, backup), d
