r"""Kinematics of any parallel manipulator from its description: products of exponentials.

A :class:`ParallelManipulator` is built from a :class:`~ftjam.description.ManipulatorDescription`
(:func:`ftjam.load_manipulator` reads one from a TOML file or a dict). Each branch is a serial
chain of six one-degree-of-freedom joints, revolute (R) or prismatic (P), from the base to the
platform; U and S joints of the description are two and three revolute joints through one point.

**Product of exponentials** (the convention of *Modern Robotics*, Lynch and Park, ch. 4).
Every joint axis ``a_k`` and point ``A_k`` is given in the world frame at the *home pose*, where
every joint value ``theta_k`` is zero. The platform's motion for joint values ``theta`` is

.. math::

    T(\theta) = e^{[\mathcal{S}_1]\theta_1}\,e^{[\mathcal{S}_2]\theta_2}\cdots
    e^{[\mathcal{S}_6]\theta_6}\,M,

with ``M`` the home pose of the platform and, for a revolute joint, ``e^{[S]theta}`` the rotation
by ``theta`` about the line through ``A_k`` along ``a_k`` (a prismatic joint translates by
``theta a_k``). A joint's *reading* ``q_k`` is ``theta_k`` plus the branch's optional
``home_joint_values`` (zero by default), so that an encoder whose zero is not at home is described
as it is.

**Twists** follow the package's convention (README, eq. 1): column ``k`` of the branch Jacobian
is the twist ``[omega; v_P]`` of the platform for a unit rate of joint ``k``, with ``v_P`` the
velocity of the platform point ``P``:

.. math::

    \mathbf{c}_k = \begin{bmatrix}\mathbf{a}_k \\ \mathbf{a}_k\times(P - A_k)\end{bmatrix}
    \;\text{(R)},\qquad
    \mathbf{c}_k = \begin{bmatrix}\mathbf{0} \\ \mathbf{a}_k\end{bmatrix}\;\text{(P)},

where ``a_k`` and ``A_k`` are the axis and point of joint ``k`` moved by the joints before it.

**Poses** are ``[theta_x, theta_y, theta_z, p_x, p_y, p_z]``: angles in degrees, the platform
point in metres, and ``R = R_z(theta_z) R_y(theta_y) R_x(theta_x)`` (:func:`platform_rotation`,
SciPy's extrinsic ``"xyz"`` Euler angles).

**Inverse kinematics** (:meth:`ParallelManipulator.inverse_kinematics`) solves every branch of
every pose at once by Newton's method on the pose error, by continuation along the straight path
of poses from the home pose (in steps of at most :data:`STEP_ANGLE` degrees and
:data:`STEP_LENGTH` times the size of the manipulator, the largest extent of its joints), to a
residual below :data:`IK_RESIDUAL` followed by one more Newton step (the error squares). Each
Newton step is at most 0.5 (radians or metres) in every joint; a branch that fails is tried once
more with steps four times shorter. A branch of a pose is reported (never silently solved on
another branch of solutions) when Newton's method does not converge (*unreachable*), when the
solution is singular (its branch Jacobian has ``sigma_min <= sqrt(TOL) sigma_max``), or when the
sign of the branch Jacobian's determinant differs from its sign at home (the branch crossed a
singularity on the way: *another working mode*). So a pose is *reachable* when each branch
reaches it from home along that path without a singularity.
"""

from __future__ import annotations

import enum
from collections import OrderedDict
from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation

from .backups import BackupLocation
from .checks import TOL, check_array, check_index
from .description import ManipulatorDescription
from .jacobians import branch_jacobian
from .jacobians import parallel_jacobian as _core_parallel_jacobian
from .screws import joint_twists

__all__ = [
    "IK_RESIDUAL",
    "SINGULAR_RCOND",
    "IKStatus",
    "REASONS",
    "STEP_ANGLE",
    "STEP_LENGTH",
    "platform_rotation",
    "pose_from_platform",
    "DRAWS_PER_REACHABLE",
    "sample_reachable",
    "products_of_exponentials",
    "twist_columns",
    "BranchChain",
    "ParallelManipulator",
]

#: Newton's method stops when the pose error (radians and metres, largest component) is below.
IK_RESIDUAL = 1e-11
#: A branch is singular when ``sigma_min / sigma_max`` of its Jacobian is at most this.
SINGULAR_RCOND = float(np.sqrt(TOL))
#: Largest change of a pose angle, degrees, per continuation step of the inverse kinematics.
STEP_ANGLE = 10.0
#: Largest move of the platform point per continuation step, as a fraction of the size.
STEP_LENGTH = 0.1

_MID_RESIDUAL = 1e-7  # intermediate continuation steps
_MID_ITERATIONS = 10
_FINAL_ITERATIONS = 30
_MAX_STEPS = 64
_CACHE_SIZE = 8


class IKStatus(enum.IntEnum):
    """The status of a branch at a pose after the inverse kinematics (stored as ``int8``).

    Attributes
    ----------
    OK
        Solved: the branch reaches the pose from home, nonsingular, in its working mode.
    UNREACHABLE
        Newton's method finds no configuration of the branch on the path from the home pose.
    SINGULAR
        The branch Jacobian at the solution has ``sigma_min <= SINGULAR_RCOND sigma_max``.
    OTHER_MODE
        The branch Jacobian's determinant changed sign on the path: another working mode.
    """

    OK = 0
    UNREACHABLE = 1
    SINGULAR = 2
    OTHER_MODE = 3


