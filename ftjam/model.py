r"""The example manipulator of Section 4: three R-R-R-S branches carrying a triangular platform.

The example is a manipulator description like any other (``ftjam/manipulators/paper-3rrrs.toml``,
loaded by :func:`example_manipulator` into a :class:`~ftjam.kinematics.ParallelManipulator`).
This module holds what is particular to it: its dimensions (:class:`Geometry`), the chain that
builds its description from them (so that the fit of the reconstruction can vary them), its
candidate backup locations and the pose of Section 4.

**Geometry (the reading of the missing Figure 2; see the book's chapter on its reconstruction).**

* The base corners lie on a circle of radius ``b`` about O, the platform corners on a circle of
  radius ``e`` about P; both triangles have the same orientation at zero rotation. Branch 1
  (index 0) lies in the plane ``y = 0`` on the side ``x < 0``; branches 2 and 3 are branch 1
  turned by 120 and 240 degrees about ``z`` (angles :data:`BRANCH_ANGLES_DEG`).
* Each branch is described in its own *branch frame*: the world frame turned by its branch angle
  ``psi`` about ``z``. In that frame the base corner is ``(-b, 0, 0)``.
* Joint 1: axis ``y`` through ``J1 = (-b, 0, L0)``, ``L0`` above the base corner.
* Joint 2: axis parallel to joint 1 through ``J2 = J1 + L1 Ry(q1) z``.
* Joint 3: axis ``Ry(q1 + q2) x`` through ``J2``: perpendicular to joint 2, meeting it at ``J2``.
* The forearm runs from ``J2`` to the spherical centre ``S = J2 + forearm * Rf z`` with the
  forearm rotation ``Rf = Ry(q1 + q2) Rx(q3)``, so it is perpendicular to joint 3.
* Joints 4-6 form a spherical group centred at ``S``, which sits ``centre_offset`` above the
  platform corner (along the platform normal): axes ``Rf z`` (joint 4, along the forearm),
  ``Rf Rz(q4) y`` (joint 5) and ``Rf Rz(q4) Ry(q5) z`` (joint 6, the platform normal).
* The chain ends at the platform: ``R = Rz(psi) Rf Rz(q4) Ry(q5) Rz(q6)`` and
  ``P = S - R Rz(psi) (-e, 0, centre_offset)``.

Here joint angles ``q`` are in **radians** (0-based: ``q[0]`` is the paper's joint 1) and
``q = 0`` is the straight, vertical arm (a singular configuration). The description's home pose
is the example pose :data:`EXAMPLE_POSE`, its home configuration the one the paper's numbers
need: the elbow ``0 < q2 < pi`` ("outward": joint 2 farther from the central axis than joint 1),
``|q3| < 90`` degrees and ``0 < q5 < pi``, found once in closed form (:func:`example_description`)
and given as the branches' ``home_joint_values``, so that
:meth:`~ftjam.kinematics.ParallelManipulator.inverse_kinematics` reports these
readings. Newton's method (:mod:`ftjam.kinematics`) then stays on that working mode.

**Pose convention.** A pose is ``[theta_x, theta_y, theta_z, p_x, p_y, p_z]``: angles in
**degrees**, the platform point P in metres, ``R = Rz(theta_z) Ry(theta_y) Rx(theta_x)``
(:func:`~ftjam.kinematics.platform_rotation`). Every function of the package uses this order.

**Backup locations.**

A :class:`~ftjam.backups.BackupLocation` is a point and an axis frame fixed on a link of a
branch, given in that link's frame. The example names three links (:data:`LINKS`), with frames:

* ``base`` (link 0): origin at the branch's base corner, axes of the branch frame;
* ``link1`` (link 1, the upper arm): origin ``J1``, rotation ``Rz(psi) Ry(q1)``;
* ``forearm`` (link 3): origin ``J2``, rotation ``Rz(psi) Rf``.

It gives ``p_r = P - A_r`` and the rotation ``R_r`` of eq. (9) relative to the design pose.
:data:`LOCATION_A` is the paper's location A, the base corner.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .backups import BackupLocation  # re-exported: ftjam.model.BackupLocation keeps working
from .checks import TOL, check_array
from .description import description_from_dict, read_description
from .kinematics import (  # BranchChain and pose_from_platform: re-exported for old imports
    BranchChain,  # noqa: F401
    ParallelManipulator,
    platform_rotation,
    pose_from_platform,  # noqa: F401
)

__all__ = [
    "EXAMPLE_POSE",
    "EXAMPLE_WORKSPACE_TEXT",
    "ACTIVE",
    "BRANCH_ANGLES_DEG",
    "LINKS",
    "ELBOWS",
    "Geometry",
    "BackupLocation",
    "LOCATION_A",
    "example_description",
    "example_manipulator",
    "default_backup_locations",
]

#: The pose of Section 4: ``[theta_x, theta_y, theta_z, p_x, p_y, p_z]`` (degrees, metres).
EXAMPLE_POSE = (0.0, 0.0, 0.0, 0.0, 0.0, 0.416)

#: Active joints of each branch, 0-based: the paper's joints 1 and 3 ("the first and the third
#: joints are active", Section 4).
ACTIVE = ((0, 2), (0, 2), (0, 2))

#: Angle of each branch about ``z``, in degrees ("three identical branches", Section 4).
BRANCH_ANGLES_DEG = (0.0, 120.0, 240.0)

#: Named links of the example that can carry a backup joint, and their link indices.
LINKS = ("base", "link1", "forearm")
_LINK_INDEX = {"base": 0, "link1": 1, "forearm": 3}

#: Elbow choices of the closed-form inverse kinematics that finds the home configuration.
ELBOWS = ("outward", "inward")

#: The example's workspace, offsets from the example pose (:data:`EXAMPLE_WORKSPACE_TEXT`
#: says in words what is sampled; the study's default workspace).
EXAMPLE_WORKSPACE = (
    (-15.0, -15.0, -15.0, -0.1, -0.1, -0.086),
    (15.0, 15.0, 15.0, 0.1, 0.1, 0.084),
)


def _workspace_text(pose, box):
    """What a box of poses around ``pose`` (offsets ``box``, low and high) samples, in words."""
    lo = np.add(pose, box[0]).round(6) + 0.0
    hi = np.add(pose, box[1]).round(6) + 0.0
    angle, xy = hi[0], hi[3]
    if not (np.all(hi[:3] == angle) and np.all(lo[:3] == -angle) and np.all(hi[3:5] == xy)
            and np.all(lo[3:5] == -xy)):  # fmt: skip
        raise ValueError(f"box: not symmetric in the angles and in p_x, p_y, got {box!r}")
    return (
        f"each of theta_x, theta_y, theta_z from -{angle:g} to {angle:g} degrees, the platform "
        f"point in the square |p_x| <= {xy:g} m, |p_y| <= {xy:g} m about the central axis "
        f"(not a disc: its corners are {np.hypot(xy, xy):.3g} m from the axis), and p_z from "
        f"{lo[5]:g} m to {hi[5]:g} m above the base"
    )


#: What ``EXAMPLE_WORKSPACE`` (and the study's default workspace,
#: :data:`ftjam.study.DEFAULT_WORKSPACE`) samples, in words: the one description of the box,
#: computed from its numbers (the description's ``workspace.description`` is this text).
EXAMPLE_WORKSPACE_TEXT = _workspace_text(EXAMPLE_POSE, EXAMPLE_WORKSPACE)


def _rot(axis, angle):
    """Rotations about a frame axis (0, 1, 2) by ``angle`` radians, broadcast: (..., 3, 3)."""
    angle = np.asarray(angle, dtype=float)
    c, s = np.cos(angle), np.sin(angle)
    one, zero = np.ones_like(c), np.zeros_like(c)
    if axis == 0:
        rows = [[one, zero, zero], [zero, c, -s], [zero, s, c]]
    elif axis == 1:
        rows = [[c, zero, s], [zero, one, zero], [-s, zero, c]]
    else:
        rows = [[c, -s, zero], [s, c, zero], [zero, zero, one]]
    return np.stack([np.stack(r, axis=-1) for r in rows], axis=-2)


# ------------------------------------------------------------------------------------------
# Geometry
# ------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Geometry:
    """Dimensions of the example manipulator, in metres (see the module notes for the layout).

    Parameters
    ----------
    b : float
        Radius of the base corners about O (Section 4: ``b = 0.3``).
    e : float
        Radius of the platform corners about P (Section 4: ``e = 0.2``).
    L0 : float
        Height of joint 1's axis above the base corner (Section 4: ``L0 = 0.1``).
    L1 : float
        Upper arm: distance between the parallel axes of joints 1 and 2 (Section 4: ``L1 = 0.4``).
    forearm : float
        Distance from joint 2/3 to the spherical centre (the reading: ``0.25``, perhaps
        ``L2 + L5`` of Figure 2).
    centre_offset : float
        Height of the spherical centre above the platform corner, along the platform normal
        (the reading: about 1 mm, from the moment parts of the printed null vectors).
    elbow : {"outward", "inward"}
        Elbow choice of the inverse kinematics (the reading: ``"outward"``).

    Examples
    --------
    >>> g = Geometry()
    >>> g.b, g.forearm, g.elbow
    (0.3, 0.25, 'outward')
    >>> Geometry(L1=-0.4)
    Traceback (most recent call last):
    ...
    ValueError: L1 must be a positive length, got -0.4
    """

    b: float = 0.3
    e: float = 0.2
    L0: float = 0.1
    L1: float = 0.4
    forearm: float = 0.25
    centre_offset: float = 0.001
    elbow: str = "outward"

    #: The length fields, in the order the fit and sensitivity tables use.
    LENGTHS = ("b", "e", "L0", "L1", "forearm", "centre_offset")

    def __post_init__(self):
        for name in self.LENGTHS:
            value = getattr(self, name)
            try:
                value = float(value)
            except (TypeError, ValueError) as exc:
                raise ValueError(f"{name} must be a number, got {value!r}") from exc
            if not np.isfinite(value):
                raise ValueError(f"{name} must be finite, got {value!r}")
            if name in ("b", "e", "L1", "forearm") and value <= 0:
                raise ValueError(f"{name} must be a positive length, got {value!r}")
            object.__setattr__(self, name, value)
        if self.elbow not in ELBOWS:
            raise ValueError(f"elbow must be one of {ELBOWS}, got {self.elbow!r}")

    def replace(self, **changes):
        """A copy with some fields changed (validated again).

        Examples
        --------
        >>> Geometry().replace(forearm=0.26).forearm
        0.26
        """
        return replace(self, **changes)


# ------------------------------------------------------------------------------------------
# The chain, written once over any ring (floats here, SymPy in ftjam.symbolic)
# ------------------------------------------------------------------------------------------


class _ListAlgebra:
    """3x3 and 3x1 matrices as nested lists over any commutative ring (floats, SymPy, polys)."""

    def __init__(self, one, zero):
        self.one, self.zero = one, zero

    def mul(self, A, B):
        return [
            [sum((A[i][m] * B[m][j] for m in range(len(B))), self.zero) for j in range(len(B[0]))]
            for i in range(len(A))
        ]

    def add(self, A, B, sign=1):
        return [
            [x + sign * y for x, y in zip(ra, rb, strict=True)] for ra, rb in zip(A, B, strict=True)
        ]

    def scale(self, k, A):
        return [[k * x for x in r] for r in A]

    def col(self, *xs):
        return [[x] for x in xs]

    def rot(self, axis, c, s):
        o, z = self.one, self.zero
        if axis == 0:
            return [[o, z, z], [z, c, -s], [z, s, c]]
        if axis == 1:
            return [[c, z, s], [z, o, z], [-s, z, c]]
        return [[c, -s, z], [s, c, z], [z, z, o]]


def _chain_lists(alg, cs, b, e, L0, L1, forearm, h):
    """The example's branch chain (module notes) over a ring; ``cs[k] = (cos, sin)`` of
    ``q_1 .. q_6`` (``k = 0..5``) and of ``psi`` (``k = 6``)."""
    Rx = lambda k: alg.rot(0, *cs[k])  # noqa: E731
    Ry = lambda k: alg.rot(1, *cs[k])  # noqa: E731
    Rz = lambda k: alg.rot(2, *cs[k])  # noqa: E731
    o, z = alg.one, alg.zero
    ex, ey, ez = alg.col(o, z, z), alg.col(z, o, z), alg.col(z, z, o)
    Rb = Rz(6)
    R1 = Ry(0)
    R12 = alg.mul(Ry(0), Ry(1))  # Ry(q1 + q2)
    Rf = alg.mul(R12, Rx(2))
    Rw4 = alg.mul(Rf, Rz(3))
    Rw5 = alg.mul(Rw4, Ry(4))
    R_loc = alg.mul(Rw5, Rz(5))
    J1 = alg.col(-b, z, L0)
    J2 = alg.add(J1, alg.scale(L1, alg.mul(R1, ez)))
    S = alg.add(J2, alg.scale(forearm, alg.mul(Rf, ez)))
    axes = [alg.mul(Rb, v) for v in (ey, ey, alg.mul(R12, ex), alg.mul(Rf, ez))]
    axes += [alg.mul(Rb, alg.mul(Rw4, ey)), alg.mul(Rb, alg.mul(Rw5, ez))]
    points = [alg.mul(Rb, v) for v in (J1, J2, J2, S, S, S)]
    R = alg.mul(Rb, R_loc)
    S_w = alg.mul(Rb, S)
    corner = alg.mul(Rb, alg.col(-e, z, h))  # platform corner in the platform frame
    P = alg.add(S_w, alg.mul(R, corner), sign=-1)
    return {
        "axes": axes,
        "points": points,
        "centre": S_w,
        "R": R,
        "P": P,
        "base_corner": alg.mul(Rb, alg.col(-b, z, z)),
        "link_origins": {
            "base": alg.mul(Rb, alg.col(-b, z, z)),
            "link1": points[0],
            "forearm": points[1],
        },  # fmt: skip
        "link_rotations": {"base": Rb, "link1": alg.mul(Rb, R1), "forearm": alg.mul(Rb, Rf)},
    }


def _closed_form_joint_angles(geometry, poses):
    """The closed-form inverse kinematics of the example (module notes), the home seed.

    Returns joint angles (M, 3, 6) and a status (M, 3): 0 fine, 1-2 unreachable, 3-5 singular.
    """
    g = geometry
    psi = np.radians(np.array(BRANCH_ANGLES_DEG))
    R = platform_rotation(poses[:, 0], poses[:, 1], poses[:, 2])
    s_pl = _rot(2, psi) @ np.array([-g.e, 0.0, g.centre_offset])  # (3, 3)
    S = poses[:, None, 3:] + np.einsum("mij,bj->mbi", R, s_pl)
    Rb = _rot(2, psi)  # (3, 3, 3)
    S_loc = np.einsum("bji,mbj->mbi", Rb, S)
    delta = S_loc - np.array([-g.b, 0.0, g.L0])
    status = np.zeros(S.shape[:2], dtype=int)
    with np.errstate(invalid="ignore", divide="ignore"):
        s3 = -delta[..., 1] / g.forearm
        status[np.abs(s3) > 1.0 + TOL] = 1
        s3 = np.clip(s3, -1.0, 1.0)
        c3 = np.sqrt(1.0 - s3**2)
        rho = g.forearm * c3
        D2 = delta[..., 0] ** 2 + delta[..., 2] ** 2
        c2 = (D2 - g.L1**2 - rho**2) / (2.0 * g.L1 * rho)
        bad_plane = ~(np.abs(c2) <= 1.0 + TOL) & (status == 0) & (c3 > TOL)
        status[bad_plane] = 2
        c2 = np.clip(np.nan_to_num(c2, nan=1.0), -1.0, 1.0)
        sign = 1.0 if g.elbow == "outward" else -1.0
        q2 = sign * np.arccos(c2)
        q1 = np.arctan2(delta[..., 0], delta[..., 2]) - np.arctan2(
            rho * np.sin(q2), g.L1 + rho * np.cos(q2)
        )
        q3 = np.arcsin(s3)
    Rf = _rot(1, q1 + q2) @ _rot(0, q3)
    W = np.swapaxes(Rf, -1, -2) @ np.einsum("bji,mjk->mbik", Rb, R)
    sin5 = np.hypot(W[..., 0, 2], W[..., 1, 2])
    q5 = np.arctan2(sin5, W[..., 2, 2])
    q4 = np.arctan2(W[..., 1, 2], W[..., 0, 2])
    q6 = np.arctan2(W[..., 2, 1], -W[..., 2, 0])
    status[(status == 0) & (1.0 - np.abs(c2) <= TOL)] = 3
    status[(status == 0) & (1.0 - np.abs(s3) <= TOL)] = 4
    status[(status == 0) & (sin5 <= TOL)] = 5
    q = np.stack([q1, q2, q3, q4, q5, q6], axis=-1) + 0.0  # no negative zeros
    return q, status


def _home_chains(geometry, pose):
    """Home joint angles (3, 6) at ``pose`` and the chain of each branch there (floats)."""
    q, status = _closed_form_joint_angles(geometry, np.array([pose], dtype=float))
    if (status != 0).any():
        i = int(np.flatnonzero(status[0])[0])
        raise ValueError(
            f"geometry: branch {i} cannot reach the home pose {list(pose)} without a singularity"
        )
    alg = _ListAlgebra(1.0, 0.0)
    g = geometry
    chains = []
    for i, psi in enumerate(np.radians(BRANCH_ANGLES_DEG)):
        cs = [(float(np.cos(t)), float(np.sin(t))) for t in (*q[0, i], psi)]
        chains.append(_chain_lists(alg, cs, g.b, g.e, g.L0, g.L1, g.forearm, g.centre_offset))
    return q[0], chains


def _vec(m):
    return [float(r[0]) for r in m]


def example_description(geometry=None, pose=EXAMPLE_POSE):
    """The description (a dict, as TOML reads it) of the example for a :class:`Geometry`.

    The home pose is ``pose``; each branch is ``R R R S`` with its axes and points at the home
    configuration of the closed-form inverse kinematics (module notes), joints 1 and 3 active,
    and the candidate backup locations of :func:`default_backup_locations` at their home points.
    ``ftjam/manipulators/paper-3rrrs.toml`` is this description of the default geometry
    (written by ``scripts/make_paper_description.py``; a test checks that they agree).

    Parameters
    ----------
    geometry : Geometry, optional
    pose : array_like, shape (6,), optional

    Returns
    -------
    dict

    Examples
    --------
    >>> d = example_description()
    >>> [j["type"] for j in d["branches"][0]["joints"]]
    ['R', 'R', 'R', 'S']
    """
    g = Geometry() if geometry is None else geometry
    if not isinstance(g, Geometry):
        raise ValueError(f"geometry must be a Geometry, got {type(g).__name__}")
    pose = tuple(float(x) for x in check_array(pose, "pose", shape=(6,)))
    q, chains = _home_chains(g, pose)
    branches = []
    for i, ch in enumerate(chains):
        axes = [_vec(a) for a in ch["axes"]]
        points = [_vec(p) for p in ch["points"]]
        joints = [
            {"type": "R", "axis": axes[0], "point": points[0], "active": True},
            {"type": "R", "axis": axes[1], "point": points[1]},
            {"type": "R", "axis": axes[2], "point": points[2], "active": True},
            {"type": "S", "point": points[3], "axes": axes[3:]},
        ]
        backups = []
        for loc in default_backup_locations(g):
            origin = np.array(_vec(ch["link_origins"][loc.link]))
            rotation = np.array(ch["link_rotations"][loc.link], dtype=float)
            point = origin + rotation @ np.array(loc.point)
            backups.append(
                {"name": loc.name, "link": _LINK_INDEX[loc.link], "point": point.tolist()}
            )
        R = platform_rotation(*pose[:3])
        corner = np.array(pose[3:]) + R @ (
            _rot(2, np.radians(BRANCH_ANGLES_DEG[i])) @ np.array([-g.e, 0.0, 0.0])
        )
        branches.append(
            {
                "joints": joints,
                "home_joint_values": q[i].tolist(),
                "base_point": _vec(ch["base_corner"]),
                "platform_point": corner.tolist(),
                "backups": backups,
            }
        )
    return {
        "name": "paper-3rrrs",
        "description": (
            "The example of Section 4 of Hassan and Notash: three identical R-R-R-S branches "
            "(joints 1 and 3 active) carrying a triangular platform; Figure 2 reconstructed"
        ),
        "source": (
            "M. Hassan and L. Notash, Optimizing fault tolerance to joint jam in the design of "
            "parallel robot manipulators, Section 4 (b = 0.3, e = 0.2, L0 = 0.1, L1 = 0.4 m); the "
            "forearm and centre offset are the package's reading of the missing Figure 2"
        ),
        "home_pose": list(pose),
        "workspace": {
            "low": list(EXAMPLE_WORKSPACE[0]),
            "high": list(EXAMPLE_WORKSPACE[1]),
            "description": EXAMPLE_WORKSPACE_TEXT,
        },
        "branches": branches,
    }


def _link_frames(geometry, pose=EXAMPLE_POSE):
    """The example's named link frames at the home pose (for the model's ``link_frames``)."""
    _, chains = _home_chains(geometry, pose)
    frames = {}
    for name in LINKS:
        origins = np.array([_vec(ch["link_origins"][name]) for ch in chains])
        rotations = np.array([ch["link_rotations"][name] for ch in chains], dtype=float)
        frames[name] = (_LINK_INDEX[name], origins, rotations)
    return frames


def example_manipulator(geometry=None):
    """The manipulator of Section 4 as a :class:`~ftjam.kinematics.ParallelManipulator`.

    Without ``geometry`` it is the catalogue's ``paper-3rrrs`` description (the reading of
    Figure 2, :class:`Geometry` defaults); with one, the description is built in code
    (:func:`example_description`), as the fit of the reconstruction does. Either way the model
    carries the geometry (``model.geometry``), the named link frames :data:`LINKS` and the
    backup locations of :func:`default_backup_locations`.

    Parameters
    ----------
    geometry : Geometry, optional

    Returns
    -------
    ParallelManipulator

    Examples
    --------
    >>> example_manipulator().geometry.L1
    0.4
    >>> np.round(np.degrees(example_manipulator().inverse_kinematics(EXAMPLE_POSE)[0, :3]), 1)
    array([-21. , 124.1,   0. ])
    """
    if geometry is None:
        from importlib import resources

        g = Geometry()
        with resources.as_file(
            resources.files("ftjam.manipulators").joinpath("paper-3rrrs.toml")
        ) as path:
            description = read_description(path)
    else:
        if not isinstance(geometry, Geometry):
            raise ValueError(f"geometry must be a Geometry, got {type(geometry).__name__}")
        g = geometry
        description = description_from_dict(example_description(g))
    return ParallelManipulator(
        description,
        geometry=g,
        link_frames=_link_frames(g),
        backup_locations=default_backup_locations(g),
    )


# ------------------------------------------------------------------------------------------
# Backup locations
# ------------------------------------------------------------------------------------------


#: Location A of Section 4: the base corner of the branch.
LOCATION_A = BackupLocation("A", "base", (0.0, 0.0, 0.0))


def default_backup_locations(geometry=None):
    """A small set of candidate backup locations on the base, the upper arm and the forearm.

    Points are placed at simple fractions of the link dimensions: the base corner (location A)
    and half-way from it towards O; the middle and the far end of the upper arm; a quarter and
    half of the forearm from joint 2.

    Parameters
    ----------
    geometry : Geometry, optional

    Returns
    -------
    tuple of BackupLocation

    Examples
    --------
    >>> [loc.name for loc in default_backup_locations()]
    ['A', 'base_mid', 'link1_mid', 'link1_end', 'forearm_quarter', 'forearm_mid']
    """
    g = Geometry() if geometry is None else geometry
    if not isinstance(g, Geometry):
        raise ValueError(f"geometry must be a Geometry, got {type(g).__name__}")
    return (
        LOCATION_A,
        BackupLocation("base_mid", "base", (g.b / 2, 0.0, 0.0)),
        BackupLocation("link1_mid", "link1", (0.0, 0.0, g.L1 / 2)),
        BackupLocation("link1_end", "link1", (0.0, 0.0, g.L1)),
        BackupLocation("forearm_quarter", "forearm", (0.0, 0.0, g.forearm / 4)),
        BackupLocation("forearm_mid", "forearm", (0.0, 0.0, g.forearm / 2)),
    )
