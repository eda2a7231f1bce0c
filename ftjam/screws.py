"""Screws: revolute twist columns, the matrix C, changes of reference point and frame, and the
line of a revolute twist (:func:`twist_axis`).

Conventions (see the book's chapter on screws): a twist is ``[omega; v]`` with ``v`` the velocity
of the platform point P; a wrench ``N`` acts on a twist by the plain dot product ``N . [omega; v]``,
so a force ``F`` through a point X is ``N = [(X - P) x F; F]``.
"""

from __future__ import annotations

import numpy as np

from .checks import TOL, check_array, check_axis, check_matrix, check_rotation, check_vector

__all__ = [
    "skew",
    "joint_twists",
    "revolute_column",
    "prismatic_column",
    "planar_revolute_column",
    "planar_prismatic_column",
    "moment_matrix",
    "twist_transform",
    "wrench_transform",
    "twist_axis",
    "point_in_frame",
    "unit_free_jacobian",
    "unit_free_inverse",
]


def point_in_frame(R, t, p):
    r"""The point ``t + R p``: a point ``p`` of a frame ``(R, t)`` in world coordinates.

    .. math::

        \mathbf{x} = \mathbf{t} + R\,\mathbf{p}

    Batched and written out term by term, so a pose of a batch gets the same rounding as the
    same pose alone (a matrix product may round a batch differently from one pose).

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
    t : array_like, shape (..., 3)
    p : array_like, shape (..., 3)

    Returns
    -------
    numpy.ndarray, shape (..., 3)

    Examples
    --------
    >>> point_in_frame(np.eye(3), [1.0, 0.0, 0.0], [0.0, 2.0, 0.0])
    array([1., 2., 0.])
    """
    R, t, p = np.asarray(R, dtype=float), np.asarray(t, dtype=float), np.asarray(p, dtype=float)
    return (
        t + R[..., 0] * p[..., None, 0] + R[..., 1] * p[..., None, 1] + R[..., 2] * p[..., None, 2]
    )


def _unit_free_scales(shape, length, prismatic, angular, joint_axis):
    """The two diagonal scalings of :func:`unit_free_jacobian`, broadcastable to ``shape``."""
    length = float(length)
    if not (np.isfinite(length) and length > 0):
        raise ValueError(f"length must be a positive finite length, got {length!r}")
    n_twist = shape[-2] if joint_axis == -1 else shape[-1]
    if not 0 < angular < n_twist:
        raise ValueError(f"angular must be 1..{n_twist - 1}, got {angular!r}")
    linear = np.arange(n_twist) >= angular
    twist = np.where(linear, 1.0 / length, 1.0)
    joints = np.ones(shape[joint_axis])
    if prismatic is not None:
        joints = np.where(np.asarray(prismatic, dtype=bool), length, 1.0)
    return twist, joints


