"""One failure case, eqs. (7)-(11): the constraint wrench, ``B``, ``d`` and the optimal axis."""

from __future__ import annotations

import numpy as np

from ..checks import (
    TOL,
    canonical_sign,
    check_index,
    check_rotation,
    check_twist_matrix,
    check_vector,
)
from ..jacobians import (
    _check_square_branch,
)
from ._batched import _check_backup_type, _null_wrenches, _projections, _rows

__all__ = [
    "constraint_wrench",
    "relative_rotation",
    "backup_row",
    "optimal_backup_axis",
    "jammed_projection",
    "failure_case",
]


def constraint_wrench(J, j):
    r"""Unit basis ``N`` of the null space of the jammed branch's transpose, eq. (7).

    .. math::

        N\left({}^{i}_{-j}J^{T}\right) \in nsp\left({}^{i}_{-j}J^{T}\right)
        = csp\left({}^{i}_{-j}J\right)^{\perp},\qquad
        \max\left(\pm N^{T}\,\mathbf{c}_r\left({}^{i}_{-j+r}J\right)\right)

    ``N`` is the wrench the jammed branch can now transmit to the platform without any joint
    moving: it is reciprocal (``N . c = 0``) to every healthy joint's twist.

    In the plane (``m = 3``, twists ``[omega_z; v_x; v_y]``) ``N = [n_z; F_x; F_y]`` is a force
    ``F`` whose moment about P is ``n_z``: a force along a line, see :mod:`ftjam.planar`.

    Parameters
    ----------
    J : array_like, shape (m, n)
        Branch Jacobian (all joints healthy); ``m = 6`` (spatial) or ``m = 3`` (planar).
    j : int
        0-based index of the jammed joint.

    Returns
    -------
    numpy.ndarray, shape (m,)
        Unit vector. Its sense is fixed by :func:`~ftjam.checks.canonical_sign`: the first
        non-negligible component is positive.

    Raises
    ------
    ValueError
        If ``j`` is out of range, or the null space is not one-dimensional (the healthy
        columns are dependent, i.e. the branch is singular, or the branch has other than ``m``
        joints).

    Examples
    --------
    >>> N = constraint_wrench(np.eye(6), 4)
    >>> N
    array([0., 0., 0., 0., 1., 0.])
    >>> constraint_wrench(np.eye(3), 0)  # planar: a pure moment
    array([1., 0., 0.])
    """
    J = check_twist_matrix(J, "J")
    j = check_index(j, J.shape[1], "j")
    return _null_wrenches(J[None], j, single=True)[0]


def relative_rotation(R_c, R_c0=None):
    r"""Rotation of the backup's link from the design pose ``c_0`` to pose ``c``, eq. (9).

    .. math::

        {}^{i}(R_r)_{c_0,c} = {}^{i}(R_r)_{c}\;{}^{i}(R_r)_{c_0}^{T}

    Parameters
    ----------
    R_c : array_like, shape (3, 3)
        Orientation of the link carrying the backup joint at pose ``c`` (world frame).
    R_c0 : array_like, shape (3, 3), optional
        Its orientation at the design pose ``c_0`` (identity if omitted).

    Returns
    -------
    numpy.ndarray, shape (3, 3)

    Examples
    --------
    >>> relative_rotation(np.eye(3)).tolist() == np.eye(3).tolist()
    True
    """
    return check_rotation(R_c, "R_c") @ check_rotation(R_c0, "R_c0").T


def backup_row(N, p, R=None):
    r"""The row ``B`` of eqs. (9)-(10): ``B = N^T C(p_r) R_r``.

    .. math::

        {}^{i}_{-j+r}B_c = \pm N\left({}^{i}_{-j}J^{T}\right)^{T} C\;{}^{i}(R_r)_{c_0,c},
        \qquad {}^{i}_{-j+r}B_c\,({}^{i}_{-j}\mathbf{a}_r)_c \le \|{}^{i}_{-j+r}B_c\|

    ``B a`` is the projection ``N^T c_r`` of the backup column on the constraint wrench when the
    backup axis has direction ``a`` in the frame of its link at the design pose.

    Parameters
    ----------
    N : array_like, shape (6,)
        Constraint wrench from :func:`constraint_wrench`.
    p : array_like, shape (3,)
        ``p_r = P - A_r``: the platform point relative to the backup joint's point.
    R : array_like, shape (3, 3), optional
        ``(R_r)_{c_0,c}`` of eq. (9); identity (a backup on the fixed base) if omitted.

    Returns
    -------
    numpy.ndarray, shape (3,)

    Examples
    --------
    >>> backup_row([0, 0, 0, 0, 1, 0], [0.3, 0, 0.4])
    array([-0.4,  0. ,  0.3])
    """
    N = check_vector(N, "N", 6)
    p = check_vector(p, "p")
    R = None if R is None else check_rotation(R, "R")[None]
    return _rows(N[None], p[None], R)[0]


