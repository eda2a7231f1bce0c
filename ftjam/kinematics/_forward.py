r"""Poses and products of exponentials: the forward kinematics of the branches' chains.

The pose convention (:func:`platform_rotation`, :func:`pose_from_platform`), the product of
exponentials of chains of six one-DOF joints (:func:`products_of_exponentials`), the twist
columns of eq. (1) (:func:`twist_columns`) and the forward kinematics of a configuration
(:class:`BranchChain`); the notes of :mod:`ftjam.kinematics` give the conventions.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field, fields

import numpy as np
from scipy.spatial.transform import Rotation

from ..checks import check_array
from ..screws import joint_twists, point_in_frame

__all__ = [
    "platform_rotation",
    "pose_from_platform",
    "ChainKinematics",
    "products_of_exponentials",
    "twist_columns",
    "BranchChain",
]


def platform_rotation(theta_x, theta_y, theta_z):
    r"""Platform rotation of a pose: ``R = Rz(theta_z) Ry(theta_y) Rx(theta_x)``, angles in degrees.

    .. math::

        R = R_z(\theta_z)\,R_y(\theta_y)\,R_x(\theta_x)

    (rotations about the fixed world axes, first ``x``, then ``y``, then ``z``; SciPy's
    extrinsic ``"xyz"`` Euler angles).

    Parameters
    ----------
    theta_x, theta_y, theta_z : float or array_like
        Angles in degrees; arrays broadcast against each other.

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> np.round(platform_rotation(0, 0, 90) @ [1, 0, 0], 12) + 0.0
    array([0., 1., 0.])
    >>> R = platform_rotation(10, 20, 30)
    >>> bool(np.allclose(R, platform_rotation(0, 0, 30) @ platform_rotation(0, 20, 0)
    ...                     @ platform_rotation(10, 0, 0)))
    True
    """
    angles = np.broadcast_arrays(
        *(
            check_array(t, name)
            for t, name in ((theta_x, "theta_x"), (theta_y, "theta_y"), (theta_z, "theta_z"))
        )
    )
    stacked = np.stack(angles, axis=-1)
    flat = stacked.reshape(-1, 3)
    if flat.shape[0] == 0:
        return np.zeros(stacked.shape[:-1] + (3, 3))
    R = Rotation.from_euler("xyz", flat, degrees=True).as_matrix()
    return R.reshape(stacked.shape[:-1] + (3, 3))


def pose_from_platform(R, P):
    """The pose ``[theta_x, theta_y, theta_z, p_x, p_y, p_z]`` (degrees) of a rotation and point.

    The inverse of :func:`platform_rotation` for ``|theta_y| < 90`` degrees.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
    P : array_like, shape (..., 3)

    Returns
    -------
    numpy.ndarray, shape (..., 6)

    Examples
    --------
    >>> pose = pose_from_platform(platform_rotation(10, -20, 30), [0.0, 0.1, 0.4])
    >>> np.round(pose, 12).tolist()
    [10.0, -20.0, 30.0, 0.0, 0.1, 0.4]
    """
    R = check_array(R, "R")
    P = check_array(P, "P")
    if R.shape[-2:] != (3, 3) or P.shape[-1:] != (3,) or R.shape[:-2] != P.shape[:-1]:
        raise ValueError(
            f"R must have shape (..., 3, 3) and P shape (..., 3) with the same batch shape, got "
            f"{R.shape} and {P.shape}"
        )
    flat = R.reshape(-1, 3, 3)
    # scipy's from_matrix orthonormalizes; a rotation is returned unchanged to rounding
    angles = Rotation.from_matrix(flat).as_euler("xyz", degrees=True).reshape(P.shape) + 0.0
    return np.concatenate([angles, P], axis=-1)


def _as_poses(pose):
    """Validate one pose (6,) or a batch (M, 6); return the batch and whether it was single."""
    arr = check_array(pose, "pose")
    single = arr.ndim == 1
    if single:
        arr = check_array(arr, "pose", shape=(6,))[None, :]
    else:
        arr = check_array(arr, "pose", shape=(None, 6))
        if arr.shape[0] == 0:
            raise ValueError("pose must hold at least one pose, got shape (0, 6)")
    return arr, single


def _mv(R, v):
    """Rotations (3, 3, N) times vectors (3, N), components first (fast for many small ones)."""
    return R[:, 0] * v[0] + R[:, 1] * v[1] + R[:, 2] * v[2]


def _mm(A, B):
    """Products of rotations (3, 3, N) and (3, 3, N) or one (3, 3, 1), components first."""
    return A[:, 0, None] * B[0][None] + A[:, 1, None] * B[1][None] + A[:, 2, None] * B[2][None]


@dataclass(frozen=True)
class ChainKinematics:
    r"""The products of exponentials of chains: where every joint and the platform are.

    What :func:`products_of_exponentials` returns, for ``N`` chains (the leading dimensions
    are those of the batch; the model's own batches keep their pose and branch dimensions).

    Attributes
    ----------
    axes, points : numpy.ndarray, shape (N, 6, 3)
        Each joint's axis and a point on it, moved by the joints before it (a prismatic joint
        repeats the point of the joint before it), world frame.
    R : numpy.ndarray, shape (N, 3, 3)
        The platform's rotation.
    P : numpy.ndarray, shape (N, 3)
        The platform point.
    link_R : numpy.ndarray, shape (N, 7, 3, 3), or None
        The rotation of the rigid motion ``X -> link_R X + link_t`` of the link after each
        joint (entry 0: the first link, which does not move); None when not computed.
    link_t : numpy.ndarray, shape (N, 7, 3), or None
        Its translation.

    Examples
    --------
    >>> from ftjam.model import example_manipulator
    >>> ch = example_manipulator().chains(example_manipulator().home_pose)
    >>> fk = products_of_exponentials(np.zeros((1, 6)), ch.axes[:1], ch.points[:1],
    ...                               np.zeros((1, 6), bool), ch.R[0], ch.P[0])
    >>> fk.P.shape, fk.link_R.shape
    ((1, 3), (1, 7, 3, 3))
    """

    axes: np.ndarray
    points: np.ndarray
    R: np.ndarray
    P: np.ndarray
    link_R: np.ndarray | None = field(default=None, repr=False)
    link_t: np.ndarray | None = field(default=None, repr=False)

    def take(self, index):
        """The chains ``index`` (any NumPy index of the leading dimension) of every array.

        Parameters
        ----------
        index : int, slice or array_like

        Returns
        -------
        ChainKinematics
        """
        return type(self)(**{f.name: _take(getattr(self, f.name), index) for f in fields(self)})

    def reshape(self, batch):
        """The same kinematics with the leading dimension reshaped to ``batch``.

        Parameters
        ----------
        batch : tuple of int

        Returns
        -------
        ChainKinematics
        """
        return type(self)(**{f.name: _reshape(getattr(self, f.name), batch) for f in fields(self)})

    def __getitem__(self, key):
        """Deprecated dictionary access (``fk["P"]``): use the attribute (``fk.P``).

        Parameters
        ----------
        key : str
        """
        warnings.warn(
            f"ChainKinematics[{key!r}] is deprecated; use the attribute .{key}",
            DeprecationWarning,
            stacklevel=2,
        )
        try:
            return getattr(self, key)
        except AttributeError:
            raise KeyError(key) from None


def _take(value, index):
    return None if value is None else value[index]


def _reshape(value, batch):
    return None if value is None else value.reshape(tuple(batch) + value.shape[1:])


def _poe(theta, axes0, points0, prismatic, base_points, M_R, M_p, links=True):
    """Products of exponentials of flat joint values ``theta`` (N, 6): :func:`_poe_batch`, or
    for one chain :func:`_poe_one` (the same numbers, faster)."""
    if theta.shape[0] == 1:
        return _poe_one(theta, axes0, points0, prismatic, base_points, M_R, M_p, links)
    return _poe_batch(theta, axes0, points0, prismatic, base_points, M_R, M_p, links)


def _poe_batch(theta, axes0, points0, prismatic, base_points, M_R, M_p, links=True):
    r"""Products of exponentials (module notes) of flat joint values ``theta`` (N, 6).

    ``axes0``, ``points0`` (N, 6, 3), ``prismatic`` (N, 6) and ``base_points`` (N, 3) are the
    home screws of each problem's branch. Joint ``k``'s motion is Rodrigues' rotation
    ``R_k = cos(theta) I + sin(theta) [a]x + (1 - cos(theta)) a a^T`` about the line through
    ``A_k`` (``t_k = A_k - R_k A_k``), or the translation ``t_k = theta a_k``.
    """
    N = theta.shape[0]
    c, s = np.cos(theta).T, np.sin(theta).T  # (6, N)
    A0 = np.transpose(axes0, (1, 2, 0))  # (6, 3, N)
    P0 = np.transpose(points0, (1, 2, 0))
    pri = prismatic.T
    eye = np.eye(3)[:, :, None]
    RG = np.broadcast_to(eye, (3, 3, N))
    tG = np.zeros((3, N))
    axes = np.empty((6, 3, N))
    points = np.empty((6, 3, N))
    if links:
        link_R = np.empty((7, 3, 3, N))
        link_t = np.empty((7, 3, N))
        link_R[0], link_t[0] = RG, tG
    for k in range(6):
        a, A = A0[k], P0[k]
        axes[k] = _mv(RG, a)
        points[k] = _mv(RG, A) + tG
        ck, sk = c[k], s[k]
        Rk = (1.0 - ck) * a[:, None] * a[None, :]
        for i in range(3):
            Rk[i, i] += ck
        Rk[0, 1] -= sk * a[2]
        Rk[0, 2] += sk * a[1]
        Rk[1, 0] += sk * a[2]
        Rk[1, 2] -= sk * a[0]
        Rk[2, 0] -= sk * a[1]
        Rk[2, 1] += sk * a[0]
        tk = A - _mv(Rk, A)
        if pri[k].any():
            # a prismatic joint has no point: draw it at the point of the joint before it
            prev = points[k - 1] if k > 0 else base_points.T
            points[k] = np.where(pri[k], prev, points[k])
            Rk = np.where(pri[k], eye, Rk)
            tk = np.where(pri[k], a * theta[:, k], tk)
        tG = _mv(RG, tk) + tG
        RG = _mm(RG, Rk)
        if links:
            link_R[k + 1], link_t[k + 1] = RG, tG
    return ChainKinematics(
        axes=np.transpose(axes, (2, 0, 1)),
        points=np.transpose(points, (2, 0, 1)),
        R=np.transpose(_mm(RG, M_R[:, :, None]), (2, 0, 1)),
        P=(_mv(RG, M_p[:, None]) + tG).T,
        link_R=np.transpose(link_R, (3, 0, 1, 2)) if links else None,
        link_t=np.transpose(link_t, (2, 0, 1)) if links else None,
    )


def _mv1(R, v):
    """:func:`_mv` of one rotation (nested lists) and one vector: the same operations."""
    return [R[i][0] * v[0] + R[i][1] * v[1] + R[i][2] * v[2] for i in range(3)]


def _mm1(A, B):
    """:func:`_mm` of two rotations (nested lists): the same operations."""
    return [[A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j] for j in range(3)]
            for i in range(3)]  # fmt: skip


def _poe_one(theta, axes0, points0, prismatic, base_points, M_R, M_p, links=True):
    """:func:`_poe` of one chain (``N = 1``, the inverse kinematics' Newton steps), in Python
    floats: the same operations in the same order as the batched path, so the same result to
    the last bit (``tests/test_kinematics_forward.py`` checks), about ten times faster for one
    chain than numpy's calls on arrays of one column."""
    c, s = np.cos(theta)[0].tolist(), np.sin(theta)[0].tolist()
    th = theta[0].tolist()
    A0, P0, pri = axes0[0].tolist(), points0[0].tolist(), prismatic[0].tolist()
    eye = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    RG, tG = eye, [0.0, 0.0, 0.0]
    axes, points, link_R, link_t = [], [], [RG], [tG]
    for k in range(6):
        a, A = A0[k], P0[k]
        axes.append(_mv1(RG, a))
        points.append([x + t for x, t in zip(_mv1(RG, A), tG, strict=True)])
        ck, sk = c[k], s[k]
        Rk = [[(1.0 - ck) * a[i] * a[j] for j in range(3)] for i in range(3)]
        for i in range(3):
            Rk[i][i] += ck
        Rk[0][1] -= sk * a[2]
        Rk[0][2] += sk * a[1]
        Rk[1][0] += sk * a[2]
        Rk[1][2] -= sk * a[0]
        Rk[2][0] -= sk * a[1]
        Rk[2][1] += sk * a[0]
        tk = [x - y for x, y in zip(A, _mv1(Rk, A), strict=True)]
        if pri[k]:
            # a prismatic joint has no point: draw it at the point of the joint before it
            points[k] = list(points[k - 1]) if k > 0 else base_points[0].tolist()
            Rk = eye
            tk = [x * th[k] for x in a]
        tG = [x + t for x, t in zip(_mv1(RG, tk), tG, strict=True)]
        RG = _mm1(RG, Rk)
        link_R.append(RG)
        link_t.append(tG)
    P = [x + t for x, t in zip(_mv1(RG, M_p.tolist()), tG, strict=True)]
    return ChainKinematics(
        axes=np.array([axes]),
        points=np.array([points]),
        R=np.array([_mm1(RG, M_R.tolist())]),
        P=np.array([P]),
        link_R=np.array([link_R]) if links else None,
        link_t=np.array([link_t]) if links else None,
    )


#: Twist columns of eq. (1), batched (the one formula, :func:`ftjam.screws.joint_twists`).
_twists = joint_twists


def products_of_exponentials(theta, axes, points, prismatic, M_R, M_p, base_points=None):
    r"""Forward kinematics of serial chains of six one-DOF joints by products of exponentials.

    The machinery of :class:`ParallelManipulator` (module notes) for chains given by their
    screws at a reference configuration (where every ``theta`` is 0), not necessarily the home
    pose: joint ``k`` turns about the line through ``points[k]`` along ``axes[k]`` (revolute)
    or translates along ``axes[k]`` (prismatic), and

    .. math::

        T(\theta) = e^{[\mathcal{S}_1]\theta_1}\cdots e^{[\mathcal{S}_6]\theta_6}\,M,
        \qquad M = (M_R, M_p).

    Parameters
    ----------
    theta : array_like, shape (N, 6)
        Joint values from the reference configuration (radians, metres), one chain per row.
    axes : array_like, shape (N, 6, 3)
        Unit joint axes at the reference configuration, world frame.
    points : array_like, shape (N, 6, 3)
        A point on each revolute joint's axis at the reference configuration.
    prismatic : array_like of bool, shape (N, 6)
        Which joints are prismatic.
    M_R : array_like, shape (3, 3)
        The platform's rotation at the reference configuration.
    M_p : array_like, shape (3,)
        The platform point at the reference configuration.
    base_points : array_like, shape (N, 3), optional
        Where a prismatic first joint is drawn (its point is its base point); the origin if
        omitted.

    Returns
    -------
    ChainKinematics
        ``axes``, ``points`` (N, 6, 3): each joint's axis and point moved by the joints
        before it (a prismatic joint repeats the point of the joint before it);
        ``R`` (N, 3, 3) and ``P`` (N, 3): the platform; ``link_R`` (N, 7, 3, 3) and
        ``link_t`` (N, 7, 3): the rigid motion ``X -> link_R X + link_t`` of the link after
        each joint (entry 0: the first link, which does not move).

    Examples
    --------
    >>> from ftjam.model import example_manipulator
    >>> m = example_manipulator()
    >>> ch = m.chains(m.home_pose)
    >>> fk = products_of_exponentials(np.zeros((1, 6)), ch.axes[:1], ch.points[:1],
    ...                               np.zeros((1, 6), bool), ch.R[0], ch.P[0])
    >>> np.round(fk.P, 9) + 0.0
    array([[0.   , 0.   , 0.416]])
    """
    theta = check_array(theta, "theta", shape=(None, 6))
    n = theta.shape[0]
    axes = check_array(axes, "axes", shape=(n, 6, 3))
    points = check_array(points, "points", shape=(n, 6, 3))
    prismatic = np.asarray(prismatic, dtype=bool)
    if prismatic.shape != (n, 6):
        raise ValueError(f"prismatic must have shape ({n}, 6), got {prismatic.shape}")
    M_R = check_array(M_R, "M_R", shape=(3, 3))
    M_p = check_array(M_p, "M_p", shape=(3,))
    if base_points is None:
        base = np.zeros((n, 3))
    else:
        base = check_array(base_points, "base_points", shape=(n, 3))
    return _poe(theta, axes, points, prismatic, base, M_R, M_p, links=True)


def twist_columns(axes, points, P, prismatic):
    r"""Twist columns of eq. (1) at the platform point ``P``: the branch Jacobians of chains.

    .. math::

        \mathbf{c}_k = \begin{bmatrix}\mathbf{a}_k \\ \mathbf{a}_k\times(P - A_k)
        \end{bmatrix}\;\text{(R)},\qquad
        \mathbf{c}_k = \begin{bmatrix}\mathbf{0} \\ \mathbf{a}_k\end{bmatrix}\;\text{(P)}

    Parameters
    ----------
    axes, points : array_like, shape (..., n, 3)
        The joints' world axes and points (as :func:`products_of_exponentials` returns them).
    P : array_like, shape (..., 3)
        The platform point.
    prismatic : array_like of bool, shape (..., n)

    Returns
    -------
    numpy.ndarray, shape (..., 6, n)

    Examples
    --------
    >>> twist_columns([[0.0, 0.0, 1.0]], [[1.0, 0.0, 0.0]], [0.0, 0.0, 0.0], [False])[:, 0]
    array([ 0.,  0.,  1.,  0., -1.,  0.])
    """
    axes = check_array(axes, "axes")
    points = check_array(points, "points")
    P = check_array(P, "P")
    prismatic = np.asarray(prismatic, dtype=bool)
    return _twists(axes, points, P, prismatic)


# ------------------------------------------------------------------------------------------
# The chain of one configuration
# ------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class BranchChain:
    """Forward kinematics of branches at joint readings ``q`` (leading batch axes ``...``).

    Attributes
    ----------
    q : numpy.ndarray, shape (..., 6)
        Joint readings (radians for R, metres for P joints).
    axes : numpy.ndarray, shape (..., 6, 3)
        Unit joint axes in world coordinates.
    points : numpy.ndarray, shape (..., 6, 3)
        A point on each joint axis (a prismatic joint repeats the point of the joint before
        it, or the branch's base point).
    centre : numpy.ndarray, shape (..., 3)
        The point of the last joint (the spherical centre of an S at the platform).
    R : numpy.ndarray, shape (..., 3, 3)
        Platform rotation implied by the chain.
    P : numpy.ndarray, shape (..., 3)
        Platform point implied by the chain.
    link_origins : dict of (str or int) to numpy.ndarray, each shape (..., 3)
        Origin of each link frame (see :meth:`ParallelManipulator.link_frame`).
    link_rotations : dict of (str or int) to numpy.ndarray, each shape (..., 3, 3)
        Orientation of each link frame in the world.
    """

    q: np.ndarray
    axes: np.ndarray
    points: np.ndarray
    centre: np.ndarray
    R: np.ndarray
    P: np.ndarray
    link_origins: dict = field(repr=False)
    link_rotations: dict = field(repr=False)

    @property
    def pose(self):
        """The pose ``[theta_x, theta_y, theta_z, p_x, p_y, p_z]`` of ``R`` and ``P``, (..., 6).

        Examples
        --------
        >>> from ftjam.model import EXAMPLE_POSE, example_manipulator
        >>> m = example_manipulator()
        >>> ch = m.branch_forward_kinematics(0, m.inverse_kinematics(EXAMPLE_POSE)[0])
        >>> np.round(ch.pose, 9) + 0.0
        array([0.   , 0.   , 0.   , 0.   , 0.   , 0.416])
        """
        return pose_from_platform(self.R, self.P)


def _chain(fk, q, link_frames):
    """The :class:`BranchChain` of a product of exponentials ``fk`` (with links) at readings ``q``.

    Link ``k`` (0: the base; ``k``: the link after joint ``k``) moves with the rigid motion of
    the first ``k`` joints; a named frame ``name -> (k, origins, rotations)`` (its home frame)
    is carried along by its link (:meth:`~ftjam.kinematics.ParallelManipulator.link_frame`).
    """
    origins, rotations = {}, {}
    for k in range(fk.link_t.shape[-2]):  # the base and the link after each joint
        origins[k] = fk.link_t[..., k, :]
        rotations[k] = fk.link_R[..., k, :, :]
    for name, (k, o0, F0) in link_frames.items():
        RG, tG = fk.link_R[..., k, :, :], fk.link_t[..., k, :]
        origins[name] = point_in_frame(RG, tG, o0)
        rotations[name] = RG @ F0
    return BranchChain(
        q=q,
        axes=fk.axes,
        points=fk.points,
        centre=fk.points[..., 5, :],
        R=fk.R,
        P=fk.P,
        link_origins=origins,
        link_rotations=rotations,
    )
