r"""Several jams at once: the wrenches of ``k`` jammed joints, the ratio of ``k x k`` determinants.

When ``k`` joints of one branch jam together, the branch's other joints span an
``(m - k)``-dimensional space of twists, and the wrenches that do no work on them form a
``k``-dimensional space, the columns of ``N`` (``m x k``). Eq. (12) generalizes to

.. math::

    {}^{i}f = \left|\frac{|{}^{i}_{-S+R}J_a|}{|J_a|}\right|
    = \frac{\left|\det\left(N^{T} C_r\right)\right|}{\left|\det\left(N^{T} C_j\right)\right|}

with ``C_j`` the jammed columns and ``C_r`` the backups' columns, column ``l`` of ``C_r``
taking the place of joint ``jammed[l]``. The proof is the one of the single jam, row by row: the
rows ``W`` of the branch inverse that belong to the jammed joints satisfy ``W J = E_S^T``, so
they annihilate every other column and ``W = (N^T C_j)^{-1} N^T``; after the switch they are
``(N^T C_r)^{-1} N^T = G W`` with ``G = (N^T C_r)^{-1} (N^T C_j)``, and every other row changes
by a combination of the rows of ``W`` (its change annihilates the columns that stayed). When the
jammed joints are active, all of ``W`` is in the stack ``J_a^{-1}`` of eq. (6), whose determinant
is therefore multiplied by ``det G``. The ratio does not depend on the basis chosen for ``N``
(``N X`` for a regular ``X`` multiplies both determinants by ``det X``), and since the same rows
are all the rows of the branch inverse, it is also ``|det J_i'| / |det J_i|``, the ratio of the
branch's own determinants.

**Jams in several branches.** Each branch's rows of ``J_a^{-1}`` are changed by that branch's
``G`` alone (its rows of the new inverse depend on its own columns only), so ``det J_a^{-1}`` is
multiplied by the product of the branches' ``det G``: the ratio of jams in different branches is
the **product** of the branches' ratios (:func:`jams_ratio_branches`). For jams in *one* branch
it is not the product of the single ratios: ``det(N^T C_r)`` mixes the columns (in the plane, a
ratio of triangle areas, see the book).
"""

from __future__ import annotations

import numpy as np

from ..checks import (
    TOL,
    check_array,
    check_index,
    check_indices,
    check_twist_matrix,
)
from ..jacobians import (
    _check_sequence,
    check_branches,
    parallel_jacobian,
    replace_column,
)

__all__ = [
    "jam_wrenches",
    "batched_jam_wrenches",
    "jammed_determinant",
    "batched_jammed_determinants",
    "jams_ratio",
    "batched_jams_ratio",
    "jams_ratio_det",
    "jams_ratio_branches",
]


# ------------------------------------------------------------------------------------------
# The batched core: the single-case functions call it on a batch of one
# ------------------------------------------------------------------------------------------


def _label(single):
    return (lambda k: "J") if single else (lambda k: f"J[{k}]")


def _check_square_batch(J, name="J"):
    J = check_array(J, name, ndim=3)
    if J.shape[0] == 0:
        raise ValueError(f"{name} must hold at least one branch Jacobian, got shape {J.shape}")
    m = J.shape[1]
    if m not in (3, 6) or J.shape[2] != m:
        raise ValueError(
            f"{name} must have shape (P, 6, 6) (or (P, 3, 3) in the plane), got {J.shape}"
        )
    return J


def _check_jammed(jammed, m):
    """Distinct 0-based joint indices, fewer than ``m`` (a branch with every joint jammed has
    no wrench space to restore)."""
    if isinstance(jammed, int | np.integer) and not isinstance(jammed, bool):
        raise ValueError(f"jammed must be a sequence of joint indices, got the integer {jammed}")
    jammed = check_indices(jammed, m, "jammed")
    return jammed


