"""Branch Jacobians, the jammed and restored Jacobians, and the parallel Jacobian ``J_a``.

Equations (1)-(4) and (6) of the paper. Joint indices are 0-based: the paper's joint 1 is
``j = 0`` here.
"""

from __future__ import annotations

import numpy as np

from .checks import (
    TOL,
    check_array,
    check_index,
    check_indices,
    check_twist_matrix,
    check_vector,
)
from .screws import planar_revolute_column, revolute_column

__all__ = [
    "branch_jacobian",
    "reduced_jacobian",
    "is_twist_admissible",
    "insert_backup_column",
    "split_active_passive",
    "branch_inverse",
    "check_branches",
    "parallel_jacobian_inverse",
    "actuation_singular",
    "parallel_jacobian",
    "replace_column",
]


def branch_jacobian(axes, points, P):
    r"""Branch Jacobian of a chain of revolute joints, eq. (1).

    .. math::

        {}^{i}\dot{\mathbf{x}} = {}^{i}J\,{}^{i}\dot{\mathbf{q}},\qquad
        \mathbf{c}_k({}^{i}J) = \begin{bmatrix}\mathbf{a}_k \\ \mathbf{a}_k\times(P - A_k)
        \end{bmatrix}

    In the plane (``m = 3``) every axis is normal to the plane: give ``points`` and ``P`` with
    two coordinates and ``axes`` as the senses ``+-1`` of the axes along ``e_z`` (shape (n,));
    the columns are then :func:`~ftjam.screws.planar_revolute_column` ``[1; -p_y; p_x]``.

    Parameters
    ----------
    axes : array_like, shape (n, 3), or shape (n,) in the plane
        Joint axis directions ``a_k`` (normalized here); in the plane, the nonzero senses
        of the axes along ``e_z`` (normalized to ``+-1``).
    points : array_like, shape (n, 3), or (n, 2) in the plane
        A point ``A_k`` on each joint axis.
    P : array_like, shape (3,), or (2,) in the plane
        The platform reference point.

    Returns
    -------
    numpy.ndarray, shape (6, n), or (3, n) in the plane
        Column ``k`` is the twist ``[omega; v_P]`` (planar: ``[omega_z; v_x; v_y]``) produced by
        a unit rate of joint ``k``.

    Examples
    --------
    >>> J = branch_jacobian([[0, 0, 1], [0, 0, 1]], [[0, 0, 0], [1, 0, 0]], [2, 0, 0])
    >>> J[:, 1]
    array([0., 0., 1., 0., 1., 0.])
    >>> branch_jacobian([1, 1], [[0, 0], [1, 0]], [2, 0])  # the same joints, planar
    array([[1., 1.],
           [0., 0.],
           [2., 1.]])
    """
    if np.ndim(points) == 2 and np.shape(points)[1] == 2:
        return _planar_branch_jacobian(axes, points, P)
    axes = check_array(axes, "axes", shape=(None, 3))
    points = check_array(points, "points", shape=(axes.shape[0], 3))
    P = check_vector(P, "P")
    if axes.shape[0] == 0:
        raise ValueError("axes must hold at least one joint axis")
    cols = [revolute_column(a, P - A) for a, A in zip(axes, points, strict=True)]
    return np.column_stack(cols)


def _planar_branch_jacobian(senses, points, P):
    points = check_array(points, "points", shape=(None, 2))
    senses = check_array(senses, "axes", shape=(points.shape[0],))
    P = check_vector(P, "P", 2)
    if points.shape[0] == 0:
        raise ValueError("axes must hold at least one joint axis")
    cols = [planar_revolute_column(P - A, sense) for sense, A in zip(senses, points, strict=True)]
    return np.column_stack(cols)