def unit_free_jacobian(J, length, prismatic=None, angular=3):
    r"""A Jacobian with twist rows and joint columns made a pure number by a length ``L``.

    A column of a Jacobian ``J`` (``xdot = J qdot``, rows the twist ``[omega; v]``, columns the
    joints) is the twist of a unit joint rate: ``[a; a x (P - A)]`` (radians and metres) for a
    revolute joint, ``[0; a]`` per metre for a prismatic one. Measuring every velocity ``v`` in
    lengths ``L`` per second and every prismatic rate in ``L`` per second turns both into pure
    numbers:

    .. math::

        \tilde J = D_t\,J\,D_q,\qquad
        D_t = \operatorname{diag}\big(I_{n_\omega},\ I/L\big),\qquad
        (D_q)_{kk} = \begin{cases} 1 & \text{revolute } k \\ L & \text{prismatic } k\end{cases}

    so that ``[omega; v / L] = J~ (D_q^{-1} qdot)``. Every length of the manipulator multiplied
    by ``c`` (with ``L``) leaves ``J~`` unchanged: a revolute column ``[a; a x (P - A) / L]``
    and a prismatic column ``[0; a L / L]`` are ratios of lengths. Its singular values, its
    condition number and ``sigma_min / sigma_max`` are then independent of the unit of
    length, and ``D_t``, ``D_q`` being positive, ``det J~`` has the sign of ``det J``.

    Parameters
    ----------
    J : array_like, shape (..., n_t, n_q)
        Rows the twist (``angular`` angular rows first), columns the joints (a branch
        Jacobian ``iJ`` of eq. 1 or the parallel Jacobian ``J_a`` of eq. 6).
    length : float
        The length ``L`` (the model's :attr:`~ftjam.kinematics.ParallelManipulator.length_scale`).
    prismatic : array_like of bool, shape (..., n_q), optional
        Which columns are prismatic (none if omitted).
    angular : int, optional
        The angular rows: 3 in space, 1 in the plane (``[omega; v_x; v_y]``).

    Returns
    -------
    numpy.ndarray, shape (..., n_t, n_q)

    Raises
    ------
    ValueError
        If ``length`` is not a positive finite number or ``angular`` leaves no linear row.

    Examples
    --------
    >>> J = np.column_stack([revolute_column([0, 0, 1], [0.2, 0, 0]), prismatic_column([1, 0, 0])])
    >>> unit_free_jacobian(J, 0.2, prismatic=[False, True]).T + 0.0
    array([[0., 0., 1., 0., 1., 0.],
           [0., 0., 0., 1., 0., 0.]])

    The same joints in millimetres give the same pure numbers:

    >>> J_mm = np.column_stack([revolute_column([0, 0, 1], [200, 0, 0]), J[:, 1]])
    >>> bool(np.allclose(unit_free_jacobian(J_mm, 200.0, [False, True]),
    ...                  unit_free_jacobian(J, 0.2, [False, True])))
    True
    """
    J = np.asarray(J, dtype=float)
    twist, joints = _unit_free_scales(J.shape, length, prismatic, angular, -1)
    return J * twist[:, None] * joints[..., None, :]


def unit_free_inverse(Jinv, length, prismatic=None, angular=3):
    r"""A matrix of joint rows and twist columns (``J^{-1}``, ``J_a^{-1}``) made a pure number.

    The inverse of :func:`unit_free_jacobian`'s ``J~``:

    .. math::

        \tilde J^{-1} = (D_t J D_q)^{-1} = D_q^{-1}\,J^{-1}\,D_t^{-1},

    a prismatic row divided by ``L`` and the linear columns (the velocity ``v``) multiplied by
    ``L``. It applies to a stack of rows of branch inverses too (``J_a^{-1}`` of eq. 6, rows
    the active joints): the rows of ``J~^{-1}`` of the active joints are the active rows of
    ``J^{-1}`` scaled the same way.

    Parameters
    ----------
    Jinv : array_like, shape (..., n_q, n_t)
        Rows the joints, columns the twist (``angular`` angular columns first).
    length : float
        The length ``L``.
    prismatic : array_like of bool, shape (..., n_q), optional
        Which rows are prismatic joints (none if omitted).
    angular : int, optional
        The angular columns: 3 in space, 1 in the plane.

    Returns
    -------
    numpy.ndarray, shape (..., n_q, n_t)

    Raises
    ------
    ValueError
        If ``length`` is not a positive finite number or ``angular`` leaves no linear column.

    Examples
    --------
    >>> J = np.diag([1.0, 1.0, 1.0, 2.0, 2.0, 2.0])
    >>> bool(np.allclose(unit_free_inverse(np.linalg.inv(J), 0.5),
    ...                  np.linalg.inv(unit_free_jacobian(J, 0.5))))
    True
    """
    Jinv = np.asarray(Jinv, dtype=float)
    twist, joints = _unit_free_scales(Jinv.shape, length, prismatic, angular, -2)
    return Jinv / twist / joints[..., None]