def _wrench_core(J, jammed, single=False):
    """``N`` (P, m, k) and ``N^T C_j`` (P, k, k) on a validated square batch ``J``.

    One SVD of the other columns gives an orthonormal basis ``U`` of their complement; the QR
    factorization ``U^T C_j = Q R`` with a positive diagonal gives ``N = U Q``, for which
    ``N^T C_j = R`` is upper triangular with a positive diagonal. That ``N`` is unique (it is
    the Gram-Schmidt orthonormalization of the jammed columns' parts orthogonal to the other
    columns, in the order of ``jammed``), so it does not depend on the SVD's choice of ``U``.
    """
    P, m, _ = J.shape
    k = len(jammed)
    label = _label(single)
    others = [c for c in range(m) if c not in jammed]
    Cj = J[:, :, list(jammed)]
    U, s, _ = np.linalg.svd(J[:, :, others], full_matrices=True)
    rank = np.sum(s > TOL * np.maximum(s[:, :1], 1.0), axis=1)
    bad = np.flatnonzero(rank != m - k)
    if bad.size:
        b = int(bad[0])
        raise ValueError(
            f"{label(b)} is singular: its columns other than jammed={list(jammed)} have rank "
            f"{int(rank[b])}, not {m - k}, so the wrenches that do no work on them do not form "
            f"a {k}-dimensional space"
        )
    Un = U[:, :, m - k :]
    X = np.einsum("pmi,pmj->pij", Un, Cj)
    Q, R = np.linalg.qr(X)
    sign = np.where(np.diagonal(R, axis1=1, axis2=2) < 0, -1.0, 1.0)
    Q = Q * sign[:, None, :]
    R = R * sign[:, :, None]
    scale = np.maximum(1.0, np.prod(np.linalg.norm(Cj, axis=1), axis=1))
    det = np.prod(np.diagonal(R, axis1=1, axis2=2), axis=1)
    bad = np.flatnonzero(np.abs(det) <= TOL * scale)
    if bad.size:
        b = int(bad[0])
        raise ValueError(
            f"{label(b)} is singular: det(N^T C_j) = 0 for jammed={list(jammed)} (the jammed "
            "columns are dependent modulo the others), so J_a does not exist at that pose"
        )
    N = np.einsum("pmi,pij->pmj", Un, Q) + 0.0  # + 0.0 turns -0.0 into 0.0
    return N, R


def _check_columns(columns, shape, name="columns"):
    return check_array(columns, name, shape=shape)


def _ratio_core(N, R, columns):
    """``|det(N^T C_r)| / det(N^T C_j)`` on validated batches (``det R > 0``)."""
    num = np.linalg.det(np.einsum("pmi,pmj->pij", N, columns))
    return np.abs(num) / np.prod(np.diagonal(R, axis1=1, axis2=2), axis=1)


# ------------------------------------------------------------------------------------------
# Public functions
# ------------------------------------------------------------------------------------------


def batched_jam_wrenches(J, jammed):
    r"""Orthonormal bases ``N`` of the wrenches of ``k`` jammed joints, for a batch of poses.

    .. math::

        \operatorname{csp}(N) = \operatorname{nsp}\left({}^{i}_{-S}J^{T}\right)
        = \operatorname{csp}\left({}^{i}_{-S}J\right)^{\perp},\qquad N^{T}N = I_k

    the generalization of eq. (7) to the set ``S = jammed`` of ``k`` joints. The basis is
    fixed by one rule: ``N^T C_j`` (``C_j`` the jammed columns in the order of ``jammed``) is
    upper triangular with a positive diagonal, i.e. ``N`` is the Gram-Schmidt
    orthonormalization of the parts of the jammed columns orthogonal to the other columns. For
    ``k = 1`` it is :func:`~ftjam.failure.constraint_wrench` with the sense that makes
    ``N^T c_j`` positive (that function's sense rule is the first component's; a ratio does not
    depend on either).

    Parameters
    ----------
    J : array_like, shape (P, m, m)
        Healthy branch Jacobians, one per pose; ``m = 6`` (spatial) or ``m = 3`` (planar).
    jammed : sequence of int
        ``k`` distinct 0-based indices of the jammed joints (``1 <= k < m``).

    Returns
    -------
    numpy.ndarray, shape (P, m, k)

    Raises
    ------
    ValueError
        If ``J`` is malformed, ``jammed`` repeats or exceeds an index or names every joint, or
        a member is singular (the message names it, ``J[p]``).

    Examples
    --------
    >>> batched_jam_wrenches(np.eye(6)[None], [4, 1])[0].T
    array([[0., 0., 0., 0., 1., 0.],
           [0., 1., 0., 0., 0., 0.]])
    """
    J = _check_square_batch(J)
    jammed = _check_jammed(jammed, J.shape[1])
    _check_not_all(jammed, J.shape[1])
    return _wrench_core(J, jammed)[0]


