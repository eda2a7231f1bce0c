r"""Manipulator descriptions: a TOML file (or a dict) -> a validated description (data only).

A description gives every joint of every branch in the world frame at the **home pose**, where
every joint value is zero (the product-of-exponentials convention of *Modern Robotics*; see
:mod:`ftjam.kinematics`)::

    name = "gough-stewart"
    description = "6-UPS Gough-Stewart platform, ..."
    source = "where the numbers come from"       # optional
    home_pose = [0, 0, 0, 0, 0, 0.5]   # theta_x, theta_y, theta_z in degrees; p_x, p_y, p_z in m
                                       # R = R_z(theta_z) R_y(theta_y) R_x(theta_x)
    [workspace]                        # box of poses for sampling, as offsets from home_pose
    low = [-10, -10, -10, -0.05, -0.05, -0.05]
    high = [10, 10, 10, 0.05, 0.05, 0.05]
    description = "what the box is"    # optional

    [[branches]]                       # joints from the base to the platform
    joints = [
      { type = "U", point = [0.5, 0.0, 0.0], axes = [[0, 1, 0], [0.6, 0, 0.8]] },
      { type = "P", axis = [-0.3, 0.0, 0.95], active = true },
      { type = "S", point = [0.2, 0.0, 0.5] },   # axes default to world x, y, z at home
    ]
    home_joint_values = [0, 0, 0.6, 0, 0, 0]   # optional: joint readings at home (default 0)
    base_point = [0.5, 0.0, 0.0]       # optional, for drawing: where the branch meets the base
                                       # (default: the first joint's point, or for a branch
                                       # starting with a slider the zero of its rail)
    platform_point = [0.2, 0.0, 0.5]   # optional, for drawing: where it meets the platform
    [[branches.backups]]               # candidate backup locations of this branch
    name = "A"
    link = 0                           # 0: the base; k: the link after the k-th one-DOF joint
    point = [0.55, 0.0, 0.0]           # world frame, at the home pose
    type = "R"                         # optional: "R" revolute (default) or "P" prismatic

    [precision]                        # optional: how precisely the numbers are written
    digits = 6                         # significant digits of every number (default 6)
    length = 1e-5                      # optional: every coordinate of a point within this
                                       # length (the description's unit), instead of digits

Joint types: ``R`` (``axis``, ``point``), ``P`` (``axis``), ``U`` (two revolute joints through
``point`` along ``axes``), ``S`` (three revolute joints through ``point``, along ``axes`` or the
world ``x, y, z``). A backup is revolute (``type = "R"``, the paper's, the default) or
prismatic (``type = "P"``: a slider, whose ratio depends on the link it rides on, not on its
point; the point only places it). Each branch expands to six one-DOF joints, indexed 0-5 in
that order; ``active = true`` marks an actuated R or P joint, six in all. Axes are normalized.

The **precision** says how far the numbers written may be from the manipulator they describe;
the study's zero rule of a restoration derives from it (:class:`Precision`,
:class:`ftjam.failure.RestorationRule`): a backup point that lies on a leg's line by
construction, written with six digits, lies off it by about a millionth of the description's
size, and every such point must be decided alike. A description that does not state it has
:data:`~ftjam.checks.DEFAULT_DIGITS` significant digits, as numbers written by hand or exported
from CAD have.

Every problem gets a :class:`ValueError` that names the branch, the joint and the field: an
unknown joint type, a wrong number of joints, a zero or non-finite axis, ``active`` on a U or S,
a wrong number of active joints, an unknown key, a branch singular at home (its Jacobian made
unit-free by the platform's radius, :attr:`ManipulatorDescription.length_scale`, has
``sigma_min <= sqrt(TOL) sigma_max``: the same in metres and in millimetres).
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass
from pathlib import Path

import numpy as np

try:  # Python 3.11+
    import tomllib
except ModuleNotFoundError:  # pragma: no cover - Python 3.10
    import tomli as tomllib

from .checks import DEFAULT_DIGITS, TOL
from .regions import platform_radius
from .screws import joint_twists, unit_free_jacobian

__all__ = [
    "JOINT_TYPES",
    "BackupSpec",
    "Precision",
    "BranchDescription",
    "ManipulatorDescription",
    "description_from_dict",
    "read_description",
]

#: Loaders that moved to :mod:`ftjam.catalogue` (a description is data; the loaders build models).
_MOVED_TO_CATALOGUE = (
    "load_manipulator",
    "manipulator_from_dict",
    "builtin_manipulators",
    "builtin_manipulator",
    "catalogue_table",
)


def __getattr__(name):
    """Say where the loaders went: ``ftjam.description.load_manipulator`` and the like.

    A description is data and this module imports nothing that builds models; the loaders
    live in :mod:`ftjam.catalogue` (and at the top of the package, ``ftjam.load_manipulator``).

    Parameters
    ----------
    name : str
        An attribute of the module.

    Raises
    ------
    AttributeError
        Always; for one of the loaders the message names its new place.
    """
    if name in _MOVED_TO_CATALOGUE:
        raise AttributeError(
            f"ftjam.description.{name} moved to ftjam.catalogue.{name} (a description is data; "
            f"the catalogue builds the models): use ftjam.catalogue.{name} or ftjam.{name}"
        )
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


#: Joint types and the number of one-DOF joints each expands to.
JOINT_TYPES = {"R": 1, "P": 1, "U": 2, "S": 3}

_JOINT_KEYS = {
    "R": ({"type", "axis", "point"}, {"active"}),
    "P": ({"type", "axis"}, {"active"}),
    "U": ({"type", "point", "axes"}, set()),
    "S": ({"type", "point"}, {"axes"}),
}
_TOP_KEYS = (
    {"name", "home_pose", "workspace", "branches"},
    {"description", "source", "precision"},
)
_PRECISION_KEYS = (set(), {"digits", "length"})
#: The significant digits a description may state (a double holds about 16).
_DIGITS_RANGE = (1, 15)
_WORKSPACE_KEYS = ({"low", "high"}, {"description"})
_BRANCH_KEYS = ({"joints"}, {"backups", "home_joint_values", "base_point", "platform_point"})
_BACKUP_KEYS = ({"name", "link", "point"}, {"type"})


@dataclass(frozen=True)
class BackupSpec:
    """One candidate backup location of a branch, as the description gives it.

    Attributes
    ----------
    name : str
    link : int
        0: the base; ``k``: the link after the ``k``-th one-DOF joint of the branch.
    point : tuple of float
        The backup's point, world frame, at the home pose.
    type : str
        ``"R"`` (revolute, the default) or ``"P"`` (prismatic).
    """

    name: str
    link: int
    point: tuple
    type: str = "R"


@dataclass(frozen=True)
class Precision:
    r"""How precisely a description's numbers are written.

    A number written with ``digits`` significant digits lies within half a unit of its last
    digit of the value meant, a relative error of at most

    .. math::

        \varepsilon = \tfrac12\,10^{1 - \text{digits}}

    (``5e-6`` for six digits: half a unit of the sixth digit of a number that starts with 1).
    A point whose coordinates are at most ``X`` in size (the description's
    :attr:`ManipulatorDescription.coordinate_extent`) is then within
    ``delta = sqrt(3) eps X`` of the point meant, or within ``delta = sqrt(3) length`` when
    the description states the ``length`` within which each coordinate is known; an axis
    written with those digits is within the angle ``sqrt(3) eps`` (radians) of the axis meant.

    Attributes
    ----------
    digits : int
        Significant digits of every number (:data:`~ftjam.checks.DEFAULT_DIGITS` if not
        stated).
    length : float or None
        If stated: every coordinate of a point is within this length of the value meant (the
        description's unit of length).
    stated : bool
        Whether the description stated its precision (``False``: the default).

    Examples
    --------
    >>> Precision().relative
    5e-06
    """

    digits: int = DEFAULT_DIGITS
    length: float | None = None
    stated: bool = False

    @property
    def relative(self):
        """The relative error ``eps`` of a number of :attr:`digits` significant digits."""
        return 0.5 * 10.0 ** (1 - self.digits)

    def point_error(self, extent):
        """``delta``: how far a point may lie from the point meant (the description's unit).

        Parameters
        ----------
        extent : float
            The largest size of a coordinate (:attr:`ManipulatorDescription.coordinate_extent`).

        Returns
        -------
        float
        """
        per_coordinate = self.relative * float(extent) if self.length is None else self.length
        return float(np.sqrt(3.0) * per_coordinate)

    def angle_error(self, extent=None, length=None):
        """How far (radians) a direction may turn: an axis's digits, or a line's two points.

        ``sqrt(3) eps`` for an axis written with :attr:`digits`, and at least ``2 delta / L``
        for a direction through two points that each move by ``delta`` and lie at least ``L``
        apart (``L`` the description's :attr:`~ManipulatorDescription.length_scale`, the
        platform's radius: no leg of a manipulator is shorter).

        Parameters
        ----------
        extent, length : float, optional
            :attr:`ManipulatorDescription.coordinate_extent` and ``length_scale``; without
            them, the axes' angle only.

        Returns
        -------
        float
        """
        angle = float(np.sqrt(3.0) * self.relative)
        if extent is not None and length is not None and length > 0:
            angle = max(angle, 2.0 * self.point_error(extent) / float(length))
        return angle


def _precision(data):
    """The :class:`Precision` of a description's ``precision`` table (the default if absent)."""
    if "precision" not in data:
        return Precision()
    table = data["precision"]
    if not isinstance(table, dict):
        _fail(
            "description",
            "precision",
            f"must be a table such as {{digits = 6}} or {{length = 1e-5}}, got {table!r}",
        )
    _check_keys(table, _PRECISION_KEYS, "precision")
    if not table:
        _fail("precision", "digits", "the table must state digits, length or both")
    digits = table.get("digits", DEFAULT_DIGITS)
    low, high = _DIGITS_RANGE
    if isinstance(digits, bool) or not isinstance(digits, int) or not low <= digits <= high:
        _fail("precision", "digits", f"must be an integer {low}..{high}, got {digits!r}")
    length = table.get("length")
    if length is not None:
        if not _number(length) or not np.isfinite(length) or not length > 0:
            _fail(
                "precision",
                "length",
                f"must be a positive finite length (the description's unit), got {length!r}",
            )
        length = float(length)
    return Precision(digits=digits, length=length, stated=True)


@dataclass(frozen=True, eq=False)
class BranchDescription:
    """One branch, expanded to six one-DOF joints (world frame, home pose).

    Attributes
    ----------
    joint_types : tuple of str
        ``"R"`` or ``"P"`` for each of the six joints.
    axes : numpy.ndarray, shape (6, 3)
        Unit axes.
    points : numpy.ndarray, shape (6, 3)
        A point on each revolute axis (zeros for a prismatic joint).
    active : tuple of int
        0-based indices of the active joints.
    home_joint_values : numpy.ndarray, shape (6,)
        Joint readings at the home pose.
    groups : tuple of (str, int)
        The description's joints (type, first one-DOF index), e.g. ``(("U", 0), ("P", 2),
        ("S", 3))``.
    base_point, platform_point : numpy.ndarray, shape (3,)
        Where the branch meets the base and the platform (for drawing).
    backups : tuple of BackupSpec
    """

    joint_types: tuple
    axes: np.ndarray
    points: np.ndarray
    active: tuple
    home_joint_values: np.ndarray
    groups: tuple
    base_point: np.ndarray
    platform_point: np.ndarray
    backups: tuple


@dataclass(frozen=True, eq=False)
class ManipulatorDescription:
    """A validated manipulator description (see the module notes).

    Attributes
    ----------
    name, description, source : str
    home_pose : tuple of float
        ``[theta_x, theta_y, theta_z, p_x, p_y, p_z]`` (degrees, metres).
    workspace_low, workspace_high : tuple of float
        The sampling box, as offsets from ``home_pose``.
    workspace_description : str
    branches : tuple of BranchDescription
    precision : Precision
        How precisely the numbers are written (the default if the description does not say).
    """

    name: str
    description: str
    source: str
    home_pose: tuple
    workspace_low: tuple
    workspace_high: tuple
    workspace_description: str
    branches: tuple
    precision: Precision = Precision()

    @property
    def coordinate_extent(self):
        """The largest size of a coordinate of a point (the scale of the rounding), float.

        Over the joint, base, platform and backup points and the platform point of the home
        pose and of the workspace box's corners: a coordinate rounded to ``digits``
        significant digits moves by at most ``eps`` times this (:class:`Precision`).
        """
        home = np.asarray(self.home_pose[3:], dtype=float)
        corners = [home + np.asarray(w[3:], dtype=float)
                   for w in (self.workspace_low, self.workspace_high)]  # fmt: skip
        pts = [home, *corners]
        for b in self.branches:
            pts += [*b.points, b.base_point, b.platform_point]
            pts += [np.asarray(k.point, dtype=float) for k in b.backups]
        extent = float(np.abs(np.array(pts)).max())
        return extent if extent > 0 else self.size

    @property
    def point_error(self):
        """How far a point may lie from the point meant, ``delta`` of :class:`Precision`."""
        return self.precision.point_error(self.coordinate_extent)

    @property
    def angle_error(self):
        """The angle (radians) a direction may turn by (:meth:`Precision.angle_error`)."""
        return self.precision.angle_error(self.coordinate_extent, self.length_scale)

    @property
    def size(self):
        """The largest side of the bounding box of the joint, base and home platform points, float.

        In the description's unit of length: every length multiplied by ``c`` multiplies it
        by ``c`` (1 if every point is the same point).
        """
        return _extent(self.branches, self.home_pose[3:])

    @property
    def length_scale(self):
        r"""The length ``L`` that makes the singularity tests and Newton's stop unit-free, float.

        The platform's radius (:func:`ftjam.regions.platform_radius`, the ``"platform"`` length
        of :func:`ftjam.regions.characteristic_length`): the mean distance of the branches'
        platform points from the platform point at the home pose; :attr:`size` if every
        platform point is the platform point. Every length of the description multiplied by
        ``c`` multiplies it by ``c``.
        """
        return _length_scale(self.branches, self.home_pose[3:])


# ------------------------------------------------------------------------------------------
# Validation helpers
# ------------------------------------------------------------------------------------------


def _fail(where, field, problem):
    raise ValueError(f"{where}, field {field!r}: {problem}")


def _check_keys(data, keys, where):
    required, optional = keys
    if not isinstance(data, dict):
        raise ValueError(f"{where}: must be a table (dict), got {type(data).__name__}")
    for key in data:
        if key not in required | optional:
            _fail(where, key, f"unknown key; the keys are {sorted(required | optional)}")
    for key in sorted(required):
        if key not in data:
            _fail(where, key, "missing")


def _number(x):
    return isinstance(x, numbers.Real) and not isinstance(x, bool)


def _vector(value, where, field, n=3, unit=False):
    """A list of ``n`` finite real numbers (normalized when ``unit``) as a float array."""
    if not isinstance(value, (list, tuple)) or len(value) != n or not all(map(_number, value)):
        _fail(where, field, f"must be a list of {n} numbers, got {value!r}")
    v = np.array(value, dtype=float)
    if not np.isfinite(v).all():
        _fail(where, field, f"must be finite, got {value!r}")
    if unit:
        norm = float(np.linalg.norm(v))
        if norm <= TOL:
            _fail(where, field, f"must be a nonzero direction, got {value!r}")
        v = v / norm
    return v


def _text(value, where, field):
    if not isinstance(value, str):
        _fail(where, field, f"must be a string, got {value!r}")
    return value


def _home_jacobian(types, axes, points, P):
    prismatic = np.array([t == "P" for t in types])
    return joint_twists(np.asarray(axes), np.asarray(points), np.asarray(P), prismatic)


def _extent(branches, home_P):
    """The largest extent of the joint, base and platform points (the model's ``size``)."""
    spread = np.vstack(
        [np.concatenate([b.points for b in branches]), [b.base_point for b in branches], [home_P]]
    )
    extent = float(np.ptp(spread, axis=0).max())
    return extent if extent > 0 else 1.0  # all at one point: any length (never a real model)


def _length_scale(branches, home_P):
    """The platform radius of the branches, or their extent if it is zero."""
    radius = platform_radius(np.array([b.platform_point for b in branches]), np.asarray(home_P))
    return radius if radius > 0 else _extent(branches, home_P)


def _check_home_nonsingular(branch, i, home_P, length):
    r"""Fail when branch ``i`` is singular at the home pose, in the unit-free sense.

    The test of the inverse kinematics (:data:`ftjam.kinematics.SINGULAR_RCOND`) on the
    branch's home Jacobian made a pure number by the length ``L``
    (:func:`ftjam.screws.unit_free_jacobian`):

    .. math::

        \sigma_{\min}(\tilde J) \le \sqrt{\mathrm{TOL}}\;\sigma_{\max}(\tilde J),\qquad
        \tilde J = D_t\,J\,D_q .
    """
    prismatic = np.array([t == "P" for t in branch.joint_types])
    J = _home_jacobian(branch.joint_types, branch.axes, branch.points, home_P)
    s = np.linalg.svd(unit_free_jacobian(J, length, prismatic), compute_uv=False)
    if s[-1] <= np.sqrt(TOL) * s[0]:
        _fail(
            f"branch {i}",
            "joints",
            f"the branch is singular at the home pose (sigma_min / sigma_max = "
            f"{s[-1] / s[0]:.3g}, unit-free): its joint twists do not span the six platform "
            "velocities",
        )


def _default_base_point(types, axes, points, home_q):
    """Where a branch meets the base when the description does not say (for drawing).

    The first joint's point if it is revolute; for a branch that starts with prismatic joints
    (a slider on a rail), the zero of the rail: the first revolute joint's point at home moved
    back along the sliders' axes by their home readings.
    """
    first = next((k for k, t in enumerate(types) if t == "R"), None)
    if first is None:
        return np.zeros(3)
    back = sum(home_q[k] * axes[k] for k in range(first))
    return points[first] - back


def _branch(data, i, home_P):
    where = f"branch {i}"
    _check_keys(data, _BRANCH_KEYS, where)
    joints = data["joints"]
    if not isinstance(joints, list) or not joints:
        _fail(where, "joints", f"must be a non-empty list of joint tables, got {joints!r}")
    types, axes, points, active, groups = [], [], [], [], []
    for k, joint in enumerate(joints):
        jwhere = f"branch {i}, joint {k}"
        if not isinstance(joint, dict):
            raise ValueError(f"{jwhere}: must be a table, got {joint!r}")
        jtype = joint.get("type")
        if jtype not in JOINT_TYPES:
            _fail(jwhere, "type", f"unknown joint type {jtype!r}; the types are R, P, U, S")
        jwhere = f"branch {i}, joint {k} ({jtype})"
        required, optional = _JOINT_KEYS[jtype]
        for key in joint:
            if key == "active" and jtype in ("U", "S"):
                _fail(jwhere, "active", "only an R or P joint can be active")
            if key not in required | optional:
                _fail(
                    jwhere, key, f"unknown key; a {jtype} joint has {sorted(required | optional)}"
                )
        for key in sorted(required):
            if key not in joint:
                _fail(jwhere, key, "missing")
        groups.append((jtype, len(types)))
        if jtype in ("R", "P"):
            is_active = joint.get("active", False)
            if not isinstance(is_active, bool):
                _fail(jwhere, "active", f"must be true or false, got {is_active!r}")
            if is_active:
                active.append(len(types))
            types.append(jtype)
            axes.append(_vector(joint["axis"], jwhere, "axis", unit=True))
            points.append(_vector(joint["point"], jwhere, "point") if jtype == "R" else np.zeros(3))
            continue
        n = JOINT_TYPES[jtype]
        point = _vector(joint["point"], jwhere, "point")
        given = joint.get("axes", [[1, 0, 0], [0, 1, 0], [0, 0, 1]])
        if not isinstance(given, list) or len(given) != n:
            _fail(jwhere, "axes", f"must be a list of {n} directions, got {given!r}")
        for m, a in enumerate(given):
            types.append("R")
            axes.append(_vector(a, jwhere, f"axes[{m}]", unit=True))
            points.append(point)
    if len(types) != 6:
        _fail(where, "joints", f"must expand to six one-DOF joints, got {len(types)}")
    axes, points = np.array(axes), np.array(points)
    home_q = np.zeros(6)
    if "home_joint_values" in data:
        home_q = _vector(data["home_joint_values"], where, "home_joint_values", n=6)
    base_point = _default_base_point(types, axes, points, home_q)
    if "base_point" in data:
        base_point = _vector(data["base_point"], where, "base_point")
    platform_point = points[5] if types[5] == "R" else home_P.copy()
    if "platform_point" in data:
        platform_point = _vector(data["platform_point"], where, "platform_point")
    backups, names = [], set()
    raw = data.get("backups", [])
    if not isinstance(raw, list):
        _fail(where, "backups", f"must be a list of backup tables, got {raw!r}")
    for m, b in enumerate(raw):
        bwhere = f"branch {i}, backup {m}"
        _check_keys(b, _BACKUP_KEYS, bwhere)
        name = _text(b["name"], bwhere, "name")
        if not name or name in names:
            _fail(bwhere, "name", f"must be a non-empty name unique in the branch, got {name!r}")
        names.add(name)
        link = b["link"]
        if isinstance(link, bool) or not isinstance(link, int) or not 0 <= link <= 6:
            _fail(bwhere, "link", f"must be an integer 0..6 (0: the base), got {link!r}")
        point = tuple(float(x) for x in _vector(b["point"], bwhere, "point"))
        btype = b.get("type", "R")
        if btype not in ("R", "P"):
            _fail(bwhere, "type", f"must be 'R' (revolute) or 'P' (prismatic), got {btype!r}")
        backups.append(BackupSpec(name, link, point, btype))
    for arr in (axes, points, home_q, base_point, platform_point):
        arr.setflags(write=False)
    return BranchDescription(
        joint_types=tuple(types),
        axes=axes,
        points=points,
        active=tuple(active),
        home_joint_values=home_q,
        groups=tuple(groups),
        base_point=base_point,
        platform_point=platform_point,
        backups=tuple(backups),
    )


def description_from_dict(data):
    """Validate a description given as a dict (the parsed TOML) and expand its joints.

    Parameters
    ----------
    data : dict
        The keys of the module notes.

    Returns
    -------
    ManipulatorDescription

    Raises
    ------
    ValueError
        Naming the branch, the joint and the field of the first problem found.

    Examples
    --------
    >>> d = {"name": "x", "home_pose": [0, 0, 0, 0, 0, 1], "branches": [],
    ...      "workspace": {"low": [0] * 6, "high": [0] * 6}}
    >>> description_from_dict(d)
    Traceback (most recent call last):
    ...
    ValueError: description, field 'branches': must be a non-empty list of branch tables, got []
    """
    where = "description"
    _check_keys(data, _TOP_KEYS, where)
    name = _text(data["name"], where, "name")
    if not name:
        _fail(where, "name", "must not be empty")
    home = _vector(data["home_pose"], where, "home_pose", n=6)
    ws = data["workspace"]
    _check_keys(ws, _WORKSPACE_KEYS, "workspace")
    low = _vector(ws["low"], "workspace", "low", n=6)
    high = _vector(ws["high"], "workspace", "high", n=6)
    if (low > high).any():
        _fail("workspace", "low", f"must not exceed high, got low {low.tolist()}")
    branches = data["branches"]
    if not isinstance(branches, list) or not branches:
        _fail(where, "branches", f"must be a non-empty list of branch tables, got {branches!r}")
    parsed = tuple(_branch(b, i, home[3:]) for i, b in enumerate(branches))
    length = _length_scale(parsed, home[3:])
    for i, b in enumerate(parsed):
        _check_home_nonsingular(b, i, home[3:], length)
    n_active = [len(b.active) for b in parsed]
    if sum(n_active) != 6:
        _fail(
            where,
            "active",
            f"a 6-DOF platform needs six active joints in all, got {sum(n_active)} "
            f"(per branch: {n_active})",
        )
    return ManipulatorDescription(
        name=name,
        description=_text(data.get("description", ""), where, "description"),
        source=_text(data.get("source", ""), where, "source"),
        home_pose=tuple(float(x) for x in home),
        workspace_low=tuple(float(x) for x in low),
        workspace_high=tuple(float(x) for x in high),
        workspace_description=_text(ws.get("description", ""), "workspace", "description"),
        branches=parsed,
        precision=_precision(data),
    )


def read_description(path):
    """Read and validate a TOML description file.

    Parameters
    ----------
    path : str or pathlib.Path

    Returns
    -------
    ManipulatorDescription

    Raises
    ------
    ValueError
        If the file is missing, is not valid TOML, or the description is malformed.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ValueError(f"path: cannot read the description {str(path)!r}: {exc}") from exc
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"path: {path.name} is not valid TOML: {exc}") from exc
    return description_from_dict(data)
