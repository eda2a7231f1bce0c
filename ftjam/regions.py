r"""Regions of a link where a backup joint may go, and the unit-free comparison of ratios.

The paper names three design variables of a backup joint, "type, location and axis
direction", optimizes the direction (eqs. 10-11) and leaves the location to "repeating the
analysis at a number of potential locations". :mod:`ftjam.design` searches the location over a
**region** of one link instead; this module holds the regions and the characteristic length.

Regions
-------
A region is a convex set of points fixed on a link, in the link's frame, written as an affine
image of a parameter domain, ``x = origin + E t``:

* a **segment** ``[a, b]`` (``t`` in ``[0, 1]``),
* a **box** ``[low, high]`` (``t`` in ``[0, 1]^3``; a side of zero length is allowed),
* a planar convex **polygon** (``t`` the coordinates in its plane, inside its edges).

The link's frame is the frame of :meth:`ftjam.kinematics.ParallelManipulator.link_frame`: for
a link index the world frame at the home pose carried along by the link, for a named link of
the model's ``link_frames`` that name's frame. :func:`default_region` reads a region off the
description: the segment between the neighbouring joints' points for a moving link, the
polygon of the branches' base (or platform) points for the base (or the platform).

Unit-free ratios
----------------
The ratio of eq. (12) is a pure number when the jammed and the backup joints are of one kind,
a length for a jammed prismatic joint and a revolute backup, an inverse length for the converse
(:func:`ftjam.failure.ratio_unit`). Dividing each ratio by ``L^e`` with its unit's exponent
``e`` (``+1`` for metres, ``-1`` for inverse metres) and a **characteristic length** ``L``
makes every ratio a pure number. Since each case's ratio is scaled by a constant, every
``log w_k`` of eq. (16) shifts by the same ``-sum_g e_g log L``: ``s_opt`` does not change, and
the unit-free score of a location is its raw ``log w_opt`` minus that sum
(:func:`unit_free_log_w`). Locations of different types can then be ranked together.
:func:`characteristic_length` documents the lengths offered.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .checks import TOL, check_array, check_number, check_polygon

__all__ = [
    "REGION_KINDS",
    "Region",
    "segment_region",
    "box_region_3d",
    "polygon_region",
    "default_region",
    "LENGTH_KINDS",
    "characteristic_length",
    "platform_radius",
    "UNIT_EXPONENTS",
    "unit_free_log_w",
]

#: The kinds of region: a segment, a box and a planar convex polygon.
REGION_KINDS = ("segment", "box", "polygon")


@dataclass(frozen=True, eq=False)
class Region:
    """A convex region of a link, ``x = origin + E t`` for ``t`` in a parameter domain.

    Build one with :func:`segment_region`, :func:`box_region_3d` or :func:`polygon_region`.

    Attributes
    ----------
    kind : {"segment", "box", "polygon"}
    origin : numpy.ndarray, shape (3,)
    E : numpy.ndarray, shape (3, n)
        The parameter directions (``n`` = 1, 3 or 2).
    vertices : numpy.ndarray, shape (V, 3)
        The corners, link frame: the two ends, the eight corners, or the polygon's vertices.
    A, b : numpy.ndarray, shapes (F, n) and (F,)
        The parameter domain ``A t <= b`` (the unit interval or cube, or the polygon's edges).
    """

    kind: str
    origin: np.ndarray
    E: np.ndarray
    vertices: np.ndarray
    A: np.ndarray
    b: np.ndarray

    @property
    def dim(self):
        """Number of parameters ``n``."""
        return self.E.shape[1]

    @property
    def size(self):
        """Diameter of the region (largest distance between two corners), metres."""
        V = self.vertices
        return float(np.max(np.linalg.norm(V[:, None] - V[None], axis=-1)))

    def point(self, t):
        """Points ``origin + E t`` of the region's parameters, link frame.

        Parameters
        ----------
        t : array_like, shape (..., n)

        Returns
        -------
        numpy.ndarray, shape (..., 3)
        """
        return self.origin + np.asarray(t, dtype=float) @ self.E.T

    def contains(self, t, tol=TOL):
        """Whether parameters lie in the domain ``A t <= b`` (within ``tol`` of its scale).

        Parameters
        ----------
        t : array_like, shape (..., n)
        tol : float, optional
            Relative tolerance (:data:`~ftjam.checks.TOL`).

        Returns
        -------
        numpy.ndarray of bool, shape (...,)
        """
        t = np.asarray(t, dtype=float)
        scale = max(1.0, float(np.abs(self.b).max()))
        return np.all(t @ self.A.T <= self.b + tol * scale, axis=-1)

    def parameter_box(self):
        """Bounds ``(low, high)`` of the parameters, each shape (n,)."""
        if self.kind == "polygon":
            T = self._polygon_params()
            return T.min(axis=0), T.max(axis=0)
        return np.zeros(self.dim), np.ones(self.dim)

    def _polygon_params(self):
        rel = self.vertices - self.origin
        return np.linalg.lstsq(self.E, rel.T, rcond=None)[0].T

    def sample(self, n):
        """A grid of parameters inside the region, with every corner.

        ``n`` points on a segment, up to ``n`` per side on a box (in proportion to the sides; a
        side of zero length gets one), and a square grid of ``n`` points across the longer
        side of a polygon's bounding rectangle, clipped to the polygon, with its vertices.

        Parameters
        ----------
        n : int
            The density, at least 2.

        Returns
        -------
        numpy.ndarray, shape (S, dim)
        """
        if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 2:
            raise ValueError(f"samples must be an integer of at least 2, got {n!r}")
        if self.kind == "segment":
            return np.linspace(0.0, 1.0, int(n))[:, None]
        if self.kind == "box":
            sides = np.linalg.norm(self.E, axis=0)
            longest = float(sides.max())
            counts = [
                1 if s <= TOL * max(longest, TOL) else max(2, round(n * s / longest)) for s in sides
            ]
            axes = [np.linspace(0.0, 1.0, c) if c > 1 else np.zeros(1) for c in counts]
            return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
        lo, hi = self.parameter_box()
        h = float(np.max(hi - lo)) / (n - 1)
        xs = np.arange(lo[0], hi[0] + h / 2, h)
        ys = np.arange(lo[1], hi[1] + h / 2, h)
        grid = np.stack(np.meshgrid(xs, ys, indexing="ij"), axis=-1).reshape(-1, 2)
        grid = grid[self.contains(grid)]
        return np.vstack([self._polygon_params(), grid])


def _unit_domain(n):
    return np.vstack([np.eye(n), -np.eye(n)]), np.r_[np.ones(n), np.zeros(n)]


def segment_region(a, b):
    """The segment from ``a`` to ``b`` (link frame, metres) as a :class:`Region`.

    Parameters
    ----------
    a, b : array_like, shape (3,)
        Its ends; they must differ.

    Examples
    --------
    >>> r = segment_region([0, 0, 0], [0, 0, 0.25])
    >>> r.kind, r.point([0.5]).tolist(), r.size
    ('segment', [0.0, 0.0, 0.125], 0.25)
    """
    a = check_array(a, "a", shape=(3,))
    b = check_array(b, "b", shape=(3,))
    if np.linalg.norm(b - a) <= TOL * max(1.0, float(np.abs(a).max())):
        raise ValueError("b must differ from a: a segment needs two distinct ends")
    A, bb = _unit_domain(1)
    return Region("segment", a, (b - a)[:, None], np.vstack([a, b]), A, bb)


def box_region_3d(low, high):
    """The axis-aligned box ``[low, high]`` of the link's frame (metres) as a :class:`Region`.

    Parameters
    ----------
    low, high : array_like, shape (3,)
        Opposite corners, ``low <= high``; at least one side must be longer than zero.

    Examples
    --------
    >>> r = box_region_3d([-0.05, -0.05, 0.0], [0.05, 0.05, 0.25])
    >>> r.kind, r.vertices.shape, r.dim
    ('box', (8, 3), 3)
    """
    low = check_array(low, "low", shape=(3,))
    high = check_array(high, "high", shape=(3,))
    if np.any(low > high):
        raise ValueError(f"low must not exceed high, got low {low.tolist()}, high {high.tolist()}")
    if np.all(high - low <= TOL * max(1.0, float(np.abs(low).max()))):
        raise ValueError("high must differ from low: the box is a single point")
    corners = np.array(
        [[(low, high)[k][i] for i, k in enumerate(bits)] for bits in np.ndindex(2, 2, 2)]
    )
    A, b = _unit_domain(3)
    return Region("box", low, np.diag(high - low), corners, A, b)


def polygon_region(vertices):
    """A planar convex polygon of the link's frame (vertices in boundary order) as a Region.

    Parameters
    ----------
    vertices : array_like, shape (V, 3)
        Coplanar points (within ``TOL`` of the polygon's size) in boundary order, either sense.

    Raises
    ------
    ValueError
        If the points are fewer than three, not coplanar, or not a convex polygon in order.

    Examples
    --------
    >>> r = polygon_region([[0, 0, 0], [0.3, 0, 0], [0, 0.3, 0]])
    >>> r.kind, r.dim, bool(r.contains(r._polygon_params()).all())
    ('polygon', 2, True)
    """
    V = check_array(vertices, "vertices", shape=(None, 3))
    if V.shape[0] < 3:
        raise ValueError(f"vertices must hold at least 3 points, got {V.shape[0]}")
    centre = V.mean(axis=0)
    _, sv, Vt = np.linalg.svd(V - centre)
    if sv[1] <= TOL * max(sv[0], TOL):
        raise ValueError("vertices must span a plane, got collinear points")
    if sv[2] > TOL * max(sv[0], 1.0):
        raise ValueError(
            f"vertices must be coplanar, got a distance of about {sv[2]:.3g} from their plane"
        )
    E = Vt[:2].T
    Q = check_polygon((V - centre) @ E, "vertices")
    V = centre + Q @ E.T
    edges = np.roll(Q, -1, axis=0) - Q
    A = np.column_stack([edges[:, 1], -edges[:, 0]])
    b = np.einsum("fi,fi->f", A, Q)
    return Region("polygon", centre, E, V, A, b)


def _convex_hull_polygon(points):
    """The convex polygon of coplanar points (the base plate of the branches' base points)."""
    P = np.asarray(points, dtype=float)
    centre = P.mean(axis=0)
    _, _, Vt = np.linalg.svd(P - centre)
    Q = (P - centre) @ Vt[:2].T
    # monotone chain on the plane coordinates
    order = sorted(range(len(Q)), key=lambda k: (round(Q[k, 0], 12), round(Q[k, 1], 12)))

    def cross(o, a, b):
        return (Q[a, 0] - Q[o, 0]) * (Q[b, 1] - Q[o, 1]) - (Q[a, 1] - Q[o, 1]) * (Q[b, 0] - Q[o, 0])

    hull = []
    for seq in (order, order[::-1]):
        part = []
        for k in seq:
            while len(part) >= 2 and cross(part[-2], part[-1], k) <= TOL * max(
                1.0, float(np.ptp(Q))
            ):
                part.pop()
            part.append(k)
        hull += part[:-1]
    return P[hull]


def default_region(model, link, branch=0):
    """The region of a link that its description gives, in the link's frame.

    * The base (link 0): the polygon of the branches' base points (the base plate; the convex
      polygon they span, in the plane they lie in).
    * The platform (link 6): the polygon of the branches' platform points.
    * A moving link ``k`` between them: the segment between the points of the revolute joints
      next to it at the home pose (the last one up to joint ``k`` and the first one after it);
      a prismatic joint has no point and is skipped.

    Parameters
    ----------
    model : ParallelManipulator
    link : int or str
        A link index or a named link frame of the model.
    branch : int, optional

    Returns
    -------
    Region

    Raises
    ------
    ValueError
        If the link has no extent in the description (its joints meet at one point, as the
        two axes of a universal joint do): give a region in code instead.

    Examples
    --------
    >>> from ftjam.model import example_manipulator
    >>> r = default_region(example_manipulator(), "forearm")
    >>> r.kind, round(r.size, 6)
    ('segment', 0.25)
    """
    k = model.link_index(link)
    d = model.description.branches[branch]
    if k == 0:
        world = _convex_hull_polygon(model.base_points)
    elif k == model.n_joints:
        world = _convex_hull_polygon(model._platform_points0)
    else:
        revolute = [m for m in range(model.n_joints) if d.joint_types[m] == "R"]
        before = [m for m in revolute if m <= k - 1]
        if not before:
            raise ValueError(f"link {link!r} of branch {branch} has no revolute joint before it")
        a = d.points[before[-1]]
        after = [m for m in revolute if m >= k][:1]  # the next joint with a point
        if not after or np.linalg.norm(d.points[after[0]] - a) <= TOL:
            raise ValueError(
                f"link {link!r} of branch {branch} has no extent in the description (its joints "
                "meet at one point): give a region in code"
            )
        world = np.vstack([a, d.points[after[0]]])
    local = world
    if isinstance(link, str):  # a named frame: x_local = R0^T (x_world - o0) at the home pose
        _, origins, rotations = model.link_frames[link]
        local = (world - origins[branch]) @ rotations[branch]
    if local.shape[0] == 2:
        return segment_region(local[0], local[1])
    return polygon_region(local)


#: The characteristic lengths :func:`characteristic_length` offers.
LENGTH_KINDS = ("platform", "workspace", "size")


def platform_radius(platform_points, P):
    r"""The platform's radius: the mean distance of its attachment points from the point P.

    .. math::

        L = \frac{1}{n}\sum_{i=1}^{n} \lVert C_i - P \rVert

    The ``"platform"`` length of :func:`characteristic_length`, and the length scale that
    makes the model's singularity tests and Newton's stop independent of the unit
    (:attr:`ftjam.kinematics.ParallelManipulator.length_scale`).

    Parameters
    ----------
    platform_points : array_like, shape (n, 3)
        The branches' platform points ``C_i`` at the home pose.
    P : array_like, shape (3,)
        The platform point at the home pose.

    Returns
    -------
    float
        In the unit of the points (zero when every point is P).

    Examples
    --------
    >>> platform_radius([[0.2, 0, 0], [0, -0.2, 0]], [0, 0, 0])
    0.2
    """
    points = check_array(platform_points, "platform_points", shape=(None, 3))
    P = check_array(P, "P", shape=(3,))
    return float(np.linalg.norm(points - P, axis=1).mean())


def characteristic_length(model, kind="platform"):
    r"""A documented length that makes every ratio of eq. (12) a pure number.

    * ``"platform"`` (the default): the mean distance of the branches' platform points from the
      platform point P at the home pose, the platform's radius. It is the length that turns the
      platform's angular velocity into the velocity of its joints, so ``L omega`` and ``v`` of
      a twist ``[omega; v]`` are of one size: the natural scale to compare a lever arm (a
      revolute backup for a jammed prismatic joint) with a pure number.
    * ``"workspace"``: half the diagonal of the translational part of the description's
      workspace box (how far the platform point travels).
    * ``"size"``: the extent of the description's joint points (the largest side of their
      bounding box, the model's ``size``).

    Parameters
    ----------
    model : ParallelManipulator
    kind : {"platform", "workspace", "size"} or float, optional
        A kind above, or a positive length given directly (metres).

    Returns
    -------
    float
        Metres.

    Examples
    --------
    >>> from ftjam.model import example_manipulator
    >>> round(characteristic_length(example_manipulator()), 6)  # e = 0.2 m
    0.2
    >>> characteristic_length(example_manipulator(), 0.5)
    0.5
    """
    if not isinstance(kind, str):
        return _positive(check_number(kind, "length", "length"))
    if kind == "platform":
        value = platform_radius(model._platform_points0, model.home_pose[3:])
    elif kind == "workspace":
        low, high = model.workspace
        value = float(np.linalg.norm(high[3:] - low[3:]) / 2)
    elif kind == "size":
        value = float(model.size)
    else:
        raise ValueError(f"length must be one of {LENGTH_KINDS} or a positive number, got {kind!r}")
    return _positive(value)


def _positive(value):
    value = float(value)
    if not value > 0:
        raise ValueError(f"length must be a positive length, got {value!r}")
    return value


#: Exponent of the length in each unit of a ratio: ``f = f_pure * L^e``.
UNIT_EXPONENTS = {"1": 0, "m": 1, "1/m": -1}


def unit_free_log_w(log_w, units, length):
    r"""The unit-free log weight: ``log w`` with every ratio divided by ``L^e``.

    .. math::

        \log\tilde w = \sum_g \log\frac{f_g}{L^{e_g}} = \log w - \Big(\sum_g e_g\Big)\log L

    with ``e_g`` the exponent of case ``g``'s unit (:data:`UNIT_EXPONENTS`). Each ``log w_k`` of
    eq. (16) shifts by the same amount, so ``s_opt`` of eq. (18) is unchanged.

    Parameters
    ----------
    log_w : float
        ``log w`` of eq. (20) in the description's units (``-inf`` allowed).
    units : sequence of str
        The unit of each case's ratio, ``"1"``, ``"m"`` or ``"1/m"``.
    length : float
        The characteristic length ``L`` (:func:`characteristic_length`), metres.

    Returns
    -------
    float

    Examples
    --------
    >>> round(unit_free_log_w(0.0, ["m", "m"], 0.5), 6)  # two lever arms of 0.5 m: 2 log 2
    1.386294
    """
    length = _positive(length)
    try:
        e = sum(UNIT_EXPONENTS[u] for u in units)
    except KeyError as exc:
        raise ValueError(f"units must be '1', 'm' or '1/m', got {exc.args[0]!r}") from None
    return float(log_w) - e * float(np.log(length))