def _check_not_all(jammed, m):
    if len(jammed) >= m:
        raise ValueError(
            f"jammed must leave at least one joint of the branch free, got {len(jammed)} of {m}"
        )


def jam_wrenches(J, jammed):
    r"""Orthonormal basis ``N`` (``m x k``) of the wrenches that do no work on the free joints.

    .. math::

        \operatorname{csp}(N) = \operatorname{nsp}\left({}^{i}_{-S}J^{T}\right),\qquad
        N^{T}N = I_k,\qquad N^{T}C_j\ \text{upper triangular, positive diagonal}

    The ``k``-jam form of eq. (7): one batch of :func:`batched_jam_wrenches`.

    Parameters
    ----------
    J : array_like, shape (m, m)
        Healthy branch Jacobian, ``m = 6`` or ``m = 3``.
    jammed : sequence of int
        ``k`` distinct 0-based indices of the jammed joints.

    Returns
    -------
    numpy.ndarray, shape (m, k)

    Examples
    --------
    >>> jam_wrenches(np.eye(3), [0, 2])
    array([[1., 0.],
           [0., 0.],
           [0., 1.]])
    """
    J = check_twist_matrix(J, "J")
    return _single(J, jammed)[0][0]


def _single(J, jammed):
    m = J.shape[0]
    if J.shape[1] != m:
        raise ValueError(f"J must be square, shape ({m}, {m}), got {J.shape}")
    jammed = _check_jammed(jammed, m)
    _check_not_all(jammed, m)
    return _wrench_core(J[None], jammed, single=True)


def batched_jammed_determinants(J, jammed):
    r"""``d = |det(N^T C_j)|`` of a batch: the denominator of the ``k``-jam ratio.

    .. math::

        d = \left|\det\left(N^{T} C_j\right)\right|

    with ``N`` of :func:`batched_jam_wrenches` (orthonormal; any orthonormal basis gives the
    same ``d``). For ``k = 1`` it is :func:`~ftjam.failure.jammed_projection`.

    Parameters
    ----------
    J : array_like, shape (P, m, m)
    jammed : sequence of int

    Returns
    -------
    numpy.ndarray, shape (P,)
        Positive; zero is an error (a singular branch).

    Examples
    --------
    >>> batched_jammed_determinants(2 * np.eye(6)[None], [0, 1])
    array([4.])
    """
    J = _check_square_batch(J)
    jammed = _check_jammed(jammed, J.shape[1])
    _check_not_all(jammed, J.shape[1])
    R = _wrench_core(J, jammed)[1]
    return np.prod(np.diagonal(R, axis1=1, axis2=2), axis=1)


def jammed_determinant(J, jammed):
    r"""``d = |det(N^T C_j)|`` of one branch: :func:`batched_jammed_determinants` of one.

    Parameters
    ----------
    J : array_like, shape (m, m)
    jammed : sequence of int

    Returns
    -------
    float

    Examples
    --------
    >>> jammed_determinant(np.diag([1.0, 2.0, 3.0]), [1, 2])
    6.0
    """
    J = check_twist_matrix(J, "J")
    R = _single(J, jammed)[1]
    return float(np.prod(np.diagonal(R[0])))


def batched_jams_ratio(J, jammed, columns):
    r"""The ratio of ``k`` jams and ``k`` backups for a batch of poses of one branch.

    .. math::

        {}^{i}f = \frac{\left|\det\left(N^{T} C_r\right)\right|}
        {\left|\det\left(N^{T} C_j\right)\right|}

    eq. (12) for ``k`` jams (the module's proof); column ``l`` of ``C_r`` replaces joint
    ``jammed[l]``.

    Parameters
    ----------
    J : array_like, shape (P, m, m)
        Healthy branch Jacobians.
    jammed : sequence of int
        ``k`` distinct jammed joints.
    columns : array_like, shape (P, m, k)
        The backups' twist columns at each pose.

    Returns
    -------
    numpy.ndarray, shape (P,)

    Examples
    --------
    >>> batched_jams_ratio(np.eye(6)[None], [0, 1], 2 * np.eye(6)[None][:, :, :2])
    array([4.])
    """
    J = _check_square_batch(J)
    jammed = _check_jammed(jammed, J.shape[1])
    _check_not_all(jammed, J.shape[1])
    columns = _check_columns(columns, (J.shape[0], J.shape[1], len(jammed)))
    N, R = _wrench_core(J, jammed)
    return _ratio_core(N, R, columns)


