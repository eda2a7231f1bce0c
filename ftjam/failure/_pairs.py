r"""Two backups for two jams of one branch: the bilinear form ``s1^T M s2`` and its optimum.

With two joints of a branch jammed, ``N = [N_1, N_2]`` (``6 x 2``, :func:`jam_wrenches`) and two
backups at locations 1 and 2 (backup 1 takes the place of ``jammed[0]``), each backup column is
linear in its axis: ``N_a^T c_b = B_ab s_b``, with ``B_ab`` the row of eq. (10) of wrench column
``a`` at location ``b`` (:func:`~ftjam.failure.batched_backup_rows`). So

.. math::

    \det\left(N^{T} C_r\right) =
    \begin{vmatrix} B_{11}\mathbf{s}_1 & B_{12}\mathbf{s}_2 \\
    B_{21}\mathbf{s}_1 & B_{22}\mathbf{s}_2 \end{vmatrix}
    = \mathbf{s}_1^{T} M \mathbf{s}_2,\qquad
    M = B_{11}^{T} B_{22} - B_{21}^{T} B_{12}

(outer products of the rows), a bilinear form in the two axes, and the ratio of the pair is
``|s1^T M s2| / d`` with ``d = |det(N^T C_j)|``. Its maximum over unit axes is the largest
singular value of ``M`` over ``d``, at the first pair of singular vectors: a closed form
(:func:`optimal_backup_pair`). ``M`` has rank at most two; the ratio is zero exactly when
``s2`` is orthogonal to ``M^T s1``, the place a second backup must not go.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..checks import TOL, canonical_sign, check_array, check_number
from ._batched import _check_backup_type, _rows
from ._jams import _check_jammed, _check_not_all, _check_square_batch, _wrench_core

__all__ = [
    "jam_pair_matrix",
    "batched_pair_cases",
    "pair_ratios",
    "BackupPair",
    "optimal_backup_pair",
]


def _check_backups(backups):
    if isinstance(backups, str) or not hasattr(backups, "__len__") or len(backups) != 2:
        raise ValueError(f"backups must be a pair of joint types, e.g. ('R', 'R'), got {backups!r}")
    return tuple(_check_backup_type(b) for b in backups)


def _batch_of(x, name, P, tail, single):
    """``x`` of shape ``tail`` (one pose, broadcast) or ``(P,) + tail``."""
    x = check_array(x, name)
    if single:
        return check_array(x, name, shape=tail)[None]
    if x.shape == tail:
        return np.broadcast_to(x, (P,) + tail)
    return check_array(x, name, shape=(P,) + tail)


def _pair_core(N, p1, p2, R1, R2, backups):
    """``M`` (P, 3, 3) on validated ``N`` (P, 6, 2) and locations."""
    B = [
        [
            _rows(N[:, :, a], p, R, kind)
            for p, R, kind in ((p1, R1, backups[0]), (p2, R2, backups[1]))
        ]
        for a in (0, 1)
    ]
    return np.einsum("pi,pj->pij", B[0][0], B[1][1]) - np.einsum("pi,pj->pij", B[1][0], B[0][1])


def jam_pair_matrix(N, p1, p2, R1=None, R2=None, backups=("R", "R")):
    r"""The matrix ``M`` of the bilinear form ``det(N^T C_r) = s1^T M s2`` of two backups.

    .. math::

        M = B_{11}^{T} B_{22} - B_{21}^{T} B_{12},\qquad
        B_{ab} = N_a^{T} C(\mathbf{p}_b)\,R_b

    ``B_ab`` is the row of eq. (10) of wrench column ``a`` of ``N`` at backup location ``b``
    (for a prismatic backup, ``N_{a,f}^T R_b``). Backup 1 takes the place of the first jammed
    joint (the first column of ``N``'s ``C_j``), backup 2 of the second.

    Parameters
    ----------
    N : array_like, shape (6, 2) or (P, 6, 2)
        The wrench bases of :func:`jam_wrenches` or :func:`batched_jam_wrenches`.
    p1, p2 : array_like, shape (3,) or (P, 3)
        ``p_r = P - A_r`` of the two backup locations (one value for every pose, or one per
        pose).
    R1, R2 : array_like, shape (3, 3) or (P, 3, 3), optional
        ``(R_r)_{c_0,c}`` of eq. (9) of each location; identity (a backup on the base) if
        omitted.
    backups : pair of {"R", "P"}, optional
        The two backups' joint types.

    Returns
    -------
    numpy.ndarray, shape (3, 3) or (P, 3, 3)

    Examples
    --------
    >>> N = np.eye(6)[:, [0, 4]]  # a moment about x and a force along y
    >>> jam_pair_matrix(N, [0, 0, 0], [0, 0, 1.0])
    array([[-1.,  0.,  0.],
           [ 0.,  0.,  0.],
           [ 0.,  0.,  0.]])
    """
    N = check_array(N, "N")
    single = N.ndim == 2
    if N.shape[-2:] != (6, 2) or N.ndim not in (2, 3):
        raise ValueError(f"N must have shape (6, 2) or (P, 6, 2), got {N.shape}")
    N = N[None] if single else N
    P = N.shape[0]
    p1 = _batch_of(p1, "p1", P, (3,), single)
    p2 = _batch_of(p2, "p2", P, (3,), single)
    R1 = None if R1 is None else _batch_of(R1, "R1", P, (3, 3), single)
    R2 = None if R2 is None else _batch_of(R2, "R2", P, (3, 3), single)
    M = _pair_core(N, p1, p2, R1, R2, _check_backups(backups)) + 0.0
    return M[0] if single else M


def batched_pair_cases(J, jammed, p1, p2, R1=None, R2=None, backups=("R", "R")):
    r"""The pairs ``(M, d)`` of two jams of one branch over poses: the analogue of ``(B, d)``.

    .. math::

        f(\mathbf{s}_1, \mathbf{s}_2) = \frac{|\mathbf{s}_1^{T} M \mathbf{s}_2|}{d},\qquad
        d = \left|\det\left(N^{T} C_j\right)\right|

    Parameters
    ----------
    J : array_like, shape (P, 6, 6)
        Healthy branch Jacobians.
    jammed : sequence of int
        The two jammed joints; backup 1 replaces ``jammed[0]``, backup 2 ``jammed[1]``.
    p1, p2, R1, R2, backups
        As in :func:`jam_pair_matrix`, per pose.

    Returns
    -------
    M : numpy.ndarray, shape (P, 3, 3)
    d : numpy.ndarray, shape (P,)

    Examples
    --------
    >>> M, d = batched_pair_cases(np.eye(6)[None], [0, 4], [0, 0, 0], [0, 0, 1.0])
    >>> M[0, 0, 0], d
    (np.float64(-1.0), array([1.]))
    """
    J = _check_square_batch(J)
    if J.shape[1] != 6:
        raise ValueError(f"J must have shape (P, 6, 6) for a pair of backup rows, got {J.shape}")
    jammed = _check_jammed(jammed, 6)
    _check_not_all(jammed, 6)
    if len(jammed) != 2:
        raise ValueError(f"jammed must name two joints for a pair of backups, got {list(jammed)}")
    N, R = _wrench_core(J, jammed)
    d = np.prod(np.diagonal(R, axis1=1, axis2=2), axis=1)
    return jam_pair_matrix(N, p1, p2, R1, R2, backups), d


def _check_pair_case(M, d):
    M = check_array(M, "M", shape=(3, 3))
    d = check_number(d, "d", minimum=0.0)
    if not d > 0.0:
        raise ValueError(f"d must be positive (a regular branch), got {d}")
    return M, d


def pair_ratios(M, d, s1, s2):
    r"""The ratios ``|s1^T M s2| / d`` of a pair of backups at unit axes, batched.

    .. math::

        f(\mathbf{s}_1, \mathbf{s}_2) = \frac{|\mathbf{s}_1^{T} M \mathbf{s}_2|}{d}

    Parameters
    ----------
    M : array_like, shape (3, 3)
        :func:`jam_pair_matrix` at one pose.
    d : float
        ``|det(N^T C_j)|``, positive.
    s1, s2 : array_like, shape (..., 3)
        Axes of the two backups (normalized here), broadcast against each other.

    Returns
    -------
    numpy.ndarray, shape (...)

    Examples
    --------
    >>> float(pair_ratios(np.diag([2.0, 1.0, 0.0]), 0.5, [1, 0, 0], [1, 1, 0]))
    2.82842712474619
    """
    M, d = _check_pair_case(M, d)
    s = []
    for name, v in (("s1", s1), ("s2", s2)):
        v = check_array(v, name)
        if v.ndim == 0 or v.shape[-1] != 3:
            raise ValueError(f"{name} must have shape (..., 3), got {v.shape}")
        n = np.linalg.norm(v, axis=-1, keepdims=True)
        if np.any(n == 0.0):
            raise ValueError(f"{name} must hold nonzero axes")
        s.append(v / n)
    return np.abs(np.einsum("...i,ij,...j->...", s[0], M, s[1])) / d


@dataclass(frozen=True, eq=False)
class BackupPair:
    """The optimal pair of backup axes at one pose (:func:`optimal_backup_pair`).

    Parameters
    ----------
    s1 : numpy.ndarray, shape (3,)
        Axis of backup 1 (it replaces the first jammed joint), unit, in the canonical sense of
        :func:`~ftjam.checks.canonical_sign`.
    s2 : numpy.ndarray, shape (3,)
        Axis of backup 2, unit, canonical sense.
    ratio : float
        The ratio of the pair at these axes, ``sigma_1(M) / d``.
    unique : bool
        Whether the optimal pair is unique up to the senses: false when the two nonzero
        singular values of ``M`` are equal within ``TOL`` (every ``s1`` of their plane, with
        ``s2 = M^T s1 / |M^T s1|``, is then optimal; the pair returned is the SVD's).
    """

    s1: np.ndarray
    s2: np.ndarray
    ratio: float
    unique: bool


def optimal_backup_pair(M, d):
    r"""The pair of unit backup axes that maximizes ``|s1^T M s2| / d``: closed form by the SVD.

    .. math::

        \max_{|\mathbf{s}_1| = |\mathbf{s}_2| = 1}
        \frac{|\mathbf{s}_1^{T} M \mathbf{s}_2|}{d} = \frac{\sigma_1(M)}{d},\qquad
        \mathbf{s}_1 = \mathbf{u}_1,\ \mathbf{s}_2 = \mathbf{v}_1

    the two-jam form of eq. (11): for fixed ``s1`` the best ``s2`` is ``M^T s1 / |M^T s1|``
    (eq. 11 with the row ``M^T s1``), and the maximum of ``|M^T s1|`` over unit ``s1`` is the
    largest singular value.

    Parameters
    ----------
    M : array_like, shape (3, 3)
        :func:`jam_pair_matrix` at one pose.
    d : float
        ``|det(N^T C_j)|`` (:func:`jammed_determinant`), positive.

    Returns
    -------
    BackupPair
        ``s1``, ``s2`` (canonical senses: the ratio does not depend on them), ``ratio`` and
        ``unique``.

    Raises
    ------
    ValueError
        If ``M`` is zero (within ``TOL`` of ``d``): no pair of axes at these locations restores
        the branch.

    Examples
    --------
    >>> pair = optimal_backup_pair(np.diag([2.0, 1.0, 0.0]), 0.5)
    >>> pair.s1, pair.s2, pair.ratio, pair.unique
    (array([1., 0., 0.]), array([1., 0., 0.]), 4.0, True)
    """
    M, d = _check_pair_case(M, d)
    U, s, Vt = np.linalg.svd(M)
    if s[0] <= TOL * d:
        raise ValueError(
            "M is zero: no pair of backup axes at these two locations can restore the branch "
            "(det(N^T C_r) = 0 for every pair of axes)"
        )
    unique = bool(s[0] - s[1] > TOL * s[0])
    return BackupPair(canonical_sign(U[:, 0]), canonical_sign(Vt[0]), float(s[0] / d), unique)