def skew(v):
    """Skew-symmetric matrix ``[v]x`` with ``[v]x w = v x w``.

    Parameters
    ----------
    v : array_like, shape (3,)

    Returns
    -------
    numpy.ndarray, shape (3, 3)

    Examples
    --------
    >>> skew([1, 2, 3]) @ [4, 5, 6]
    array([-3.,  6., -3.])
    """
    x, y, z = check_vector(v, "v")
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def joint_twists(axes, points, P, prismatic):
    r"""The twist formula of eq. (1), batched: ``[a; a x (P - A)]`` (R), ``[0; a]`` (P).

    .. math::

        \mathbf{c}_k = \begin{bmatrix}\mathbf{a}_k \\ \mathbf{a}_k\times(P - A_k)
        \end{bmatrix}\;\text{(R)},\qquad
        \mathbf{c}_k = \begin{bmatrix}\mathbf{0} \\ \mathbf{a}_k\end{bmatrix}\;\text{(P)}

    The one implementation of the formula: :func:`revolute_column` (one joint),
    :func:`ftjam.kinematics.twist_columns` (chains, batched over poses) and the check of a
    description at its home pose call it. It does not validate its input (its callers do).

    Parameters
    ----------
    axes : numpy.ndarray, shape (..., n, 3) or (3,)
        Unit joint axes ``a_k``.
    points : numpy.ndarray, shape (..., n, 3) or (3,)
        A point ``A_k`` on each axis.
    P : numpy.ndarray, shape (..., 3)
        The platform point.
    prismatic : array_like of bool, shape (..., n) or ()
        Which joints are prismatic.

    Returns
    -------
    numpy.ndarray, shape (..., 6, n), or (6,) for one joint given as (3,) vectors

    Examples
    --------
    >>> joint_twists(np.array([[0.0, 0.0, 1.0]]), np.array([[1.0, 0.0, 0.0]]), np.zeros(3),
    ...              np.array([False]))[:, 0]
    array([ 0.,  0.,  1.,  0., -1.,  0.])
    """
    axes, points, P = np.asarray(axes), np.asarray(points), np.asarray(P)
    prismatic = np.asarray(prismatic, dtype=bool)
    if axes.ndim == 1:  # one joint: a batch of one
        return joint_twists(axes[None], points[None], P, prismatic[None])[:, 0]
    moment = np.cross(axes, P[..., None, :] - points)
    top = np.where(prismatic[..., None], 0.0, axes)
    bottom = np.where(prismatic[..., None], axes, moment)
    return np.swapaxes(np.concatenate([top, bottom], axis=-1), -1, -2)


def revolute_column(axis, p):
    r"""Twist column of a revolute joint, eq. (5) (and the revolute columns of eq. (1)).

    .. math::

        \mathbf{c}_r\left({}^{i}_{-j+r}J\right) =
        \begin{bmatrix} {}^{i}_{-j}\mathbf{a}_r \\ {}^{i}_{-j}\mathbf{a}_r \times {}^{i}\mathbf{p}_r
        \end{bmatrix}

    Parameters
    ----------
    axis : array_like, shape (3,)
        Direction of the joint axis ``a`` (normalized here; must be nonzero).
    p : array_like, shape (3,)
        ``p = P - A``: the platform point P relative to a point A on the axis.

    Returns
    -------
    numpy.ndarray, shape (6,)
        ``[a; a x p]``: the twist of the platform (angular velocity, velocity of P) for a unit
        joint rate.

    Raises
    ------
    ValueError
        If ``axis`` is zero or either argument has the wrong shape or non-finite entries.

    Examples
    --------
    >>> revolute_column([0, 0, 2], [1, 0, 0])
    array([0., 0., 1., 0., 1., 0.])
    """
    a = check_axis(axis, "axis")
    p = check_vector(p, "p")
    return joint_twists(a, np.zeros(3), p, False)


def prismatic_column(axis):
    """Twist column ``[0; a]`` of a prismatic joint along the unit ``axis`` (eq. (1)).

    Parameters
    ----------
    axis : array_like, shape (3,)
        Direction of the joint's translation (any nonzero length; normalized here).

    Examples
    --------
    >>> prismatic_column([0, 3, 0])
    array([0., 0., 0., 0., 1., 0.])
    """
    a = check_axis(axis, "axis")
    return np.concatenate([np.zeros(3), a])