def jams_ratio(J, jammed, columns):
    r"""The ratio of eq. (12) for ``k`` jams of one branch: ``|det(N^T C_r)| / |det(N^T C_j)|``.

    .. math::

        {}^{i}f = \left|\frac{|{}^{i}_{-S+R}J_a|}{|J_a|}\right|
        = \frac{\left|\det\left(N^{T} C_r\right)\right|}
        {\left|\det\left(N^{T} C_j\right)\right|}
        = \frac{\left|\det {}^{i}_{-S+R}J\right|}{\left|\det {}^{i}J\right|}

    when the jammed joints are active (the module's proof). It does not depend on the basis of
    ``N`` (any ``N X`` with ``X`` regular gives it), and for ``k = 1`` it is
    :func:`~ftjam.failure.fault_tolerance_ratio`. For jams in several branches, see
    :func:`jams_ratio_branches` (the product).

    Parameters
    ----------
    J : array_like, shape (m, m)
        Healthy branch Jacobian, ``m = 6`` (spatial) or ``m = 3`` (planar).
    jammed : sequence of int
        ``k`` distinct 0-based indices of the jammed joints, ``1 <= k < m``.
    columns : array_like, shape (m, k)
        The backups' twist columns; column ``l`` takes the place of joint ``jammed[l]``.

    Returns
    -------
    float

    Raises
    ------
    ValueError
        If the branch is singular, ``jammed`` repeats an index or has one out of range, or
        ``columns`` does not have shape ``(m, k)``.

    Examples
    --------
    >>> jams_ratio(np.eye(6), [0, 1], np.eye(6)[:, [1, 0]] * 2)  # swapped and doubled
    4.0
    >>> jams_ratio(np.eye(3), [1, 2], [[0, 0], [1, 1], [0, 1]])  # planar
    1.0
    """
    J = check_twist_matrix(J, "J")
    N, R = _single(J, jammed)
    columns = _check_columns(columns, (J.shape[0], N.shape[2]))
    return float(_ratio_core(N, R, columns[None])[0])


def _check_jams(jams, branch_jacobians, active=None):
    """``jams`` as a list of ``(branch, joint)`` pairs, distinct, in range, active if given."""
    items = _check_sequence(jams, "jams")
    if not items:
        raise ValueError("jams must name at least one (branch, joint) pair")
    out = []
    for n, pair in enumerate(items):
        pair = _check_sequence(pair, f"jams[{n}]")
        if len(pair) != 2:
            raise ValueError(f"jams[{n}] must be a (branch, joint) pair, got {pair!r}")
        i = check_index(pair[0], len(branch_jacobians), f"jams[{n}] branch", of="branches")
        j = check_index(pair[1], branch_jacobians[i].shape[1], f"jams[{n}] joint")
        if active is not None and j not in active[i]:
            raise ValueError(
                f"jams[{n}] = ({i}, {j}): joint {j} must be an active joint of branch {i} "
                f"(active: {list(active[i])})"
            )
        out.append((i, j))
    if len(set(out)) != len(out):
        raise ValueError(f"jams must not repeat a (branch, joint) pair, got {out}")
    return out


def _check_jam_columns(columns, k, m):
    return check_array(columns, "columns", shape=(k, m))


def _groups(jams):
    """``{branch: [positions in jams]}`` in the order of first appearance."""
    groups = {}
    for n, (i, _) in enumerate(jams):
        groups.setdefault(i, []).append(n)
    return groups


