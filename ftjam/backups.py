r"""Backup locations: a point and an axis frame fixed on one link of a branch.

A :class:`BackupLocation` is generic data: it names a link (an index, 0 the base, or a link
frame name of the model) and a point on it (one for every branch, or one per branch as a
description gives them), and evaluates, for any model that provides ``link_frame``,
``link_index``, ``platform_origin`` and ``home_pose`` (a
:class:`~ftjam.kinematics.ParallelManipulator`), batched over poses:

* the backup's point ``A_r`` in the world (:meth:`BackupLocation.position`);
* ``p_r = P - A_r`` of eqs. (5), (8) (:meth:`BackupLocation.p_r`);
* the rotation ``R_r`` of eq. (9) from the design pose (:meth:`BackupLocation.R_r`).

It depends on no model module: the model builds its description's locations from here, and
the paper's example (:mod:`ftjam.model`) defines its own (:data:`ftjam.model.LOCATION_A`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .checks import check_array, check_rotation
from .screws import point_in_frame

__all__ = ["BackupLocation", "locations_from_description"]


@dataclass(frozen=True)
class BackupLocation:
    r"""A candidate place for the backup joint: a point and an axis frame fixed on one link.

    Parameters
    ----------
    name : str
    link : int or str
        The link carrying the backup: an index (0: the base; ``k``: the link after joint ``k``,
        whose frame is the world frame at the home pose) or a name of the model's
        ``link_frames`` (the example's ``"base"``, ``"link1"``, ``"forearm"``, module notes).
    point : array_like, shape (3,)
        The backup's point ``A_r`` in the link's frame, metres (the same on every branch).
    axis_frame : array_like, shape (3, 3), optional
        Orientation of the backup's own frame relative to the link frame (identity if omitted):
        the frame in which :meth:`axis_in_frame` reports an axis. It cancels in ``R_r``.
    branch_points : sequence of (array_like, shape (3,) or None), optional
        A point per branch instead of ``point`` (a description's backups: the world points at
        the home pose); ``None`` where a branch has no such location.
    type : {"R", "P"}, optional
        The backup joint's type: ``"R"``, revolute (the paper's, column ``[a; a x p_r]``), or
        ``"P"``, prismatic (column ``[0; u]``: its ratio ``|F . u| / d`` does not depend on the
        point, only on the link's rotation ``R_r``; see :func:`ftjam.failure.batched_backup_rows`).

    Examples
    --------
    >>> from ftjam.model import EXAMPLE_POSE, LOCATION_A, example_manipulator
    >>> m = example_manipulator()
    >>> LOCATION_A.p_r(m, EXAMPLE_POSE)
    array([0.3  , 0.   , 0.416])
    >>> LOCATION_A.R_r(m, EXAMPLE_POSE).tolist() == np.eye(3).tolist()
    True
    """

    name: str
    link: object
    point: tuple = (0.0, 0.0, 0.0)
    axis_frame: tuple = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    branch_points: tuple = None
    type: str = "R"

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"name must be a non-empty string, got {self.name!r}")
        if self.type not in ("R", "P"):
            raise ValueError(f"type must be a backup joint type 'R' or 'P', got {self.type!r}")
        link = self.link
        if isinstance(link, str):
            if not link:
                raise ValueError("link must be a link index or a non-empty link name, got ''")
        elif isinstance(link, bool) or not isinstance(link, (int, np.integer)) or link < 0:
            raise ValueError(f"link must be a link index >= 0 or a link name, got {link!r}")
        else:
            object.__setattr__(self, "link", int(link))
        point = check_array(self.point, "point", shape=(3,))
        frame = check_rotation(self.axis_frame, "axis_frame")
        object.__setattr__(self, "point", tuple(float(x) for x in point))
        object.__setattr__(self, "axis_frame", tuple(tuple(float(x) for x in r) for r in frame))
        if self.branch_points is not None:
            points = tuple(
                None if p is None else tuple(float(x) for x in check_array(p, "branch_points",
                                                                           shape=(3,)))
                for p in self.branch_points
            )  # fmt: skip
            object.__setattr__(self, "branch_points", points)

    def local_point(self, branch=0):
        """The backup's point in its link's frame on ``branch``, shape (3,).

        Parameters
        ----------
        branch : int, optional
            0-based branch.

        Raises
        ------
        ValueError
            If the location has no point on that branch.
        """
        if self.branch_points is None:
            return np.array(self.point)
        if not 0 <= branch < len(self.branch_points) or self.branch_points[branch] is None:
            raise ValueError(f"backup location {self.name!r} has no point on branch {branch}")
        return np.array(self.branch_points[branch])

    def on_base(self, model):
        """Whether the location is on the base (link 0) of ``model``.

        Parameters
        ----------
        model : ParallelManipulator
            The manipulator whose link carries the backup.

        Returns
        -------
        bool
        """
        return model.link_index(self.link) == 0

    def position(self, model, pose, branch=0):
        """World position of the backup's point ``A_r``: (3,) or (M, 3).

        Parameters
        ----------
        model : ParallelManipulator
            The manipulator whose links carry the backup.
        pose : array_like, shape (6,) or (M, 6)
            Task pose(s): ``theta_x, theta_y, theta_z`` in degrees, ``p_x, p_y, p_z`` in metres.
        branch : int, optional
            0-based branch whose link carries the backup (the paper's branch 1 is 0).

        Examples
        --------
        >>> from ftjam.model import EXAMPLE_POSE, LOCATION_A, example_manipulator
        >>> LOCATION_A.position(example_manipulator(), EXAMPLE_POSE, branch=0)
        array([-0.3,  0. ,  0. ])
        """
        origin, R = model.link_frame(pose, self.link, branch)
        return self._point(origin, R, branch)

    def p_r(self, model, pose, branch=0):
        """``p_r = P - A_r`` of eqs. (5), (8): the platform point relative to the backup.

        Parameters
        ----------
        model : ParallelManipulator
        pose : array_like, shape (6,) or (M, 6)
        branch : int, optional

        Returns
        -------
        numpy.ndarray, shape (3,) or (M, 3)

        Examples
        --------
        >>> from ftjam.model import EXAMPLE_POSE, LOCATION_A, example_manipulator
        >>> LOCATION_A.p_r(example_manipulator(), [EXAMPLE_POSE] * 2).shape
        (2, 3)
        """
        return model.platform_origin(pose) - self.position(model, pose, branch)

    def rotation(self, model, pose, branch=0):
        """World orientation of the backup's frame: link rotation times ``axis_frame``.

        Parameters
        ----------
        model : ParallelManipulator
            The manipulator whose links carry the backup.
        pose : array_like, shape (6,) or (M, 6)
            Task pose(s): ``theta_x, theta_y, theta_z`` in degrees, ``p_x, p_y, p_z`` in metres.
        branch : int, optional
            0-based branch whose link carries the backup (the paper's branch 1 is 0).

        Examples
        --------
        >>> from ftjam.model import EXAMPLE_POSE, LOCATION_A, example_manipulator
        >>> LOCATION_A.rotation(example_manipulator(), EXAMPLE_POSE).tolist() == np.eye(3).tolist()
        True
        """
        _, R = model.link_frame(pose, self.link, branch)
        return self._axes(R)

    def R_r(self, model, pose, design_pose=None, branch=0):
        r"""The rotation of eq. (9) from the design pose ``c_0`` to ``pose``: (3, 3) or (M, 3, 3).

        .. math::

            {}^{i}(R_r)_{c_0,c} = {}^{i}(R_r)_{c}\;{}^{i}(R_r)_{c_0}^{T}

        Parameters
        ----------
        model : ParallelManipulator
        pose : array_like, shape (6,) or (M, 6)
            The pose ``c``.
        design_pose : array_like, shape (6,), optional
            The design pose ``c_0`` at which the backup's axis is given (the model's home pose,
            for the example the example pose, if omitted).
        branch : int, optional

        Returns
        -------
        numpy.ndarray, shape (3, 3) or (M, 3, 3)
            The identity exactly for a backup on the base.

        Examples
        --------
        >>> from ftjam.model import example_manipulator
        >>> loc = BackupLocation("mid", "link1", (0.0, 0.0, 0.2))
        >>> R = loc.R_r(example_manipulator(), [0, 0, 0, 0, 0, 0.43])
        >>> bool(np.allclose(R @ R.T, np.eye(3))), bool(np.allclose(R, np.eye(3)))
        (True, False)
        """
        R_c = self.rotation(model, pose, branch)
        R_c0 = self._design_rotation(model, design_pose, branch)
        if self.on_base(model):
            # the base does not move: R_c = R_c0 and the product is the identity exactly
            return np.broadcast_to(np.eye(3), R_c.shape).copy()
        return R_c @ R_c0.T

    def p_r_and_R_r(self, model, poses, design_pose=None, branch=0):
        """:meth:`p_r` and :meth:`R_r` at a batch of poses, from one evaluation of the link frame.

        The same numbers as the two methods (the same operations), with the frame of the
        location's link computed once per pose instead of twice: what the study uses.

        Parameters
        ----------
        model : ParallelManipulator
        poses : array_like, shape (M, 6)
        design_pose : array_like, shape (6,), optional
            The design pose ``c_0`` of eq. (9) (the model's home pose if omitted).
        branch : int, optional

        Returns
        -------
        p_r : numpy.ndarray, shape (M, 3)
        R_r : numpy.ndarray, shape (M, 3, 3) or None
            None for a backup on the base, where ``R_r`` is the identity.

        Examples
        --------
        >>> from ftjam.model import EXAMPLE_POSE, example_manipulator
        >>> m, loc = example_manipulator(), BackupLocation("mid", "link1", (0.0, 0.0, 0.2))
        >>> p, R = loc.p_r_and_R_r(m, [EXAMPLE_POSE] * 2)
        >>> bool(np.array_equal(p, loc.p_r(m, [EXAMPLE_POSE] * 2)))
        True
        >>> bool(np.array_equal(R, loc.R_r(m, [EXAMPLE_POSE] * 2)))
        True
        """
        poses = np.asarray(poses, dtype=float)
        if self.on_base(model):
            # the base does not move: the backup's point is the same at every pose (one pose
            # of forward kinematics instead of all of them)
            return model.platform_origin(poses) - self.position(model, poses[:1], branch), None
        origin, R_link = model.link_frame(poses, self.link, branch)
        p = model.platform_origin(poses) - self._point(origin, R_link, branch)
        return p, self._axes(R_link) @ self._design_rotation(model, design_pose, branch).T

    # the formulas that position, rotation, R_r and p_r_and_R_r share

    def _point(self, origin, R_link, branch):
        """``A_r`` from the frame ``(R_link, origin)`` of the location's link."""
        return point_in_frame(R_link, origin, self.local_point(branch))

    def _axes(self, R_link):
        """The backup's frame from the rotation of its link: ``R_link axis_frame``."""
        return R_link @ np.array(self.axis_frame)

    def _design_rotation(self, model, design_pose, branch):
        """The backup's frame at the design pose ``c_0`` of eq. (9) (home if None), (3, 3)."""
        design_pose = model.home_pose if design_pose is None else design_pose
        R_c0 = self.rotation(model, design_pose, branch)
        if np.ndim(R_c0) != 2:
            raise ValueError("design_pose must be one pose, shape (6,)")
        return R_c0

    def axis_in_frame(self, model, axis, design_pose=None, branch=0):
        """A world axis at the design pose expressed in the backup's own frame, shape (3,).

        Parameters
        ----------
        model : ParallelManipulator
            The manipulator whose link carries the backup.
        axis : array_like, shape (3,)
            A direction in the world frame at the design pose.
        design_pose : array_like, shape (6,), optional
            The pose ``c_0`` at which the axis is designed (eq. 9); the example pose by default.
        branch : int, optional
            0-based branch whose link carries the backup.

        Examples
        --------
        >>> from ftjam.model import LOCATION_A, example_manipulator
        >>> LOCATION_A.axis_in_frame(example_manipulator(), [0.0, -1.0, 0.0])
        array([ 0., -1.,  0.])
        """
        a = check_array(axis, "axis", shape=(3,))
        design_pose = model.home_pose if design_pose is None else design_pose
        return self.rotation(model, design_pose, branch).T @ a


def locations_from_description(description):
    """The candidate backup locations of a description, one per name, tuple of BackupLocation.

    A name's location gathers the point of every branch that lists it (``None`` for a branch
    that does not), in the order the names first appear branch by branch; it must lie on the
    same link and have the same type in every branch that lists it.

    Parameters
    ----------
    description : ManipulatorDescription
        The description whose branches list their backup locations
        (:class:`~ftjam.description.BackupSpec`).

    Returns
    -------
    tuple of BackupLocation

    Raises
    ------
    ValueError
        If a name is on different links or has different types in different branches.

    Examples
    --------
    >>> from ftjam.model import example_manipulator
    >>> locs = locations_from_description(example_manipulator().description)
    >>> [loc.name for loc in locs][:3]
    ['A', 'base_mid', 'link1_mid']
    """
    names = []
    for b in description.branches:
        names += [s.name for s in b.backups if s.name not in names]
    locs = []
    for name in names:
        specs = [next((s for s in b.backups if s.name == name), None) for b in description.branches]
        links = {s.link for s in specs if s is not None}
        if len(links) != 1:
            raise ValueError(
                f"backup location {name!r} is on different links in different branches"
            )
        types = {s.type for s in specs if s is not None}
        if len(types) != 1:
            raise ValueError(f"backup location {name!r} has different types in different branches")
        points = tuple(None if s is None else s.point for s in specs)
        locs.append(BackupLocation(name, links.pop(), branch_points=points, type=types.pop()))
    return tuple(locs)