def planar_revolute_column(p, sense=1.0):
    r"""Planar twist column ``[1; -p_y; p_x]`` of a revolute joint normal to the plane, eq. (5).

    In the plane a twist is ``[omega_z; v_x; v_y]`` (``m = 3``), ``v`` the velocity of the
    platform point P. A revolute joint through the point A, axis ``+z``, turning at unit rate
    gives ``omega_z = 1`` and ``v = e_z x (P - A)``: eq. (5) with ``a = e_z``, keeping the rows
    that do not vanish.

    .. math::

        \mathbf{c}_r = \begin{bmatrix} 1 \\ -p_y \\ p_x \end{bmatrix},\qquad
        \mathbf{p} = P - A

    Parameters
    ----------
    p : array_like, shape (2,)
        ``p = P - A``: the platform point P relative to the joint's centre A.
    sense : float, optional
        The joint axis ``sense * e_z``; normalized to ``+1`` or ``-1`` (must be nonzero).

    Returns
    -------
    numpy.ndarray, shape (3,)

    Raises
    ------
    ValueError
        If ``p`` does not have shape (2,), is not finite, or ``sense`` is zero.

    Examples
    --------
    >>> planar_revolute_column([0.3, 0.4])
    array([ 1. , -0.4,  0.3])
    """
    px, py = check_vector(p, "p", 2)
    sense = float(check_array(sense, "sense", shape=()))
    if abs(sense) <= TOL:
        raise ValueError(f"sense must be nonzero (the axis is sense * e_z), got {sense!r}")
    return np.sign(sense) * np.array([1.0, -py, px]) + 0.0  # + 0.0 turns -0.0 into 0.0


def planar_prismatic_column(u):
    r"""Planar twist column ``[0; u_x; u_y]`` of a prismatic joint along the unit ``u``, eq. (1).

    Parameters
    ----------
    u : array_like, shape (2,)
        Direction of sliding in the plane (normalized here; must be nonzero).

    Returns
    -------
    numpy.ndarray, shape (3,)

    Examples
    --------
    >>> planar_prismatic_column([0, 2])
    array([0., 0., 1.])
    """
    u = check_vector(u, "u", 2)
    norm = float(np.linalg.norm(u))
    if norm <= TOL:
        raise ValueError(f"u must be a nonzero direction, got length {norm:.3g}")
    return np.concatenate([[0.0], u / norm])


def moment_matrix(p):
    r"""The 6x3 matrix ``C`` of eq. (8), with ``C a = [a; a x p]`` for every axis ``a``.

    .. math::

        C = \begin{bmatrix} 1 & 0 & 0 \\ 0 & 1 & 0 \\ 0 & 0 & 1 \\
        0 & p_z & -p_y \\ -p_z & 0 & p_x \\ p_y & -p_x & 0 \end{bmatrix}

    Parameters
    ----------
    p : array_like, shape (3,)
        ``{}^i\mathbf{p}_r``: the platform point P relative to the backup joint's point.

    Returns
    -------
    numpy.ndarray, shape (6, 3)

    Examples
    --------
    >>> C = moment_matrix([0.3, 0.0, 0.416])
    >>> bool(np.allclose(C @ [0, 1, 0], revolute_column([0, 1, 0], [0.3, 0.0, 0.416])))
    True
    """
    p = check_vector(p, "p")
    return np.vstack([np.eye(3), -skew(p)])


def twist_transform(R=None, t=None):
    r"""6x6 map of twists ``[omega; v_P]`` under a change of frame and of reference point.

    A rigid change of world frame rotates both parts, ``omega' = R omega`` and ``v' = R v``; moving
    the reference point from P to Q adds ``omega' x (Q - P) = t x omega'`` with ``t = P - Q``
    expressed in the new frame:

    .. math::

        \begin{bmatrix}\omega' \\ v'\end{bmatrix} =
        \begin{bmatrix} R & 0 \\ [t]_\times R & R \end{bmatrix}
        \begin{bmatrix}\omega \\ v\end{bmatrix}

    Parameters
    ----------
    R : array_like, shape (3, 3), optional
        Rotation of the new frame (identity if omitted).
    t : array_like, shape (3,), optional
        Offset ``P - Q`` of the old reference point from the new one, in the new frame.

    Returns
    -------
    numpy.ndarray, shape (6, 6)
        ``T`` with ``twist' = T @ twist``. Wrenches transform with :func:`wrench_transform`,
        ``inv(T).T``, so that the dot product ``N . c`` is invariant.
    """
    R = check_rotation(R, "R")
    t = np.zeros(3) if t is None else check_vector(t, "t")
    T = np.zeros((6, 6))
    T[:3, :3] = R
    T[3:, 3:] = R
    T[3:, :3] = skew(t) @ R
    return T