def reduced_jacobian(J, j):
    r"""Jacobian of a branch whose joint ``j`` is jammed: ``J`` without column ``j``, eq. (2).

    .. math::

        {}^{i}_{-j}J = \begin{bmatrix}\mathbf{c}_1 & \cdots & \mathbf{c}_{j-1} &
        \mathbf{c}_{j+1} & \cdots & \mathbf{c}_{n_i}\end{bmatrix}

    Parameters
    ----------
    J : array_like, shape (m, n)
        ``m = 6`` (spatial twists) or ``m = 3`` (planar twists).
    j : int
        0-based index of the jammed joint.

    Returns
    -------
    numpy.ndarray, shape (m, n - 1)

    Examples
    --------
    >>> reduced_jacobian(np.eye(6), 2).shape
    (6, 5)
    """
    J = check_twist_matrix(J, "J")
    j = check_index(j, J.shape[1], "j")
    return np.delete(J, j, axis=1)


def is_twist_admissible(J_reduced, xdot, tol=TOL):
    r"""Whether a required twist lies in the column space of a (reduced) branch Jacobian, eq. (2).

    After joint ``j`` jams, branch ``i`` can still produce ``xdot`` only if
    :math:`{}^{i}\dot{\mathbf{x}} \in csp({}^{i}_{-j}J)`. The test solves the least-squares
    problem ``J q = xdot`` and compares the residual with ``tol * max(1, |xdot|)``.

    Parameters
    ----------
    J_reduced : array_like, shape (6, m)
    xdot : array_like, shape (6,)
    tol : float, optional

    Returns
    -------
    bool

    Examples
    --------
    >>> J = np.eye(6)[:, :5]
    >>> is_twist_admissible(J, [1, 0, 0, 0, 0, 0]), is_twist_admissible(J, [0, 0, 0, 0, 0, 1])
    (True, False)
    """
    J = check_twist_matrix(J_reduced, "J_reduced")
    xdot = check_vector(xdot, "xdot", J.shape[0])
    q, *_ = np.linalg.lstsq(J, xdot, rcond=None)
    residual = float(np.linalg.norm(J @ q - xdot))
    return residual <= tol * max(1.0, float(np.linalg.norm(xdot)))


def insert_backup_column(J_reduced, column, r):
    r"""Restored branch Jacobian: insert the backup column at position ``r``, eq. (3).

    .. math::

        {}^{i}_{-j+r}J = \begin{bmatrix}\mathbf{c}_1({}^{i}_{-j}J) & \cdots &
        \mathbf{c}_{r-1}({}^{i}_{-j}J) & \mathbf{c}_r({}^{i}_{-j+r}J) &
        \mathbf{c}_r({}^{i}_{-j}J) & \cdots \end{bmatrix}

    Parameters
    ----------
    J_reduced : array_like, shape (6, n - 1)
    column : array_like, shape (6,)
        The backup joint's twist column, e.g. from :func:`~ftjam.screws.revolute_column`.
    r : int
        0-based position of the backup joint in the restored chain (``0 <= r <= n - 1``).

    Returns
    -------
    numpy.ndarray, shape (6, n)

    Examples
    --------
    >>> insert_backup_column(np.eye(6)[:, 1:], np.eye(6)[:, 0], 0).tolist() == np.eye(6).tolist()
    True
    """
    J = check_twist_matrix(J_reduced, "J_reduced")
    c = check_vector(column, "column", J.shape[0])
    r = check_index(r, J.shape[1] + 1, "r")
    return np.insert(J, r, c, axis=1)


def replace_column(J, j, column):
    """Branch Jacobian with joint ``j``'s column replaced by the backup column, eqs. (2)-(3).

    This is eq. (3) with the backup inserted where the jammed joint was (``r = j``), the
    arrangement used for the ratio of eq. (12): the other columns keep their places, so the
    active/passive grouping of eq. (4) is unchanged.

    Parameters
    ----------
    J : array_like, shape (6, n)
        The healthy branch Jacobian.
    j : int
        0-based index of the jammed joint (the paper's joint 1 is 0).
    column : array_like, shape (6,)
        The backup joint's unit twist (eq. 5 for a revolute backup).

    Examples
    --------
    >>> replace_column(np.eye(6), 0, 2 * np.eye(6)[:, 0])[0, 0]
    np.float64(2.0)
    """
    J = check_twist_matrix(J, "J")
    j = check_index(j, J.shape[1], "j")
    return insert_backup_column(np.delete(J, j, axis=1), column, j)