#: Poses solved together by the inverse kinematics: a block's arrays stay in the processor
#: cache (measured on the Gough-Stewart platform: a third faster than one block of 16,384
#: poses). Speed only.
_IK_BLOCK = 1024

#: The text of each status code of a branch at a pose but :attr:`IKStatus.OK`.
REASONS = {
    IKStatus.UNREACHABLE: "unreachable: Newton's method finds no configuration of the branch "
    "on the path of poses from the home pose",
    IKStatus.SINGULAR: "singular: the branch Jacobian has no inverse "
    "(sigma_min <= sqrt(TOL) sigma_max)",
    IKStatus.OTHER_MODE: "another working mode: the branch Jacobian's determinant changed sign "
    "on the path from the home pose (the branch crossed a singularity)",
}


# ------------------------------------------------------------------------------------------
# Poses
# ------------------------------------------------------------------------------------------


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


def _rotation_error(R_target, R):
    """Rotation vector of ``R_target R^T`` (world frame), (..., 3), for every angle up to pi.

    SciPy's :meth:`~scipy.spatial.transform.Rotation.as_rotvec`: a turn by exactly pi has a
    rotation vector of length pi (the skew part of ``R_target R^T`` vanishes there, so a formula
    built on it alone would call the error zero and let Newton's method accept a platform turned
    by 180 degrees).
    """
    E = R_target @ np.swapaxes(R, -1, -2)
    flat = E.reshape(-1, 3, 3)
    if flat.shape[0] == 0:
        return np.zeros(E.shape[:-1])
    return Rotation.from_matrix(flat).as_rotvec().reshape(E.shape[:-1])


def _mv(R, v):
    """Rotations (3, 3, N) times vectors (3, N), components first (fast for many small ones)."""
    return R[:, 0] * v[0] + R[:, 1] * v[1] + R[:, 2] * v[2]


def _mm(A, B):
    """Products of rotations (3, 3, N) and (3, 3, N) or one (3, 3, 1), components first."""
    return A[:, 0, None] * B[0][None] + A[:, 1, None] * B[1][None] + A[:, 2, None] * B[2][None]


def _poe(theta, axes0, points0, prismatic, base_points, M_R, M_p, links=True):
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
    out = {
        "axes": np.transpose(axes, (2, 0, 1)),
        "points": np.transpose(points, (2, 0, 1)),
        "R": np.transpose(_mm(RG, M_R[:, :, None]), (2, 0, 1)),
        "P": (_mv(RG, M_p[:, None]) + tG).T,
    }
    if links:
        out["link_R"] = np.transpose(link_R, (3, 0, 1, 2))
        out["link_t"] = np.transpose(link_t, (2, 0, 1))
    return out


#: Twist columns of eq. (1), batched (the one formula, :func:`ftjam.screws.joint_twists`).
_twists = joint_twists


#: The sampler gives up when fewer than one drawn pose in this many is reachable.
DRAWS_PER_REACHABLE = 1000


