"""The ratio of eq. (12): of any axes with the one zero rule, by the identity and determinants."""

from __future__ import annotations

import numpy as np

from ..checks import (
    TOL,
    check_array,
    check_axis,
    check_case,
    check_cases,
    check_index,
    check_vector,
)
from ..jacobians import (
    _check_sequence,
    _check_square_branch,
    check_branches,
    parallel_jacobian,
    replace_column,
)
from ._batched import _null_wrenches, _projections

__all__ = [
    "zero_ratio",
    "axis_ratio",
    "axis_ratios",
    "log_weight",
    "fault_tolerance_ratio",
    "fault_tolerance_ratio_det",
    "RATIO_UNITS",
    "ratio_unit",
    "leg_force_ratio",
]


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


def zero_ratio(proj, norms):
    r"""The zero rule: where ``|B_g . s|`` counts as exactly zero (the case is not restored).

    .. math::

        f_g(\mathbf{s}) = 0 \iff |B_g\,\mathbf{s}| \le \mathrm{TOL}\,\lVert B_g\rVert

    The one statement of the rule; :func:`axis_ratios`, :func:`log_weight`, the certified
    bounds of :mod:`ftjam.maxmin` and the kernel of :mod:`ftjam.combination` (on unit rows,
    where ``norms`` is 1) decide by it. Rounding noise in an orthogonal pair then gives a
    ratio of exactly 0, never a tiny positive one. It decides the arithmetic's zeros; whether
    a case counts as restored for a designer, the study, the link cases and the location
    search decide by :class:`~ftjam.failure.RestorationRule`, whose zero rule also accounts
    for the precision of the description (rounded inputs), and whose band for the backup's
    speed and torque.

    Parameters
    ----------
    proj : array_like, shape (..., K)
        ``|B_g . s|`` (or ``|B_g . s| / d_g`` with ``norms`` divided by ``d_g`` alike).
    norms : array_like, shape (K,)
        ``|B_g|`` (or ``|B_g| / d_g``).

    Returns
    -------
    numpy.ndarray of bool, shape (..., K)

    Examples
    --------
    >>> zero_ratio(np.array([1e-12, 0.5]), np.array([1.0, 1.0]))
    array([ True, False])
    """
    return np.asarray(proj) <= TOL * np.asarray(norms)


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
    proj[zero_ratio(proj, np.linalg.norm(B, axis=1))] = 0.0  # not restored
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