def split_active_passive(J, active):
    r"""Group a branch Jacobian into active and passive columns, eq. (4).

    .. math::

        {}^{i}\dot{\mathbf{x}} = \begin{bmatrix} ({}^{i}_{-j+r}J)_a & ({}^{i}_{-j+r}J)_p
        \end{bmatrix} \begin{bmatrix} ({}^{i}_{-j+r}\dot{\mathbf{q}})_a \\
        ({}^{i}_{-j+r}\dot{\mathbf{q}})_p \end{bmatrix}

    Parameters
    ----------
    J : array_like, shape (6, n)
    active : sequence of int
        0-based indices of the actuated joints.

    Returns
    -------
    J_a : numpy.ndarray, shape (6, n_a)
        The active columns, in the order of ``active``.
    J_p : numpy.ndarray, shape (6, n - n_a)
        The passive columns, in increasing index order.

    Examples
    --------
    >>> Ja, Jp = split_active_passive(np.eye(6), [0, 2])
    >>> Ja.shape, Jp.shape
    ((6, 2), (6, 4))
    """
    J = check_twist_matrix(J, "J")
    active = check_indices(active, J.shape[1], "active")
    passive = [k for k in range(J.shape[1]) if k not in active]
    return J[:, list(active)], J[:, passive]


def _check_square_branch(J, name):
    J = check_twist_matrix(J, name)
    if J.shape[1] != J.shape[0]:
        m = J.shape[0]
        raise ValueError(f"{name} must be square, shape ({m}, {m}), got {J.shape}")
    s = np.linalg.svd(J, compute_uv=False)
    if s[-1] <= TOL * max(s[0], 1.0):
        raise ValueError(
            f"{name} is singular (smallest singular value {s[-1]:.3g}): the branch is at a "
            "singular configuration and has no inverse"
        )
    return J


def _check_sequence(x, name):
    if isinstance(x, str | bytes | dict) or not hasattr(x, "__len__"):
        raise ValueError(f"{name} must be a sequence, got {type(x).__name__}")
    return list(x)


def check_branches(branch_jacobians, name="branch_jacobians"):
    """Check a non-empty sequence of square branch Jacobians; return them as a list of arrays.

    All must be 6x6 (spatial) or all 3x3 (planar).

    Parameters
    ----------
    branch_jacobians : sequence of array_like, each shape (6, 6) or (3, 3)
        The branch Jacobians, one per branch (all spatial or all planar).
    name : str, optional
        The argument's name, used in the error messages.

    Examples
    --------
    >>> len(check_branches(np.stack([np.eye(6)] * 3)))
    3
    >>> check_branches(5)
    Traceback (most recent call last):
    ...
    ValueError: branch_jacobians must be a sequence, got int
    """
    items = _check_sequence(branch_jacobians, name)
    if not items:
        raise ValueError(f"{name} must hold at least one branch Jacobian")
    out = [check_twist_matrix(J, f"{name}[{k}]") for k, J in enumerate(items)]
    m = out[0].shape[0]
    for k, J in enumerate(out):
        if J.shape != (m, m):
            raise ValueError(
                f"{name}[{k}] must have shape ({m}, {m}) like {name}[0], got {J.shape}"
            )
    return out


def branch_inverse(J, name="J"):
    """Inverse of a square (6x6 or 3x3) branch Jacobian, raising ``ValueError`` if it is singular.

    Parameters
    ----------
    J : array_like, shape (6, 6) or (3, 3)
        A branch Jacobian, columns the unit twists of its joints (eq. 1), spatial or planar.
    name : str, optional
        The argument's name, used in the error message.
    """
    return np.linalg.inv(_check_square_branch(J, name))