def wrench_transform(R=None, t=None):
    """6x6 map of wrenches matching :func:`twist_transform`: ``inv(T).T``, keeping ``N . c``.

    Parameters
    ----------
    R : array_like, shape (3, 3), optional
        The rotation of :func:`twist_transform` (identity if omitted).
    t : array_like, shape (3,), optional
        Its translation, in metres (zero if omitted).

    Examples
    --------
    >>> R = np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])
    >>> T, W = twist_transform(R, [1, 2, 3]), wrench_transform(R, [1, 2, 3])
    >>> bool(np.allclose(W.T @ T, np.eye(6)))
    True
    """
    T = twist_transform(R, t)
    return check_matrix(np.linalg.inv(T).T, "T", 6, 6)


def twist_axis(column, P=None, tol=TOL):
    r"""The line of a revolute (zero-pitch) twist column: its unit direction and nearest point.

    A revolute joint with unit axis ``a`` through ``A`` has the column ``c = [a; a x (P - A)]``
    (eq. 5): the angular part is the direction and the moment part ``v`` is the velocity of the
    platform point ``P``. Of all points on the axis, the one nearest to ``P`` is

    .. math::

        A_0 = P + \frac{\boldsymbol{\omega}\times\mathbf{v}}{\|\boldsymbol{\omega}\|^2},
        \qquad \mathbf{c} = \begin{bmatrix}\boldsymbol{\omega}\\ \mathbf{v}\end{bmatrix}

    because ``v = omega x (P - A) = (A - P) x omega`` and, for ``A - P`` perpendicular to
    ``omega``, ``omega x v = |omega|^2 (A - P)``.

    Parameters
    ----------
    column : array_like, shape (6,)
        Twist ``[omega; v]``, ``v`` the velocity of ``P``.
    P : array_like, shape (3,), optional
        The platform reference point in world coordinates (the origin if omitted).
    tol : float, optional
        Relative tolerance on the pitch test ``omega . v = 0``.

    Returns
    -------
    a : numpy.ndarray, shape (3,)
        Unit direction ``omega / |omega|``.
    A0 : numpy.ndarray, shape (3,)
        The point of the axis nearest to ``P``.

    Raises
    ------
    ValueError
        If ``omega = 0`` (a prismatic or zero twist has no axis line), or ``omega . v != 0``
        (a screw of nonzero pitch, not a revolute column).

    Examples
    --------
    >>> from ftjam import revolute_column
    >>> a, A0 = twist_axis(revolute_column([0, 0, 2], [1.0, 0, 0]), P=[1.0, 0, 0])
    >>> a, A0
    (array([0., 0., 1.]), array([0., 0., 0.]))
    """
    c = check_vector(column, "column", 6)
    P = np.zeros(3) if P is None else check_vector(P, "P")
    omega, v = c[:3], c[3:]
    w2 = float(omega @ omega)
    if np.sqrt(w2) <= tol * max(1.0, float(np.linalg.norm(v))):
        raise ValueError(
            "column has a zero angular part: a prismatic or zero twist has no axis line"
        )
    pitch_scale = max(1.0, np.sqrt(w2) * float(np.linalg.norm(v)))
    if abs(float(omega @ v)) > 1e3 * tol * pitch_scale:
        raise ValueError(
            f"column is not a revolute twist: omega . v = {float(omega @ v):.3g} != 0 (nonzero "
            "pitch)"
        )
    return omega / np.sqrt(w2), P + np.cross(omega, v) / w2 + 0.0
