r"""The model: :class:`ParallelManipulator`, a parallel manipulator read from its description.

The class reads a :class:`~ftjam.description.ManipulatorDescription` into the home screws of
its branches and answers, on one pose or a batch: the forward kinematics (products of
exponentials, ``_forward``), the inverse kinematics (Newton's method by continuation, ``_ik``),
the branch and parallel Jacobians of eqs. (1) and (6) and the link frames of eq. (9)
(``_jacobians``), and the points that the figures draw. Its backup locations are assembled by
:func:`ftjam.backups.locations_from_description`.
"""

from __future__ import annotations

import warnings
from collections import OrderedDict

import numpy as np

from ..backups import locations_from_description
from ..checks import check_array, check_index
from ..description import ManipulatorDescription
from ..jacobians import split_active_passive
from . import _ik, _jacobians
from ._forward import BranchChain, _as_poses, _chain, _poe, _twists, platform_rotation
from ._ik import REASONS, IKStatus, sample_reachable

__all__ = ["ParallelManipulator"]


def _deprecated(old, new):
    """Warn that ``ParallelManipulator.old`` is deprecated in favour of ``new``."""
    warnings.warn(
        f"ParallelManipulator.{old} is deprecated; use {new}", DeprecationWarning, stacklevel=3
    )


def _renamed(old, new, why):
    """The method ``old`` of a pose, deprecated: it warns and returns ``new(pose)``."""

    def method(self, pose):
        _deprecated(old, new)
        return getattr(self, new)(pose)

    method.__name__ = old
    method.__qualname__ = f"ParallelManipulator.{old}"
    method.__doc__ = (
        f"Deprecated name of :meth:`{new}` ({why}).\n\n"
        f"Warns with a :class:`DeprecationWarning` and returns ``{new}(pose)``.\n\n"
        "Parameters\n----------\npose : array_like, shape (6,) or (M, 6)\n"
    )
    return method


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
    base_points : numpy.ndarray, shape (n_branches, 3)
        Where each branch meets the base (the description's ``base_point``), world frame.
    size : float
        The largest extent of the joints (the side of their bounding box), the scale of the
        continuation steps of the inverse kinematics.
    length_scale : float
        The length ``L`` that makes every singularity test, condition number and Newton's stop
        independent of the unit of length: the platform's radius,
        ``ftjam.regions.characteristic_length(model)`` (``"platform"``), or :attr:`size` for a
        platform whose points are all at P (:attr:`ManipulatorDescription.length_scale
        <ftjam.description.ManipulatorDescription.length_scale>`). A twist ``[omega; v]`` is
        compared as ``[omega; v / L]``, a prismatic joint value or rate in units of ``L``
        (:func:`ftjam.screws.unit_free_jacobian`).

    Examples
    --------
    >>> import ftjam
    >>> m = ftjam.builtin_manipulator("gough-stewart")
    >>> m.n_branches, m.active[0], m.joint_types[0]
    (6, (2,), ('R', 'R', 'P', 'R', 'R', 'R'))
    >>> q = m.inverse_kinematics(m.home_pose + [5, -3, 2, 0.01, 0.02, -0.03])
    >>> q.shape
    (6, 6)
    >>> round(m.length_scale, 6)  # the platform's radius, metres
    0.3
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
        # which actuated joints (branch by branch, the order of J_a) are prismatic
        self._active_prismatic = np.concatenate(
            [self._prismatic[i, list(a)] for i, a in enumerate(self.active)]
        )
        self._home_q = np.array([b.home_joint_values for b in br])
        self._M_R = platform_rotation(*self.home_pose[:3])
        self._M_p = self.home_pose[3:].copy()
        self.base_points = np.array([b.base_point for b in br])
        self._platform_points0 = np.array([b.platform_point for b in br])
        self.size = description.size
        self.length_scale = description.length_scale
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
            self._backups = locations_from_description(self.description)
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

    def __getstate__(self):
        """The model without its cache of solutions (what a worker process receives)."""
        state = self.__dict__.copy()
        state["_cache"] = OrderedDict()
        return state

    def link_index(self, link):
        """The link index of a link name or index (0: the base, ``k``: the link between the
        one-DOF joints ``k - 1`` and ``k``, 6: the platform).

        Parameters
        ----------
        link : int or str
            A link index (0 to 6) or the name of a link frame (``link_frames``).

        Returns
        -------
        int

        Raises
        ------
        ValueError
            For a link the model does not have; the message says how links are counted and
            lists the named ones.

        Examples
        --------
        >>> from ftjam.model import example_manipulator
        >>> m = example_manipulator()
        >>> m.link_index("forearm"), m.link_index(2)
        (3, 2)
        """
        n = self.n_joints
        links = (
            f"link 0 is the base, k the link between the one-DOF joints k - 1 and k, {n} the "
            f"platform; the named links are {tuple(self.link_frames)}"
        )
        if isinstance(link, str):
            if link not in self.link_frames:
                raise ValueError(
                    f"link must be an index 0..{n} or one of {tuple(self.link_frames)}, got "
                    f"{link!r} ({links})"
                )
            return self.link_frames[link][0]
        try:
            return check_index(link, n + 1, "link", of="links")
        except ValueError as exc:
            raise ValueError(f"{exc} ({links})") from None

    # -- forward kinematics ---------------------------------------------------------------

    def _fk(self, theta, b_idx=None, links=True):
        """PoE of joint values ``theta`` from home: a :class:`ChainKinematics`.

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
        return out.reshape(batch)

    def _jacobian_of(self, fk, P=None, b_idx=None):
        """Twist columns ``[a; a x (P - A)]`` (R) and ``[0; a]`` (P): (..., nb, 6, 6)."""
        prismatic = self._prismatic if b_idx is None else self._prismatic[b_idx]
        return _twists(fk.axes, fk.points, fk.P if P is None else P, prismatic)

    def _chain_of(self, theta):
        """The :class:`BranchChain` of joint values ``theta`` from home, (..., nb, 6)."""
        return _chain(self._fk(theta), theta + self._home_q, self.link_frames)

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
        >>> ch = m.forward_kinematics(m.inverse_kinematics(EXAMPLE_POSE))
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
        >>> q = m.inverse_kinematics(EXAMPLE_POSE)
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

    # -- inverse kinematics (ftjam.kinematics._ik) ----------------------------------------

    def _solve(self, poses):
        """Joint values from home ``theta`` (M, nb, 6) and status (M, nb) of a batch (M, 6)."""
        return _ik.solve(self, poses)

    def _remember(self, poses, theta, status):
        """Keep the solution ``(theta, status)`` of the batch ``poses`` (read-only) for reuse."""
        _ik.remember(self, poses, theta, status)

    def _checked(self, pose):
        """Solve and raise on the first unreachable pose or singular branch."""
        return _ik.checked(self, pose)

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

    joint_angles = _renamed(
        "joint_angles", "inverse_kinematics", "it returns metres for a prismatic joint"
    )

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
        """Deprecated: a copy of the attribute ``base_points``, shape (n_branches, 3).

        Warns with a :class:`DeprecationWarning`.
        """
        _deprecated("base_corners()", "base_points")
        return self.base_points.copy()

    def platform_origin(self, pose):
        """The platform point P of a pose, the origin of the platform frame: (3,) or (M, 3).

        Not one of :meth:`platform_points`, where the branches meet the platform.

        Parameters
        ----------
        pose : array_like, shape (6,) or (M, 6)
            Task pose(s): ``theta_x, theta_y, theta_z`` in degrees, ``p_x, p_y, p_z`` in metres.

        Returns
        -------
        numpy.ndarray, shape (3,) or (M, 3)

        Examples
        --------
        >>> from ftjam.model import EXAMPLE_POSE, example_manipulator
        >>> example_manipulator().platform_origin(EXAMPLE_POSE)
        array([0.   , 0.   , 0.416])
        """
        poses, single = _as_poses(pose)
        return poses[0, 3:] if single else poses[:, 3:]

    platform_point = _renamed(
        "platform_point", "platform_origin", "beside platform_points, it misled"
    )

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
        return _jacobians.branch_jacobians(self, *self._checked(pose))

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

        Notes
        -----
        The actuation singularity is decided on the unit-free matrices
        (:func:`ftjam.screws.unit_free_jacobian`, ``L`` = :attr:`length_scale`): ``J_a`` is
        built from the branch Jacobians ``J~ = D_t J D_q``, which gives ``J~_a = D_t J_a D_a``
        (``D_a`` the ``D_q`` of the active joints), its stacked rows are tested, and

        .. math::

            J_a = D_t^{-1}\,\tilde J_a\,D_a^{-1},

        so the same manipulator in millimetres has the same actuation singularities.

        Examples
        --------
        >>> from ftjam.model import EXAMPLE_POSE, example_manipulator
        >>> J_a = example_manipulator().parallel_jacobian(EXAMPLE_POSE)
        >>> round(float(np.linalg.det(J_a)), 4)
        -0.9196
        """
        return _jacobians.parallel_jacobian(self, self.branch_jacobians(pose))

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
        k = self.link_index(link)
        branch = check_index(branch, self.n_branches, "branch")
        return _jacobians.link_frame(self, k, link, branch, *self._checked(pose)[1:])