def parallel_jacobian_inverse(branch_jacobians, active):
    r"""Stack the active rows of every branch inverse: ``J_a^{-1}`` of eq. (6).

    Row ``k`` of :math:`{}^{i}J^{-1}` maps the platform twist to the rate of joint ``k`` of branch
    ``i``. Stacking the rows of the active joints of all branches gives

    .. math::

        \dot{\mathbf{q}}_a = J_a^{-1}\dot{\mathbf{x}},\qquad
        J_a^{-1} = \begin{bmatrix} ({}^{1}J^{-1})_{a} \\ \vdots \\ ({}^{L}J^{-1})_{a}
        \end{bmatrix}

    Parameters
    ----------
    branch_jacobians : sequence of array_like, each shape (m, m)
        ``m = 6`` (spatial) or ``m = 3`` (planar), the same for every branch.
    active : sequence of sequence of int
        ``active[i]``: the 0-based active joint indices of branch ``i``. Together they must name
        ``m`` joints (six spatial, three planar).

    Returns
    -------
    numpy.ndarray, shape (m, m)
    """
    branch_jacobians = check_branches(branch_jacobians)
    active = _check_sequence(active, "active")
    if len(active) != len(branch_jacobians):
        raise ValueError(
            f"active must give one index list per branch: {len(active)} lists for "
            f"{len(branch_jacobians)} branches"
        )
    rows = []
    for i, (J, act) in enumerate(zip(branch_jacobians, active, strict=True)):
        inv = branch_inverse(J, f"branch_jacobians[{i}]")
        rows.append(inv[list(check_indices(act, inv.shape[0], f"active[{i}]"))])
    Jinv = np.vstack(rows)
    m = branch_jacobians[0].shape[0]
    if Jinv.shape[0] != m:
        words = {6: "six", 3: "three"}
        raise ValueError(
            f"active must name {words[m]} actuated joints in all for a {m}-DOF platform, "
            f"got {Jinv.shape[0]}"
        )
    return Jinv


def actuation_singular(Jinv):
    r"""Whether stacked active rows ``J_a^{-1}`` of eq. (6) are singular: an actuation singularity.

    .. math::

        \sigma_{\min}(J_a^{-1}) \le \mathrm{TOL}\,\max\big(\sigma_{\max}(J_a^{-1}), 1\big)

    The test of :func:`parallel_jacobian`, for one matrix or a stack. The model and the jam
    simulation apply it to unit-free rows (:func:`ftjam.screws.unit_free_inverse`).

    Parameters
    ----------
    Jinv : array_like, shape (..., m, m)
        Stacked active rows of the branch inverses (:func:`parallel_jacobian_inverse`).

    Returns
    -------
    bool or numpy.ndarray of bool, shape (...)

    Examples
    --------
    >>> bool(actuation_singular(np.eye(6))), bool(actuation_singular(np.diag([1.0] * 5 + [0.0])))
    (False, True)
    """
    s = np.linalg.svd(np.asarray(Jinv, dtype=float), compute_uv=False)
    return s[..., -1] <= TOL * np.maximum(s[..., 0], 1.0)


def parallel_jacobian(branch_jacobians, active):
    r"""The Jacobian ``J_a`` of the parallel manipulator, eq. (6).

    .. math::

        \dot{\mathbf{x}} = J_a\,\dot{\mathbf{q}}_a,\qquad
        J_a^{-1} = \begin{bmatrix} ({}^{1}J^{-1})_{a} \\ \vdots \\ ({}^{L}J^{-1})_{a}
        \end{bmatrix}

    Parameters
    ----------
    branch_jacobians : sequence of array_like, each shape (m, m)
        ``m = 6`` (spatial) or ``m = 3`` (planar), the same for every branch.
        The branch Jacobians :math:`{}^{i}J` (twists of the platform point P).
    active : sequence of sequence of int
        ``active[i]``: 0-based indices of the active joints of branch ``i``.

    Returns
    -------
    numpy.ndarray, shape (m, m)

    Raises
    ------
    ValueError
        If a branch Jacobian is singular, the active sets do not name six joints, or the stacked
        matrix is singular (an actuation singularity).

    Examples
    --------
    >>> Ja = parallel_jacobian([np.eye(6), np.eye(6)], [[0, 1, 2], [3, 4, 5]])
    >>> bool(np.allclose(Ja, np.eye(6)))
    True
    """
    Jinv = parallel_jacobian_inverse(branch_jacobians, active)
    if actuation_singular(Jinv):
        raise ValueError(
            "the stacked active rows (J_a^-1) are singular: the actuators do not control the "
            "platform at this configuration"
        )
    return np.linalg.inv(Jinv)