def jams_ratio_det(branch_jacobians, active, jams, columns):
    r"""The ratio of ``k`` jams literally: ``|det J_a|`` after the switch over before.

    .. math::

        f = \left|\frac{|{}_{-S+R}J_a|}{|J_a|}\right|

    Every jammed joint's column is replaced by its backup's (eq. 3 with ``r = j``) and the backup
    becomes active in its stead; ``J_a`` after the switch is the inverse of the stacked active
    rows of the new branch inverses (eq. 6). A restored branch that is singular (a backup
    column dependent on the free columns and the other backups) gives the ratio 0.

    Parameters
    ----------
    branch_jacobians : sequence of array_like, each shape (m, m)
        ``m = 6`` or ``m = 3``, the same for all branches.
    active : sequence of sequence of int
        Active joint indices per branch (0-based).
    jams : sequence of (int, int)
        The jammed joints as ``(branch, joint)`` pairs, distinct, each joint active; in one
        branch or in several.
    columns : array_like, shape (k, m)
        One twist column per jam, in the order of ``jams``.

    Returns
    -------
    float

    Examples
    --------
    >>> Js, active = [np.eye(6)] * 2, [[0, 1, 2], [3, 4, 5]]
    >>> columns = [2 * np.eye(6)[0], 3 * np.eye(6)[4]]
    >>> round(jams_ratio_det(Js, active, [(0, 0), (1, 4)], columns), 12)
    6.0
    """
    branch_jacobians = check_branches(branch_jacobians)
    m = branch_jacobians[0].shape[0]
    active = _check_sequence(active, "active")
    Ja = parallel_jacobian(branch_jacobians, active)  # validates active, the healthy J_a
    active = [list(a) for a in active]
    jams = _check_jams(jams, branch_jacobians, active)
    columns = _check_jam_columns(columns, len(jams), m)
    failed = list(branch_jacobians)
    for (i, j), c in zip(jams, columns, strict=True):
        failed[i] = replace_column(failed[i], j, c)
    for i in _groups(jams):
        s = np.linalg.svd(failed[i], compute_uv=False)
        if s[-1] <= TOL * max(s[0], 1.0):
            return 0.0  # the restored branch is singular: the backups cannot take over
    rows = [np.linalg.inv(J)[a] for J, a in zip(failed, active, strict=True)]
    det_failed = 1.0 / float(np.linalg.det(np.vstack(rows)))
    return abs(det_failed / float(np.linalg.det(Ja)))


def jams_ratio_branches(branch_jacobians, jams, columns, active=None):
    r"""The ratio of ``k`` jams in one or several branches: the product of the branches' ratios.

    .. math::

        f = \prod_{i} \frac{\left|\det\left(N_i^{T} C_{r,i}\right)\right|}
        {\left|\det\left(N_i^{T} C_{j,i}\right)\right|}

    over the branches ``i`` that have jams, each factor the :func:`jams_ratio` of that branch's
    jams together (the module's proof: each branch's rows of ``J_a^{-1}`` change by that
    branch's factor alone). Two jams in different branches give the product of their single
    ratios; two in one branch do not.

    Parameters
    ----------
    branch_jacobians : sequence of array_like, each shape (m, m)
    jams : sequence of (int, int)
        ``(branch, joint)`` pairs, distinct.
    columns : array_like, shape (k, m)
        One twist column per jam, in the order of ``jams``.
    active : sequence of sequence of int, optional
        If given, every jammed joint must be one of its branch's active joints (the identity
        with ``|det J_a|`` needs it).

    Returns
    -------
    float

    Examples
    --------
    >>> Js, columns = [np.eye(6)] * 2, [2 * np.eye(6)[0], 3 * np.eye(6)[4]]
    >>> round(jams_ratio_branches(Js, [(0, 0), (1, 4)], columns), 12)  # 2 x 3
    6.0
    """
    branch_jacobians = check_branches(branch_jacobians)
    m = branch_jacobians[0].shape[0]
    if active is not None:
        active = [list(a) for a in _check_sequence(active, "active")]
        if len(active) != len(branch_jacobians):
            raise ValueError(
                f"active must give one index list per branch: {len(active)} lists for "
                f"{len(branch_jacobians)} branches"
            )
    jams = _check_jams(jams, branch_jacobians, active)
    columns = _check_jam_columns(columns, len(jams), m)
    ratio = 1.0
    for i, positions in _groups(jams).items():
        jammed = [jams[n][1] for n in positions]
        ratio *= jams_ratio(branch_jacobians[i], jammed, columns[positions].T)
    return ratio