def optimal_backup_axis(N, p, R=None):
    r"""The backup axis that maximizes the ratio of eq. (12) for one failure case, eq. (11).

    .. math::

        ({}^{i}_{-j}\mathbf{a}_r)_c = \frac{{}^{i}_{-j+r}B_c}{\|{}^{i}_{-j+r}B_c\|}

    Parameters
    ----------
    N : array_like, shape (6,)
        Constraint wrench from :func:`constraint_wrench`.
    p : array_like, shape (3,)
        ``p_r = P - A_r``.
    R : array_like, shape (3, 3), optional
        ``(R_r)_{c_0,c}`` of eq. (9); identity if omitted.

    Returns
    -------
    numpy.ndarray, shape (3,)
        Unit axis ``+-B / |B|`` in the canonical sense of :func:`~ftjam.checks.canonical_sign`
        (first non-negligible component positive): the axis is a line, and the paper's eq.
        (11) leaves its sign open.

    Raises
    ------
    ValueError
        If ``B = 0``: no backup axis at this location can take over from the jammed joint.

    Examples
    --------
    >>> optimal_backup_axis([0, 0, 0, 0, 1, 0], [0.3, 0, 0.4])
    array([ 0.8,  0. , -0.6])
    """
    B = backup_row(N, p, R)
    norm = float(np.linalg.norm(B))
    if norm <= TOL * max(1.0, float(np.linalg.norm(N))):
        raise ValueError(
            "B = N^T C R is zero: no revolute backup at this location can restore the branch "
            "(the constraint wrench passes through the backup point and is a pure force there)"
        )
    return canonical_sign(B / norm)


def jammed_projection(J, j, N=None):
    r"""``d = |N^T c_j|``: the jammed joint's column projected on the constraint wrench.

    This is the denominator of the branch identity for eq. (12); ``d = 0`` exactly when the
    branch Jacobian is singular.

    Parameters
    ----------
    J : array_like, shape (m, m)
        ``m = 6`` (spatial) or ``m = 3`` (planar).
    j : int
    N : array_like, shape (m,), optional
        The constraint wrench; computed with :func:`constraint_wrench` if omitted.

    Returns
    -------
    float

    Raises
    ------
    ValueError
        If ``d`` is zero within tolerance (singular branch).
    """
    J = check_twist_matrix(J, "J")
    j = check_index(j, J.shape[1], "j")
    N = constraint_wrench(J, j) if N is None else check_vector(N, "N", J.shape[0])
    return float(_projections(J[None], j, N[None], single=True)[0])


def failure_case(J, j, p, R=None, backup="R"):
    """The pair ``(B, d)`` of one failure case, eqs. (7)-(10).

    For a prismatic backup (``backup="P"``, column ``[0; u]``) the row is the constraint force
    ``B = N_f^T R_r`` and ``|B u| / d`` is its ratio of eq. (12) for a unit direction ``u``.

    Parameters
    ----------
    J : array_like, shape (6, 6)
        Healthy branch Jacobian at the pose.
    j : int
        0-based index of the jammed active joint.
    p : array_like, shape (3,)
        ``p_r = P - A_r`` for the backup location at the pose.
    R : array_like, shape (3, 3), optional
        ``(R_r)_{c_0,c}`` of eq. (9).
    backup : {"R", "P"}, optional
        The backup joint's type (revolute by default, as in the paper).

    Returns
    -------
    B : numpy.ndarray, shape (3,)
    d : float

    Examples
    --------
    >>> B, d = failure_case(np.eye(6), 4, [0.3, 0, 0.4])
    >>> B, d
    (array([-0.4,  0. ,  0.3]), 1.0)
    >>> failure_case(np.eye(6), 4, [0.3, 0, 0.4], backup="P")[0]
    array([0., 1., 0.])
    """
    J = _check_square_branch(J, "J")
    j = check_index(j, 6, "j")
    p = check_vector(p, "p")
    R = None if R is None else check_rotation(R, "R")[None]
    N = _null_wrenches(J[None], j, single=True)
    d = _projections(J[None], j, N, single=True)
    return _rows(N, p[None], R, _check_backup_type(backup))[0], float(d[0])
