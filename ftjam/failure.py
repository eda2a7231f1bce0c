r"""One failure case: constraint wrench, backup row ``B``, optimal axis and the ratio of eq. (12).

Equations (7)-(12). A *failure case* is the jam of one active joint ``j`` of one branch at one
pose, seen from one backup location. All that the combination of eqs. (13)-(20) needs from it is
the pair ``(B, d)``:

* ``B = N^T C(p_r) R_r`` (eq. 10), a row in R^3, and
* ``d = |N^T c_j|``, the projection of the jammed joint's column on the constraint wrench,

because by the branch identity (proved in the book) the ratio of eq. (12) for any unit backup
axis ``a`` is ``|B a| / d``.
"""

from __future__ import annotations

import numpy as np

from .checks import (
    TOL,
    canonical_sign,
    check_array,
    check_axis,
    check_case,
    check_cases,
    check_index,
    check_rotation,
    check_twist_matrix,
    check_vector,
)
from .jacobians import (
    _check_sequence,
    _check_square_branch,
    check_branches,
    parallel_jacobian,
    replace_column,
)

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


__all__ = [
    "batched_constraint_wrenches",
    "batched_jammed_projections",
    "batched_backup_rows",
    "batched_failure_cases",
    "BACKUP_TYPES",
    "constraint_wrench",
    "relative_rotation",
    "backup_row",
    "optimal_backup_axis",
    "jammed_projection",
    "failure_case",
    "axis_ratio",
    "axis_ratios",
    "log_weight",
    "fault_tolerance_ratio",
    "fault_tolerance_ratio_det",
    "RATIO_UNITS",
    "ratio_unit",
    "leg_force_ratio",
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


def axis_ratio(B, d, a):
    r"""The ratio of eq. (12) for axis ``a`` from the pair ``(B, d)``: ``|B a| / d``.

    .. math::

        {}^{i}f\left({}^{i}_{-j}\mathbf{a}_r\right)_c = \frac{|{}^{i}_{-j+r}B_c\,\mathbf{a}|}
        {|N^{T}\mathbf{c}_j|}

    Parameters
    ----------
    B : array_like, shape (3,)
        The row ``B = N^T C(p_r) R_r`` of eq. (10).
    d : float
        ``d = |N^T c_j|``, positive: the jammed joint's share of the constraint.
    a : array_like, shape (3,)
        The backup axis (any nonzero length; normalized here).

    Examples
    --------
    >>> axis_ratio([0, -0.4, 0], 0.5, [0, 1, 0])
    0.8
    """
    B, d = check_case(B, d)
    return abs(float(B @ check_axis(a, "a"))) / d


def axis_ratios(B, d, s):
    r"""The ratios of eq. (12) of the cases ``(B_g, d_g)`` at the axes ``s``, the zero rule applied.

    .. math::

        f_g(\mathbf{s}) = \frac{|B_g\,\mathbf{s}|}{d_g}, \qquad f_g(\mathbf{s}) = 0
        \ \text{when}\ |B_g\,\mathbf{s}| \le \mathrm{TOL}\,\lVert B_g\rVert

    The zero rule (a ratio within :data:`~ftjam.checks.TOL` of zero, relative to ``|B_g|``, is
    exactly 0: that axis does not restore the case) is the one of
    :func:`ftjam.combination.optimal_ratios` and :func:`ftjam.combination.log_weights`.

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10); a zero row is accepted (its ratio is 0).
    d : array_like, shape (K,)
        The positive ``d_g = |N^T c_j|`` of the cases.
    s : array_like, shape (..., 3)
        Unit axes.

    Returns
    -------
    numpy.ndarray, shape s.shape[:-1] + (K,)

    Examples
    --------
    >>> axis_ratios([[0, -0.5, 0], [1, 0, 0]], [1, 1], [0, 1, 0])
    array([0.5, 0. ])
    """
    B, d = check_cases(B, d, allow_zero_rows=True)
    s = check_array(s, "s")
    if s.ndim == 0 or s.shape[-1] != 3:
        raise ValueError(f"s must have shape (..., 3), got {s.shape}")
    proj = np.abs(s @ B.T)
    proj[proj <= TOL * np.linalg.norm(B, axis=1)] = 0.0  # the zero rule: not restored
    return proj / d


def log_weight(B, d, s):
    r"""``log w(s) = sum_g log f_g(s)`` of eq. (16) at any unit axes ``s``, the zero rule applied.

    .. math::

        \log w(\mathbf{s}) = \sum_g \log f_g(\mathbf{s}), \qquad
        f_g(\mathbf{s}) = \frac{|B_g\,\mathbf{s}|}{d_g}

    with the ratios of :func:`axis_ratios`: an axis that restores some case within the
    tolerance of zero only has ``log w = -inf``.

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10).
    d : array_like, shape (K,)
        The positive ``d_g`` of the cases.
    s : array_like, shape (..., 3)
        Unit axes.

    Returns
    -------
    numpy.ndarray, shape s.shape[:-1]
        Natural logarithms; ``-inf`` where some ``f_g`` is zero.

    Examples
    --------
    >>> w = np.exp(log_weight([[2.0, 0, 0], [0, 3.0, 0]], [1.0, 1.0], [0.6, 0.8, 0.0]))
    >>> round(float(w), 6)  # (2 * 0.6) * (3 * 0.8)
    2.88
    >>> float(log_weight([[1.0, 0, 0]], [1.0], [0.0, 1.0, 1e-12]))
    -inf
    """
    f = axis_ratios(B, d, s)
    with np.errstate(divide="ignore"):
        return np.sum(np.log(f), axis=-1)


def fault_tolerance_ratio(J, j, column):
    r"""The fault-tolerance ratio of eq. (12), computed by the branch identity.

    .. math::

        {}^{i}f = \left|\frac{|{}^{i}_{-j+r}J_a|}{|J_a|}\right|
        = \frac{|N^{T}\mathbf{c}_r|}{|N^{T}\mathbf{c}_j|},\qquad
        N = N\left({}^{i}_{-j}J^{T}\right)

    Replacing column ``c_j`` of branch ``i`` by ``c_r`` scales row ``j`` of the branch inverse by
    ``N^T c_j / N^T c_r`` and adds multiples of it to the other rows (Cramer's rule); in the stack
    of eq. (6) that is one row scaling plus row operations, so ``det J_a`` changes by the factor
    ``N^T c_r / N^T c_j`` and the other branches drop out.

    The same holds in the plane (``m = 3``), where ``N . c_r`` is the moment of the constraint
    force about the backup's centre (see :mod:`ftjam.planar`).

    Parameters
    ----------
    J : array_like, shape (m, m)
        Healthy branch Jacobian of the failed branch; ``m = 6`` (spatial) or ``m = 3`` (planar).
    j : int
        0-based index of the jammed (active) joint.
    column : array_like, shape (m,)
        Twist column of the backup joint.

    Returns
    -------
    float

    Raises
    ------
    ValueError
        If the branch is singular, ``j`` is out of range or ``column`` is malformed.

    Examples
    --------
    >>> fault_tolerance_ratio(np.eye(6), 0, [2, 0, 0, 0, 0, 0])
    2.0
    >>> fault_tolerance_ratio(np.eye(3), 0, [2, 0, 0])
    2.0
    """
    J = _check_square_branch(J, "J")
    c = check_vector(column, "column", J.shape[0])
    j = check_index(j, J.shape[1], "j")
    N = _null_wrenches(J[None], j, single=True)
    d = _projections(J[None], j, N, single=True)
    return abs(float(N[0] @ c)) / float(d[0])


def fault_tolerance_ratio_det(branch_jacobians, active, i, j, column):
    r"""The ratio of eq. (12) literally: two determinants of the parallel Jacobian.

    .. math::

        {}^{i}f = \mathrm{abs}\left(\frac{|{}^{i}_{-j+r}J_a|}{|J_a|}\right)

    The backup column takes the jammed joint's place in branch ``i`` (eq. 3 with ``r = j``) and
    becomes active in its stead; all other branches and joints are unchanged.

    Parameters
    ----------
    branch_jacobians : sequence of array_like, each shape (m, m)
        ``m = 6`` (spatial) or ``m = 3`` (planar), the same for all branches.
    active : sequence of sequence of int
        Active joint indices per branch (0-based).
    i : int
        0-based index of the failed branch.
    j : int
        0-based index of the jammed joint in branch ``i``; must be active.
    column : array_like, shape (m,)
        Twist column of the backup joint.

    Returns
    -------
    float

    Examples
    --------
    >>> fault_tolerance_ratio_det([np.eye(6)] * 2, [[0, 1, 2], [3, 4, 5]], 0, 0, [2, 0, 0, 0, 0, 0])
    2.0
    >>> fault_tolerance_ratio_det([np.eye(3)] * 3, [[0], [1], [2]], 0, 0, [2, 0, 0])
    2.0
    """
    branch_jacobians = check_branches(branch_jacobians)
    column = check_vector(column, "column", branch_jacobians[0].shape[0])
    i = check_index(i, len(branch_jacobians), "i")
    j = check_index(j, branch_jacobians[i].shape[1], "j")
    active = _check_sequence(active, "active")
    if len(active) != len(branch_jacobians) or j not in list(
        _check_sequence(active[i], "active[i]")
    ):
        raise ValueError(f"j = {j} must be an active joint of branch i = {i}")
    Ja = parallel_jacobian(branch_jacobians, active)  # the healthy J_a (validated, regular)
    N = _null_wrenches(branch_jacobians[i][None], j, single=True)[0]
    if abs(float(N @ column)) <= TOL * max(float(np.linalg.norm(column)), TOL):
        # The backup's column lies in the span of the healthy columns of branch i (N^T c_r = 0):
        # the restored branch is singular and the backup cannot take over. The ratio is 0.
        return 0.0
    # The restored branch is regular; J_a after the switch is the inverse of the stacked active
    # rows of the branch inverses, eq. (6), computed without the conditioning checks of
    # parallel_jacobian (a large backup column is well-formed, its ratio is large).
    failed = list(branch_jacobians)
    failed[i] = replace_column(failed[i], j, column)
    rows = [np.linalg.inv(J)[list(a)] for J, a in zip(failed, active, strict=True)]
    det_failed = 1.0 / float(np.linalg.det(np.vstack(rows)))
    return abs(det_failed / float(np.linalg.det(Ja)))


#: Unit of the ratio of eq. (12) by (jammed joint type, backup joint type): ``"1"`` is a pure
#: number, ``"m"`` a length (of the description's length unit, metres for the catalogue).
RATIO_UNITS = {("R", "R"): "1", ("P", "P"): "1", ("P", "R"): "m", ("R", "P"): "1/m"}


def ratio_unit(jammed, backup="R"):
    r"""The physical unit of the ratio of eq. (12) for a jammed and a backup joint type.

    .. math::

        {}^{i}f = \frac{|N^{T}\mathbf{c}_r|}{|N^{T}\mathbf{c}_j|},\qquad
        \mathbf{c}_R = \begin{bmatrix}\mathbf{a}\\ \mathbf{a}\times\mathbf{p}\end{bmatrix}
        \ (\text{per radian}),\qquad
        \mathbf{c}_P = \begin{bmatrix}\mathbf{0}\\ \mathbf{u}\end{bmatrix}
        \ (\text{per metre})

    The ratio compares the manipulability after the switch with the one before; when the two
    joints are of different kinds the two determinants of eq. (12) differ in one column's unit,
    so the ratio carries it: a revolute backup for a jammed prismatic joint gives a ratio in
    metres (a lever arm, see :func:`leg_force_ratio`), the converse in inverse metres. Ratios of
    one unit can be compared with each other only: a change of the length unit scales every
    such ratio by the same factor, which leaves ``s_opt`` and the ranking of the locations of eq.
    (20) unchanged but shifts ``log w`` by ``K log(factor)``.

    Parameters
    ----------
    jammed : {"R", "P"}
        Type of the jammed (active) joint.
    backup : {"R", "P"}, optional
        Type of the backup joint (revolute in the paper).

    Returns
    -------
    str
        ``"1"`` (a pure number), ``"m"`` or ``"1/m"``.

    Examples
    --------
    >>> ratio_unit("R"), ratio_unit("P")
    ('1', 'm')
    """
    key = (jammed, backup)
    if key not in RATIO_UNITS:
        raise ValueError(
            f"jammed and backup must be joint types 'R' or 'P', got {jammed!r} and {backup!r}"
        )
    return RATIO_UNITS[key]


def leg_force_ratio(a, S, A_r, u):
    r"""Eq. (12) for a jammed prismatic leg and a revolute backup, in closed form: a lever arm.

    When the prismatic joint of a U-P-S leg jams, the leg can only push or pull along its line:
    the constraint wrench ``N`` of eq. (7), reciprocal to the two axes of the universal joint
    and the three of the spherical joint, is a force ``F`` along the line through their centres,
    of direction ``u``, through the spherical joint's centre ``S`` (the prismatic axis lies along
    that line in a U-P-S leg). Its projection on the jammed joint's column ``[0; u]`` is ``F``, and
    on the backup's column ``[a; a x (P - A_r)]`` it is the moment of the force about the backup
    axis, so

    .. math::

        {}^{i}f(\mathbf{a}) = \frac{|N^{T}\mathbf{c}_r|}{|N^{T}\mathbf{c}_j|}
        = \left|\mathbf{a}\cdot\left((\mathbf{S} - \mathbf{A}_r)\times\mathbf{u}\right)
        \right|

    a length: the ratio is in metres, not a pure number (:func:`ratio_unit`).

    Parameters
    ----------
    a : array_like, shape (3,)
        Backup axis (normalized here).
    S : array_like, shape (3,)
        A point of the leg's line (the spherical joint's centre), world frame.
    A_r : array_like, shape (3,)
        The backup joint's point, world frame.
    u : array_like, shape (3,)
        Direction of the leg's line, from the universal joint's centre to ``S`` (normalized
        here).

    Returns
    -------
    float

    Examples
    --------
    >>> leg_force_ratio([0, 0, 1], [0.3, 0, 0.5], [0, 0, 0], [0, 1, 0])
    0.3
    """
    a = check_axis(a, "a")
    u = check_axis(u, "u")
    S = check_vector(S, "S")
    A_r = check_vector(A_r, "A_r")
    return abs(float(a @ np.cross(S - A_r, u)))