def sample_reachable(model, low, high, n, seed=0):
    """The first ``n`` reachable poses of a seeded uniform stream over a box, (n, 6).

    Poses are drawn from ``np.random.default_rng(seed).uniform(low, high)`` in batches; a pose
    is kept when every branch reaches it without a singularity (``model.reachable``). The
    stream does not depend on the batch sizes, so the poses kept are the same whatever they
    are, and a smaller ``n`` gives a prefix. The sampler gives up as soon as fewer than one
    pose in :data:`DRAWS_PER_REACHABLE` has been reachable: after 1,000 unreachable poses when
    none is, in about a second, not after ten thousand.

    Parameters
    ----------
    model : ParallelManipulator
        The manipulator whose reachability decides.
    low, high : array_like, shape (6,)
        Corners of the box (degrees, metres).
    n : int
        Number of poses wanted (at least 1).
    seed : int, optional
        Seed of the stream.

    Returns
    -------
    numpy.ndarray, shape (n, 6)

    Raises
    ------
    ValueError
        If fewer than one pose in :data:`DRAWS_PER_REACHABLE` of the box is reachable.
    """
    rng = np.random.default_rng(seed)
    kept, solved, n_kept, drawn = [], [], 0, 0
    while n_kept < n:
        allowed = DRAWS_PER_REACHABLE * (n_kept + 1) - drawn
        if allowed <= 0:
            raise ValueError(
                f"workspace: only {n_kept} of {drawn} sampled poses of {model.name} are "
                "reachable; choose a box closer to its home pose"
            )
        rate = 1.0 if drawn == 0 else max(n_kept / drawn, 1.0 / DRAWS_PER_REACHABLE)
        # a batch a little larger than what the acceptance so far says is missing saves
        # inverse kinematics; never more than the rule above allows before giving up
        batch = min(max(64, int((n - n_kept) / rate * 9 / 8) + 16), allowed)
        poses = rng.uniform(low, high, size=(batch, 6))
        drawn += batch
        ok = model.reachable(poses)
        theta = model._solve(poses)[0]  # the solution reachable() found (cached)
        kept.append(poses[ok])
        solved.append(theta[ok])
        n_kept += int(ok.sum())
    poses = np.concatenate(kept)[:n]
    # the solutions of the kept poses, remembered for the study's Jacobians: the inverse
    # kinematics of a pose runs once (it is most of a large study's time)
    model._remember(
        poses,
        np.concatenate(solved)[:n],
        np.zeros(poses.shape[:1] + theta.shape[1:2], dtype=np.int8),
    )
    return poses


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
    dict of str to numpy.ndarray
        ``"axes"``, ``"points"`` (N, 6, 3): each joint's axis and point moved by the joints
        before it (a prismatic joint repeats the point of the joint before it);
        ``"R"`` (N, 3, 3) and ``"P"`` (N, 3): the platform; ``"link_R"`` (N, 7, 3, 3) and
        ``"link_t"`` (N, 7, 3): the rigid motion ``X -> link_R X + link_t`` of the link after
        each joint (entry 0: the first link, which does not move).

    Examples
    --------
    >>> from ftjam.model import example_manipulator
    >>> m = example_manipulator()
    >>> ch = m.chains(m.home_pose)
    >>> fk = products_of_exponentials(np.zeros((1, 6)), ch.axes[:1], ch.points[:1],
    ...                               np.zeros((1, 6), bool), ch.R[0], ch.P[0])
    >>> np.round(fk["P"], 9) + 0.0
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
        >>> ch = m.branch_forward_kinematics(0, m.joint_angles(EXAMPLE_POSE)[0])
        >>> np.round(ch.pose, 9) + 0.0
        array([0.   , 0.   , 0.   , 0.   , 0.   , 0.416])
        """
        return pose_from_platform(self.R, self.P)


# ------------------------------------------------------------------------------------------
# The model
# ------------------------------------------------------------------------------------------


class ParallelManipulator:
    r"""A parallel manipulator of branches of six one-DOF joints, from its description.

    Parameters
    ----------
    description : ManipulatorDescription
        From :func:`ftjam.description.read_description` or
        :func:`ftjam.description.description_from_dict`.
    geometry : object, optional
        The dimensions the description was built from, if it was built in code (the paper's
        example keeps its :class:`~ftjam.model.Geometry` here); only stored.
    link_frames : dict, optional
        Named link frames: ``name -> (k, origins, rotations)`` with ``k`` the link index (0:
        the base; ``k``: the link after joint ``k``), and the frame's origin ``(n_branches, 3)``
        and rotation ``(n_branches, 3, 3)`` of every branch at the home pose. ``"base"`` (the
        world frame on link 0) is always defined.
    backup_locations : sequence of BackupLocation, optional
        The candidate backup locations (the description's if omitted).

    Attributes
    ----------
    n_branches : int
    n_joints : int
        Six one-DOF joints per branch.
    active : tuple of tuple of int
        0-based active joints of each branch.
    home_pose : numpy.ndarray, shape (6,)
    joint_types : tuple of tuple of str
        ``"R"`` or ``"P"`` for every joint of every branch.

    Examples
    --------
    >>> import ftjam
    >>> m = ftjam.builtin_manipulator("gough-stewart")
    >>> m.n_branches, m.active[0], m.joint_types[0]
    (6, (2,), ('R', 'R', 'P', 'R', 'R', 'R'))
    >>> q = m.inverse_kinematics(m.home_pose + [5, -3, 2, 0.01, 0.02, -0.03])
    >>> q.shape
    (6, 6)
    """

    n_joints = 6

    def __init__(self, description, *, geometry=None, link_frames=None, backup_locations=None):
        if not isinstance(description, ManipulatorDescription):
            raise ValueError(
                f"description must be a ManipulatorDescription, got {type(description).__name__}"
            )
        self.description = description
        self.name = description.name
        self.geometry = geometry
        br = description.branches
        self.n_branches = len(br)
        self.active = tuple(b.active for b in br)
        self.joint_types = tuple(b.joint_types for b in br)
        self.home_pose = np.array(description.home_pose, dtype=float)
        self.home_pose.setflags(write=False)
        self._axes0 = np.array([b.axes for b in br])  # (nb, 6, 3)
        self._points0 = np.array([b.points for b in br])
        self._prismatic = np.array([[t == "P" for t in b.joint_types] for b in br])
        self._home_q = np.array([b.home_joint_values for b in br])
        self._M_R = platform_rotation(*self.home_pose[:3])
        self._M_p = self.home_pose[3:].copy()
        self.base_points = np.array([b.base_point for b in br])
        self._platform_points0 = np.array([b.platform_point for b in br])
        spread = np.vstack([self._points0.reshape(-1, 3), self.base_points, self._M_p[None]])
        self.size = float(max(np.ptp(spread, axis=0).max(), 1e-3))
        frames = {"base": (0, np.zeros((self.n_branches, 3)), np.tile(np.eye(3), (len(br), 1, 1)))}
        for name, (k, origins, rotations) in (link_frames or {}).items():
            k = check_index(k, self.n_joints + 1, f"link_frames[{name!r}] link")
            origins = check_array(origins, "origins", shape=(self.n_branches, 3))
            rotations = check_array(rotations, "rotations", shape=(self.n_branches, 3, 3))
            frames[name] = (k, origins, rotations)
        self.link_frames = frames
        self._backups = None if backup_locations is None else tuple(backup_locations)
        self._cache = OrderedDict()
        self._home_fk = self._fk(np.zeros(self._home_q.shape), links=False)
        self._home_sign = np.sign(np.linalg.det(self._jacobian_of(self._home_fk)))

    def __repr__(self):
        return f"ParallelManipulator({self.name!r}, {self.n_branches} branches)"

    # -- description data -----------------------------------------------------------------

    @property
    def backup_locations(self):
        """The candidate backup locations of the description, tuple of BackupLocation.

        Examples
        --------
        >>> from ftjam.model import example_manipulator
        >>> [loc.name for loc in example_manipulator().backup_locations][:3]
        ['A', 'base_mid', 'link1_mid']
        """
        if self._backups is None:
            names = []
            for b in self.description.branches:
                names += [s.name for s in b.backups if s.name not in names]
            locs = []
            for name in names:
                specs = [
                    next((s for s in b.backups if s.name == name), None)
                    for b in self.description.branches
                ]
                links = {s.link for s in specs if s is not None}
                if len(links) != 1:
                    raise ValueError(
                        f"backup location {name!r} is on different links in different branches"
                    )
                types = {s.type for s in specs if s is not None}
                if len(types) != 1:
                    raise ValueError(
                        f"backup location {name!r} has different types in different branches"
                    )
                points = tuple(None if s is None else s.point for s in specs)
                locs.append(
                    BackupLocation(name, links.pop(), branch_points=points, type=types.pop())
                )
            self._backups = tuple(locs)
        return self._backups

    @property
    def workspace(self):
        """The documented box of poses as absolute bounds ``(low, high)``, each shape (6,).

        Examples
        --------
        >>> from ftjam.model import example_manipulator
        >>> low, high = example_manipulator().workspace
        >>> np.round(high, 3).tolist()
        [15.0, 15.0, 15.0, 0.1, 0.1, 0.5]
        """
        d = self.description
        return self.home_pose + np.array(d.workspace_low), self.home_pose + np.array(
            d.workspace_high
        )

    def sample_poses(self, n, seed=0):
        """``n`` reachable poses drawn uniformly from :attr:`workspace`, reproducibly, (n, 6).

        Parameters
        ----------
        n : int
            Number of poses (at least 1).
        seed : int, optional
            Seed of ``numpy.random.default_rng``.

        Raises
        ------
        ValueError
            If ``n < 1`` or fewer than one pose in a thousand of the box is reachable
            (:func:`sample_reachable`).

        Examples
        --------
        >>> from ftjam.model import example_manipulator
        >>> example_manipulator().sample_poses(3, seed=1).shape
        (3, 6)
        """
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
            raise ValueError(f"n must be a positive integer number of poses, got {n!r}")
        low, high = self.workspace
        return sample_reachable(self, low, high, int(n), seed)

    def link_index(self, link):
        """The link index (0: base, ``k``: after joint ``k``) of a link name or index.

        Parameters
        ----------
        link : int or str
            A link index (0 to 6) or the name of a link frame (``link_frames``).

        Returns
        -------
        int

        Examples
        --------
        >>> from ftjam.model import example_manipulator
        >>> m = example_manipulator()
        >>> m.link_index("forearm"), m.link_index(2)
        (3, 2)
        """
        if isinstance(link, str):
            if link not in self.link_frames:
                raise ValueError(
                    f"link must be an index 0..{self.n_joints} or one of "
                    f"{tuple(self.link_frames)}, got {link!r}"
                )
            return self.link_frames[link][0]
        return check_index(link, self.n_joints + 1, "link")

    # -- forward kinematics ---------------------------------------------------------------

    def _fk(self, theta, b_idx=None, links=True):
        """PoE of joint values ``theta`` from home: axes, points, links, R, P.

        ``theta`` is (..., nb, 6) for every branch, or (n, 6) of the branches ``b_idx`` (n,).
        """
        theta = np.asarray(theta, dtype=float)
        if b_idx is None:
            batch = theta.shape[:-1]
            b_idx = np.broadcast_to(np.arange(self.n_branches), batch).reshape(-1)
            flat = theta.reshape(-1, 6)
        else:
            batch = theta.shape[:-1]
            flat = theta
        out = _poe(
            flat,
            self._axes0[b_idx],
            self._points0[b_idx],
            self._prismatic[b_idx],
            self.base_points[b_idx],
            self._M_R,
            self._M_p,
            links,
        )
        return {k: v.reshape(batch + v.shape[1:]) for k, v in out.items()}

    def _jacobian_of(self, fk, P=None, b_idx=None):
        """Twist columns ``[a; a x (P - A)]`` (R) and ``[0; a]`` (P): (..., nb, 6, 6)."""
        prismatic = self._prismatic if b_idx is None else self._prismatic[b_idx]
        return _twists(fk["axes"], fk["points"], fk["P"] if P is None else P, prismatic)

    def _chain_of(self, theta):
        fk = self._fk(theta)
        origins, rotations = {}, {}
        for k in range(self.n_joints + 1):
            origins[k] = fk["link_t"][..., k, :]
            rotations[k] = fk["link_R"][..., k, :, :]
        for name, (k, o0, F0) in self.link_frames.items():
            RG, tG = fk["link_R"][..., k, :, :], fk["link_t"][..., k, :]
            origins[name] = np.einsum("...ij,...j->...i", RG, o0) + tG
            rotations[name] = RG @ F0
        return BranchChain(
            q=theta + self._home_q,
            axes=fk["axes"],
            points=fk["points"],
            centre=fk["points"][..., 5, :],
            R=fk["R"],
            P=fk["P"],
            link_origins=origins,
            link_rotations=rotations,
        )

    def forward_kinematics(self, q):
        """Forward kinematics of every branch at joint readings ``q``.

        Parameters
        ----------
        q : array_like, shape (..., n_branches, 6)
            Joint readings (the home values at the home pose).

        Returns
        -------
        BranchChain
            With batch shape ``(..., n_branches)``.

        Examples
        --------
        >>> from ftjam.model import EXAMPLE_POSE, example_manipulator
        >>> m = example_manipulator()
        >>> ch = m.forward_kinematics(m.joint_angles(EXAMPLE_POSE))
        >>> np.round(ch.pose[1], 9) + 0.0
        array([0.   , 0.   , 0.   , 0.   , 0.   , 0.416])
        """
        q = check_array(q, "q")
        if q.shape[-2:] != (self.n_branches, 6):
            raise ValueError(f"q must have shape (..., {self.n_branches}, 6), got {q.shape}")
        return self._chain_of(q - self._home_q)

    def branch_forward_kinematics(self, i, q):
        """Forward kinematics of branch ``i`` (0-based) at joint readings ``q``.

        Parameters
        ----------
        i : int
        q : array_like, shape (6,) or (M, 6)

        Returns
        -------
        BranchChain
            Joint axes and points, the last joint's point, and the platform rotation ``R``,
            point ``P`` and pose implied by the chain.

        Examples
        --------
        >>> from ftjam.model import EXAMPLE_POSE, example_manipulator
        >>> m = example_manipulator()
        >>> q = m.joint_angles(EXAMPLE_POSE)
        >>> (np.round(m.branch_forward_kinematics(1, q[1]).pose, 9) + 0.0).tolist()
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.416]
        """
        i = check_index(i, self.n_branches, "branch")
        q = check_array(q, "q")
        if q.ndim == 1:
            q = check_array(q, "q", shape=(6,))
        else:
            q = check_array(q, "q", shape=(None, 6))
        full = np.broadcast_to(self._home_q, q.shape[:-1] + self._home_q.shape).copy()
        full[..., i, :] = q
        ch = self._chain_of(full - self._home_q)
        return BranchChain(
            q=q,
            axes=ch.axes[..., i, :, :],
            points=ch.points[..., i, :, :],
            centre=ch.centre[..., i, :],
            R=ch.R[..., i, :, :],
            P=ch.P[..., i, :],
            link_origins={k: v[..., i, :] for k, v in ch.link_origins.items()},
            link_rotations={k: v[..., i, :, :] for k, v in ch.link_rotations.items()},
        )

    # -- inverse kinematics ---------------------------------------------------------------

    def _solve(self, poses):
        """Joint values from home ``theta`` (M, nb, 6) and status (M, nb) of a batch (M, 6)."""
        key = poses.tobytes()
        if key in self._cache:
            self._cache.move_to_end(key)
            return self._cache[key]
        parts = [
            self._solve_block(poses[m0 : m0 + _IK_BLOCK]) for m0 in range(0, len(poses), _IK_BLOCK)
        ]
        theta = (
            np.concatenate([t for t, _ in parts]) if parts else np.zeros((0, self.n_branches, 6))
        )
        status = (
            np.concatenate([s for _, s in parts])
            if parts
            else np.zeros((0, self.n_branches), dtype=np.int8)
        )
        self._remember(poses, theta, status)
        return theta, status

    def _solve_block(self, poses):
        """:meth:`_solve` on one block of poses, uncached."""
        theta, status, J = self._continuation(poses, 1.0)
        # a branch that fails on the path may only have taken too long a step: retry it with
        # steps four times shorter (each failure is reported if the retry fails too)
        again = np.flatnonzero((status != IKStatus.OK).any(axis=1))
        if again.size:
            th2, st2, J2 = self._continuation(poses[again], 0.25)
            better = (status[again] != IKStatus.OK) & (st2 == IKStatus.OK)
            sub_t, sub_s, sub_J = theta[again], status[again], J[again]
            sub_t[better], sub_s[better], sub_J[better] = th2[better], IKStatus.OK, J2[better]
            theta[again], status[again], J[again] = sub_t, sub_s, sub_J
        ok = status == IKStatus.OK
        if ok.any():
            J = J[ok]  # at the solution before its last Newton step: the same to ~1e-11
            # |det J| = prod sigma <= sigma_min sigma_max^5, so |det J| / |J|_F^6 bounds
            # sigma_min / sigma_max from below: only the others need their singular values
            bound = np.abs(np.linalg.det(J)) / np.einsum("nij,nij->n", J, J) ** 3
            singular = np.zeros(J.shape[0], dtype=bool)
            check = np.flatnonzero(bound <= SINGULAR_RCOND)
            if check.size:
                sv = np.linalg.svd(J[check], compute_uv=False)
                singular[check] = sv[:, -1] <= SINGULAR_RCOND * sv[:, 0]
            sub = status[ok]
            sub[singular] = IKStatus.SINGULAR
            status[ok] = sub
        return theta, status

    def _remember(self, poses, theta, status):
        """Keep the solution ``(theta, status)`` of the batch ``poses`` (read-only) for reuse."""
        theta.setflags(write=False)
        status.setflags(write=False)
        self._cache[poses.tobytes()] = (theta, status)
        if len(self._cache) > _CACHE_SIZE:
            self._cache.popitem(last=False)

    def _continuation(self, poses, scale):
        """Newton's method along the path of poses from home, steps ``scale`` times the default."""
        M, nb = poses.shape[0], self.n_branches
        delta = poses - self.home_pose
        steps = np.maximum(
            np.abs(delta[:, :3]).max(axis=1) / (scale * STEP_ANGLE),
            np.linalg.norm(delta[:, 3:], axis=1) / (scale * STEP_LENGTH * self.size),
        )
        steps = np.clip(np.ceil(steps - 1e-12), 1, _MAX_STEPS / scale).astype(int)
        theta = np.zeros((M, nb, 6))
        status = np.full((M, nb), IKStatus.OK, dtype=np.int8)
        J = np.zeros((M, nb, 6, 6))  # the Jacobian at the last solution of each problem
        sign = np.broadcast_to(self._home_sign, (M, nb))
        for s in range(1, int(steps.max()) + 1):
            moving = s <= steps
            frac = np.minimum(s / steps, 1.0)
            final = s == steps
            work = moving[:, None] & (status == IKStatus.OK)
            m_idx, b_idx = np.nonzero(work)
            if m_idx.size == 0:
                continue
            rows = np.flatnonzero(work.any(axis=1))
            target = self.home_pose + frac[rows, None] * delta[rows]
            where = np.empty(M, dtype=int)
            where[rows] = np.arange(rows.size)
            R_t = platform_rotation(*target[:, :3].T)[where[m_idx]]
            p_t = target[where[m_idx], 3:]
            tol = np.where(final[m_idx], IK_RESIDUAL, _MID_RESIDUAL)
            n_it = _FINAL_ITERATIONS if final[m_idx].any() else _MID_ITERATIONS
            th, st, det_sign, Jc = self._newton(theta[m_idx, b_idx], b_idx, R_t, p_t, tol, n_it)
            st[(st == IKStatus.OK) & (det_sign != sign[m_idx, b_idx])] = IKStatus.OTHER_MODE
            theta[m_idx, b_idx] = th
            status[m_idx, b_idx] = st
            J[m_idx, b_idx] = Jc
        return theta, status, J

    def _newton(self, theta, b_idx, R_t, p_t, tol, n_it):
        """Newton's method on flat branch problems: theta (n, 6) of branches ``b_idx``."""
        theta = theta.copy()
        n = theta.shape[0]
        status = np.full(n, IKStatus.UNREACHABLE, dtype=np.int8)  # until converged
        det_sign = np.zeros(n)
        J_conv = np.zeros((n, 6, 6))
        todo = np.arange(n)
        for it in range(n_it + 1):
            if it == 0 and not theta.any():  # all at home: the home chain is known
                fk = {k: self._home_fk[k][b_idx] for k in ("axes", "points", "R", "P")}
            else:
                fk = self._fk(theta[todo], b_idx[todo], links=False)
            err = np.concatenate(
                [_rotation_error(R_t[todo], fk["R"]), p_t[todo] - fk["P"]], axis=-1
            )
            res = np.abs(err).max(axis=-1)
            J = self._jacobian_of(fk, b_idx=b_idx[todo])
            done = res < tol[todo]
            if done.any():
                status[todo[done]] = IKStatus.OK
                det_sign[todo[done]] = np.sign(np.linalg.det(J[done]))
                J_conv[todo[done]] = J[done]
            finite = np.isfinite(res)
            todo, J, err, done = todo[finite], J[finite], err[finite], done[finite]
            if todo.size == 0:
                break
            try:
                step = np.linalg.solve(J, err[..., None])[..., 0]
            except np.linalg.LinAlgError:
                step = np.einsum("nij,nj->ni", np.linalg.pinv(J), err)
            big = np.abs(step).max(axis=-1, keepdims=True)
            step = step * np.minimum(1.0, 0.5 / np.maximum(big, 1e-300))  # at most 0.5 per step
            theta[todo] += step  # a converged problem takes one more step: the error squares
            todo = todo[~done]
            if todo.size == 0:
                break
        return theta, status, det_sign, J_conv

    def _checked(self, pose):
        """Solve and raise on the first unreachable pose or singular branch."""
        poses, single = _as_poses(pose)
        theta, status = self._solve(poses)
        bad = np.argwhere(status != IKStatus.OK)
        if bad.size:
            m, i = (int(x) for x in bad[0])
            where = "" if single else f"pose {m} of the batch: "
            raise ValueError(
                f"{where}branch {i} (1-based: {i + 1}) of {self.name} is "
                f"{REASONS[status[m, i]]} at pose {np.round(poses[m], 6).tolist()}"
            )
        return poses, single, theta

    def reachable(self, pose, per_branch=False):
        """Whether every branch reaches the pose without a singularity (no exception).

        Parameters
        ----------
        pose : array_like, shape (6,) or (M, 6)
        per_branch : bool, optional
            Return the mask per branch, shape (..., n_branches).

        Returns
        -------
        numpy.ndarray of bool, shape () or (M,) (or (..., n_branches) with ``per_branch``)

        Examples
        --------
        >>> from ftjam.model import example_manipulator
        >>> m = example_manipulator()
        >>> m.reachable([[0, 0, 0, 0, 0, 0.416], [0, 0, 0, 0, 0, 2.0]])
        array([ True, False])
        """
        poses, single = _as_poses(pose)
        ok = self._solve(poses)[1] == IKStatus.OK
        if not per_branch:
            ok = ok.all(axis=-1)
        return ok[0] if single else ok

    def branch_status(self, pose):
        """Why each branch fails at a pose, as text; ``""`` where it is fine.

        Parameters
        ----------
        pose : array_like, shape (6,) or (M, 6)

        Returns
        -------
        numpy.ndarray of str (object), shape (n_branches,) or (M, n_branches)

        Examples
        --------
        >>> from ftjam.model import example_manipulator
        >>> example_manipulator().branch_status([0, 0, 0, 0, 0, 2.0])[0][:11]
        'unreachable'
        """
        poses, single = _as_poses(pose)
        status = self._solve(poses)[1]
        text = np.array([""] + [REASONS[k] for k in sorted(REASONS)], dtype=object)[status]
        return text[0] if single else text

    def inverse_kinematics(self, pose):
        """Joint readings of every branch by inverse kinematics (see the module notes).

        Parameters
        ----------
        pose : array_like, shape (6,) or (M, 6)
            ``[theta_x, theta_y, theta_z, p_x, p_y, p_z]`` (degrees, metres).

        Returns
        -------
        numpy.ndarray, shape (n_branches, 6) or (M, n_branches, 6)
            ``q[..., i, k]``: joint ``k`` of branch ``i`` (0-based).

        Raises
        ------
        ValueError
            If the pose is malformed, a branch cannot reach it, is singular there or reaches it
            only in another working mode (the message names the branch, the reason and, for a
            batch, the pose index); :meth:`reachable` returns a mask instead.

        Examples
        --------
        >>> from ftjam.model import EXAMPLE_POSE, example_manipulator
        >>> q = example_manipulator().inverse_kinematics([EXAMPLE_POSE, [0, 0, 10, 0, 0, 0.42]])
        >>> q.shape
        (2, 3, 6)
        """
        poses, single, theta = self._checked(pose)
        q = theta + self._home_q
        return q[0] if single else q

    joint_angles = inverse_kinematics

    def chains(self, pose):
        """Forward kinematics of the inverse-kinematics solution of every branch.

        Parameters
        ----------
        pose : array_like, shape (6,) or (M, 6)

        Returns
        -------
        BranchChain
            With batch shape ``(n_branches,)`` for one pose, ``(M, n_branches)`` for a batch.

        Examples
        --------
        >>> from ftjam.model import EXAMPLE_POSE, example_manipulator
        >>> ch = example_manipulator().chains(EXAMPLE_POSE)
        >>> ch.axes.shape, ch.link_rotations["forearm"].shape
        ((3, 6, 3), (3, 3, 3))
        """
        poses, single, theta = self._checked(pose)
        return self._chain_of(theta[0] if single else theta)

    def joint_axes_points(self, pose):
        """Unit joint axes and a point on each axis, world frame.

        Parameters
        ----------
        pose : array_like, shape (6,) or (M, 6)

        Returns
        -------
        axes : numpy.ndarray, shape (n_branches, 6, 3) or (M, n_branches, 6, 3)
        points : numpy.ndarray, shape (n_branches, 6, 3) or (M, n_branches, 6, 3)

        Examples
        --------
        >>> from ftjam.model import EXAMPLE_POSE, example_manipulator
        >>> axes, points = example_manipulator().joint_axes_points(EXAMPLE_POSE)
        >>> np.round(axes[0, 0], 12) + 0.0, np.round(points[0, 0], 12) + 0.0
        (array([0., 1., 0.]), array([-0.3,  0. ,  0.1]))
        """
        ch = self.chains(pose)
        return ch.axes, ch.points

    def spherical_centres(self, pose):
        """The point of each branch's last joint (the spherical centre of an S), world frame.

        Parameters
        ----------
        pose : array_like, shape (6,) or (M, 6)

        Returns
        -------
        numpy.ndarray, shape (n_branches, 3) or (M, n_branches, 3)

        Examples
        --------
        >>> from ftjam.model import EXAMPLE_POSE, example_manipulator
        >>> np.round(example_manipulator().spherical_centres(EXAMPLE_POSE)[0], 12) + 0.0
        array([-0.2  ,  0.   ,  0.417])
        """
        return self.chains(pose).centre

    def platform_points(self, pose):
        """Each branch's platform attachment point (for drawing) at a pose, world frame.

        Parameters
        ----------
        pose : array_like, shape (6,) or (M, 6)

        Returns
        -------
        numpy.ndarray, shape (n_branches, 3) or (M, n_branches, 3)
        """
        poses, single = _as_poses(pose)
        R = platform_rotation(*poses[:, :3].T)
        local = np.einsum("ji,bj->bi", self._M_R, self._platform_points0 - self._M_p)
        out = poses[:, None, 3:] + np.einsum("mij,bj->mbi", R, local)
        return out[0] if single else out

    def base_corners(self):
        """The base point of every branch (where it is drawn to meet the base), (n_branches, 3).

        Examples
        --------
        >>> from ftjam.model import example_manipulator
        >>> np.round(example_manipulator().base_corners()[0], 12) + 0.0
        array([-0.3,  0. ,  0. ])
        """
        return self.base_points.copy()

    def platform_point(self, pose):
        """The platform point P of a pose: (3,) or (M, 3).

        Parameters
        ----------
        pose : array_like, shape (6,) or (M, 6)
            Task pose(s): ``theta_x, theta_y, theta_z`` in degrees, ``p_x, p_y, p_z`` in metres.

        Examples
        --------
        >>> from ftjam.model import EXAMPLE_POSE, example_manipulator
        >>> example_manipulator().platform_point(EXAMPLE_POSE)
        array([0.   , 0.   , 0.416])
        """
        poses, single = _as_poses(pose)
        return poses[0, 3:] if single else poses[:, 3:]

    # -- Jacobians ------------------------------------------------------------------------

    def branch_jacobians(self, pose):
        r"""The 6x6 branch Jacobians ``iJ`` of eq. (1) (twists of P): (nb, 6, 6) or (M, nb, 6, 6).

        .. math::

            \mathbf{c}_k({}^{i}J) = \begin{bmatrix}\mathbf{a}_k \\ \mathbf{a}_k\times(P - A_k)
            \end{bmatrix}\;\text{(R)},\qquad
            \begin{bmatrix}\mathbf{0} \\ \mathbf{a}_k\end{bmatrix}\;\text{(P)}

        with ``P`` the pose's platform point. A single pose of an all-revolute manipulator is
        built with :func:`ftjam.jacobians.branch_jacobian`; otherwise the same formula runs in
        array operations.

        Parameters
        ----------
        pose : array_like, shape (6,) or (M, 6)

        Returns
        -------
        numpy.ndarray, shape (n_branches, 6, 6) or (M, n_branches, 6, 6)
            ``J[..., i, :, k]`` is the twist ``[omega; v_P]`` of a unit rate of joint ``k`` of
            branch ``i``.

        Raises
        ------
        ValueError
            On a malformed or unreachable pose or a singular branch.

        Examples
        --------
        >>> from ftjam.model import EXAMPLE_POSE, example_manipulator
        >>> J = example_manipulator().branch_jacobians(EXAMPLE_POSE)
        >>> np.round(J[0, :, 0], 3) + 0.0
        array([ 0.   ,  1.   ,  0.   ,  0.316,  0.   , -0.3  ])
        """
        poses, single, theta = self._checked(pose)
        fk = self._fk(theta)
        P = poses[:, None, 3:]
        if single and not self._prismatic.any():
            return np.stack(
                [
                    branch_jacobian(fk["axes"][0, i], fk["points"][0, i], poses[0, 3:])
                    for i in range(self.n_branches)
                ]
            )
        J = self._jacobian_of(fk, np.broadcast_to(P, fk["P"].shape))
        return J[0] if single else J

    def parallel_jacobian(self, pose):
        r"""The Jacobian ``J_a`` of eq. (6), active joints :attr:`active`: (6, 6) or (M, 6, 6).

        .. math::

            J_a^{-1} = \begin{bmatrix} ({}^{1}J^{-1})_{a} \\ \vdots \\ ({}^{L}J^{-1})_{a}
            \end{bmatrix}

        Parameters
        ----------
        pose : array_like, shape (6,) or (M, 6)

        Returns
        -------
        numpy.ndarray, shape (6, 6) or (M, 6, 6)
            ``xdot = J_a qdot_a`` with ``qdot_a`` ordered branch by branch, active joints in
            the order of :attr:`active`.

        Raises
        ------
        ValueError
            On an unreachable pose, a singular branch, or singular stacked rows (an actuation
            singularity; for a batch, the first such pose is named).

        Examples
        --------
        >>> from ftjam.model import EXAMPLE_POSE, example_manipulator
        >>> J_a = example_manipulator().parallel_jacobian(EXAMPLE_POSE)
        >>> round(float(np.linalg.det(J_a)), 4)
        -0.9196
        """
        Js = self.branch_jacobians(pose)
        if Js.ndim == 3:
            return _core_parallel_jacobian(list(Js), self.active)
        inv = np.linalg.inv(Js)
        rows = np.concatenate([inv[:, i, list(act), :] for i, act in enumerate(self.active)], 1)
        s = np.linalg.svd(rows, compute_uv=False)
        bad = np.flatnonzero(s[:, -1] <= TOL * np.maximum(s[:, 0], 1.0))
        if bad.size:
            raise ValueError(
                f"pose {int(bad[0])} of the batch: the stacked active rows (J_a^-1) are singular "
                "(an actuation singularity)"
            )
        return np.linalg.inv(rows)

    def active_passive(self, pose):
        """The branch Jacobians split into active and passive columns, per branch.

        Parameters
        ----------
        pose : array_like, shape (6,)

        Returns
        -------
        list of (numpy.ndarray, numpy.ndarray)
            ``(J_active (6, n_a), J_passive (6, 6 - n_a))`` of every branch.

        Examples
        --------
        >>> from ftjam.model import EXAMPLE_POSE, example_manipulator
        >>> Ja, Jp = example_manipulator().active_passive(EXAMPLE_POSE)[0]
        >>> Ja.shape, Jp.shape
        ((6, 2), (6, 4))
        """
        from .jacobians import split_active_passive

        Js = self.branch_jacobians(check_array(pose, "pose", shape=(6,)))
        return [split_active_passive(J, act) for J, act in zip(Js, self.active, strict=True)]

    def link_frame(self, pose, link, branch=0):
        """Origin and rotation of a link frame, world frame, for eq. (9).

        Link ``k`` (0: the base; ``k``: the link after joint ``k``) moves with the rigid motion
        of the first ``k`` joints; an integer link's frame is the world frame at the home pose,
        a named link's frame (``link_frames``) is its home frame carried along.

        Parameters
        ----------
        pose : array_like, shape (6,) or (M, 6)
        link : int or str
        branch : int, optional
            0-based branch index.

        Returns
        -------
        origin : numpy.ndarray, shape (3,) or (M, 3)
        rotation : numpy.ndarray, shape (3, 3) or (M, 3, 3)

        Examples
        --------
        >>> from ftjam.model import EXAMPLE_POSE, example_manipulator
        >>> origin, R = example_manipulator().link_frame(EXAMPLE_POSE, "link1")
        >>> np.round(origin, 12) + 0.0, np.round(R[:, 2], 4) + 0.0
        (array([-0.3,  0. ,  0.1]), array([-0.3589,  0.    ,  0.9334]))
        """
        if isinstance(link, str):
            self.link_index(link)
        else:
            link = self.link_index(link)
        branch = check_index(branch, self.n_branches, "branch")
        ch = self.chains(pose)
        return ch.link_origins[link][..., branch, :], ch.link_rotations[link][..., branch, :, :]
