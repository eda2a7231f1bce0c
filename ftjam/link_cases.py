r"""The failure cases of a branch with the backup anywhere on one link: ``B(x) = b0 + M x``.

The row of eq. (10) is affine in the point
------------------------------------------
At pose ``c`` the link's frame has origin ``o_c`` and rotation ``R_c`` (world), so the backup's
point is ``A = o_c + R_c x`` and ``p_r = P - A``. With ``N = [n; F]`` and ``R_r`` of eq. (9),

.. math::

    B(\mathbf{x})^T = R_r^T\left(\mathbf{n} + (\mathbf{P} - \mathbf{o}_c)\times\mathbf{F}\right)
    + R_r^T [\mathbf{F}]_\times R_c\,\mathbf{x} = \mathbf{b}_0 + M\mathbf{x},

the moment of the constraint wrench about the backup's point, linear in the point. By the
branch identity the ratio of eq. (12) is ``f_g(x, s) = |B_g(x) s| / d_g`` for a unit axis
``s``, so a search over the point needs only ``(b_0, M, d)`` per case (:class:`LinkCases`).
The product objective ``Phi(x, s) = sum_g log f_g(x, s)`` (eqs. 16, 20 at the axis ``s``)
has the closed-form gradient ``dPhi/dx = sum_g M_g^T s / (B_g s)``, ``dPhi/ds = sum_g B_g /
(B_g s)`` (:func:`log_ratio_sum_gradient`).

One case, a pure force: the closed form
---------------------------------------
When the constraint wrench of the single case is a pure force ``F`` along a line ``l``
(``n . F = 0``), ``B(x)^T = R_r^T ((X - A) x F)`` for a point ``X`` of the line, whose norm is
``|F| dist(A, l)``. The best axis is along ``(X - A) x F``, normal to the plane through the
point and the line (so the common normal of the axis and the line is the perpendicular from
the point to the line), and ``f = |F| dist(A, l) / d``. The distance from a line is convex in
the point, so over a convex region it is largest at a corner: the point of the region
farthest from the force line (:func:`single_force_optimum`).

Prismatic backups
-----------------
A slider's column is ``[0; u]``: ``B = F^T R_r`` does not depend on the point, ``M = 0``, and
the best direction lies along the constraint force (:func:`link_cases` with ``backup="P"``).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from .checks import (
    TOL,
    canonical_axis,
    check_array,
    check_index,
    lexicographic_largest,
    tied_with_best,
)
from .combination import combine
from .failure import RestorationRule, batched_constraint_wrenches, ratio_unit
from .methods import global_max_method
from .model import ParallelManipulator
from .regions import Region
from .study import COND_MAX, pose_conditions

__all__ = [
    "LinkCases",
    "link_cases",
    "log_ratio_sum",
    "log_ratio_sum_gradient",
    "best_axis_at",
    "paper_score_at",
    "classes_at",
    "ratios_at",
    "single_force_optimum",
]


@dataclass(frozen=True, eq=False)
class LinkCases:
    """The failure cases of one branch with the backup anywhere on one link.

    Case ``g`` has the row ``B_g(x) = b0[g] + M[g] x`` (module notes) and ``d[g]``; its ratio of
    eq. (12) at a point ``x`` (link frame) and unit axis ``s`` is ``|B_g(x) s| / d[g]``.

    Attributes
    ----------
    b0 : numpy.ndarray, shape (K, 3)
    M : numpy.ndarray, shape (K, 3, 3)
        Zero for a prismatic backup.
    d : numpy.ndarray, shape (K,)
    units : numpy.ndarray of str, shape (K,)
        The unit of each ratio (:func:`ftjam.failure.ratio_unit`).
    pose_index, joint : numpy.ndarray of int, shape (K,)
    wrench : numpy.ndarray, shape (K, 6)
        The constraint wrenches ``N`` (eq. 7).
    platform : numpy.ndarray, shape (K, 3)
        The platform point ``P`` of each case's pose.
    origin, rotation : numpy.ndarray, shapes (K, 3) and (K, 3, 3)
        The link frame at each case's pose (world).
    R_r : numpy.ndarray, shape (K, 3, 3)
        Eq. (9) from the design pose.
    branch : int
    link : int or str
    backup : str
        ``"R"`` or ``"P"``.
    rule : ftjam.failure.RestorationRule
        When a case counts as restored (the zero rule within the description's precision
        and the actuator band; the model's by :func:`link_cases`, exact input if omitted).
    n_active : int
        Active joints of the branch (the torque of eq. 23 needs each one's ratio).
    """

    b0: np.ndarray
    M: np.ndarray
    d: np.ndarray
    units: np.ndarray
    pose_index: np.ndarray
    joint: np.ndarray
    wrench: np.ndarray
    platform: np.ndarray
    origin: np.ndarray
    rotation: np.ndarray
    R_r: np.ndarray
    branch: int = 0
    link: object = 0
    backup: str = "R"
    rule: RestorationRule = None
    n_active: int = None

    def __post_init__(self):
        if self.rule is None:
            object.__setattr__(self, "rule", RestorationRule())
        if self.n_active is None:
            object.__setattr__(self, "n_active", len(np.unique(self.joint)))

    @property
    def floors(self):
        """The point term of the zero rule of every case, shape (K,)
        (:meth:`ftjam.failure.RestorationRule.floors` of ``|F_g|``)."""
        return self.rule.floors(np.linalg.norm(self.wrench[:, 3:], axis=1), self.backup)

    @property
    def K(self):
        """Number of failure cases."""
        return self.d.shape[0]

    def rows(self, x):
        """The rows ``B_g(x) = b0_g + M_g x`` of every case at points of the link.

        Parameters
        ----------
        x : array_like, shape (..., 3)
            Points, link frame.

        Returns
        -------
        numpy.ndarray, shape (..., K, 3)
        """
        x = np.asarray(x, dtype=float)
        return self.b0 + np.einsum("gij,...j->...gi", self.M, x)

    @property
    def unit(self):
        """``"1"``, ``"m"``, ``"1/m"`` when every case has that unit, else ``"mixed"``."""
        units = sorted(set(self.units))
        return units[0] if len(units) == 1 else "mixed"


def link_cases(
    model,
    poses,
    branch,
    link,
    joints=None,
    design_pose=None,
    backup="R",
    keep_near_singular=False,
    cond_max=COND_MAX,
    rule=None,
):
    """The failure cases of one branch over many poses, affine in the backup's point on a link.

    Equal, point by point, to :func:`ftjam.study.failure_cases` of a
    :class:`~ftjam.backups.BackupLocation` at that point of the link (tested). Poses whose
    unit-free condition number exceeds ``cond_max`` (:func:`ftjam.study.pose_conditions`,
    independent of the unit of length) are left out unless ``keep_near_singular``.

    Parameters
    ----------
    model : ParallelManipulator
    poses : array_like, shape (c_t, 6)
    branch : int
    link : int or str
        A link index (0: the base) or a named link frame of the model.
    joints : sequence of int, optional
        The jammed joints to study, active joints of the branch (all of them if omitted).
    design_pose : array_like, shape (6,), optional
        The pose ``c_0`` of eq. (9) (the model's home pose if omitted).
    backup : {"R", "P"}, optional
        Revolute or prismatic backup.
    keep_near_singular : bool, optional
    cond_max : float, optional
    rule : ftjam.failure.RestorationRule, optional
        When a case counts as restored (the model's, with the default band, if omitted).

    Returns
    -------
    LinkCases

    Examples
    --------
    >>> from ftjam.model import EXAMPLE_POSE, example_manipulator
    >>> cases = link_cases(example_manipulator(), [EXAMPLE_POSE], 0, "base")
    >>> cases.K, np.round(cases.rows([0.0, 0.0, 0.0]), 3) + 0.0
    (2, array([[ 0.   , -0.428,  0.   ],
           [ 0.409,  0.   , -0.098]]))
    """
    if not isinstance(model, ParallelManipulator):
        raise ValueError(f"model must be a ParallelManipulator, got {type(model).__name__}")
    if backup not in ("R", "P"):
        raise ValueError(f"backup must be a joint type 'R' or 'P', got {backup!r}")
    poses = check_array(poses, "poses", shape=(None, 6))
    if poses.shape[0] == 0:
        raise ValueError("poses must hold at least one pose")
    branch = check_index(branch, model.n_branches, "branch", of="branches")
    k = model.link_index(link)
    active = model.active[branch]
    joints = list(active) if joints is None else list(joints)
    if not joints or any(j not in active for j in joints) or len(set(joints)) != len(joints):
        raise ValueError(f"joints must be distinct active joints of branch {branch} {active}")
    J = model.branch_jacobians(poses)
    if not keep_near_singular:
        keep = pose_conditions(model, poses, [branch], J) <= cond_max
        if not keep.any():
            raise ValueError(f"poses: every pose is nearly singular (cond_max = {cond_max:g})")
        index, poses, J = np.flatnonzero(keep), poses[keep], J[keep]
    else:
        index = np.arange(poses.shape[0])
    design_pose = model.home_pose if design_pose is None else design_pose
    o, R = model.link_frame(poses, link, branch)
    _, R0 = model.link_frame(check_array(design_pose, "design_pose", shape=(6,)), link, branch)
    Rr = np.broadcast_to(np.eye(3), R.shape).copy() if k == 0 else R @ R0.T
    P = model.platform_origin(poses)
    parts = []
    for j in joints:
        N, d = batched_constraint_wrenches(J[:, branch], j)
        n, F = N[:, :3], N[:, 3:]
        if backup == "P":
            b0 = np.einsum("mij,mi->mj", Rr, F)
            M = np.zeros((N.shape[0], 3, 3))
        else:
            b0 = np.einsum("mij,mi->mj", Rr, n + np.cross(P - o, F))
            M = np.swapaxes(Rr, -1, -2) @ _skew(F) @ R
        unit = ratio_unit(model.joint_types[branch][j], backup)
        parts.append((b0, M, d, N, j, unit))
    # cases ordered pose by pose, as in ftjam.study.failure_cases
    stack = lambda i: np.stack([p[i] for p in parts], axis=1)  # noqa: E731
    n_j = len(joints)
    rep = lambda a: np.repeat(a, n_j, axis=0)  # noqa: E731
    return LinkCases(
        b0=stack(0).reshape(-1, 3),
        M=stack(1).reshape(-1, 3, 3),
        d=stack(2).reshape(-1),
        units=np.tile(np.array([p[5] for p in parts], dtype=object), len(index)),
        pose_index=np.repeat(index, n_j),
        joint=np.tile(np.array(joints), len(index)),
        wrench=stack(3).reshape(-1, 6),
        platform=rep(P),
        origin=rep(o),
        rotation=rep(R),
        R_r=rep(Rr),
        branch=branch,
        link=link,
        backup=backup,
        rule=RestorationRule.for_model(model) if rule is None else rule,
        n_active=len(active),  # a subset of the jams cannot give the torque of eq. (23)
    )


def _skew(F):
    """Batched ``[F]x``: (M, 3) -> (M, 3, 3)."""
    Z = np.zeros(F.shape[0])
    x, y, z = F.T
    return np.stack([np.stack([Z, -z, y], -1), np.stack([z, Z, -x], -1),
                     np.stack([-y, x, Z], -1)], axis=-2)  # fmt: skip


# ------------------------------------------------------------------------------------------
# Objectives
# ------------------------------------------------------------------------------------------


def _log_terms(cases, B, s):
    """``log|B_g s| - log d_g``, clipped where the zero rule says the ratio is 0 (finite).

    The zero rule of the study (:class:`ftjam.failure.RestorationRule`): a row counts as zero
    when no axis gets past the input's precision, a ratio when
    ``|B_g s| <= theta |B_g| |s| + floor_g |s|``. Returns the terms, ``B s`` and the mask of
    zero ratios.
    """
    r = B @ s
    norms = np.linalg.norm(B, axis=-1)
    ns = float(np.linalg.norm(s))
    scale = max(1.0, float(norms.max()))
    floors = cases.floors
    zero = cases.rule.zero_rows(B, floors) | cases.rule.zero_ratios(np.abs(r), norms * ns,
                                                                    floors * ns)  # fmt: skip
    floor = TOL * ns * np.maximum(norms, TOL * scale)
    return np.log(np.maximum(np.abs(r), floor)) - np.log(cases.d), r, zero


def log_ratio_sum(cases, x, s):
    r"""The product objective ``Phi(x, s) = sum_g log(|B_g(x) s| / d_g)`` (eqs. 12, 16, 20).

    .. math::

        \Phi(\mathbf{x}, \mathbf{s}) = \sum_g \log\frac{|B_g(\mathbf{x})\,\mathbf{s}|}{d_g}
        - K\log\|\mathbf{s}\|

    (the last term makes it depend on the direction of ``s`` only). A ratio below ``TOL`` of
    its row's norm counts as exactly zero: ``Phi = -inf``.

    Parameters
    ----------
    cases : LinkCases
    x : array_like, shape (3,)
        The point, link frame.
    s : array_like, shape (3,)
        A nonzero axis, design frame.

    Returns
    -------
    float
    """
    x = check_array(x, "x", shape=(3,))
    s = check_array(s, "s", shape=(3,))
    ns = float(np.linalg.norm(s))
    if ns <= TOL:
        raise ValueError("s must be a nonzero axis")
    B = cases.rows(x)
    terms, _, zero = _log_terms(cases, B, s)
    if zero.any():
        return -np.inf
    return float(terms.sum() - cases.K * np.log(ns))


def log_ratio_sum_gradient(cases, x, s):
    r"""The closed-form gradient of :func:`log_ratio_sum` in the point and in the axis.

    .. math::

        \frac{\partial\Phi}{\partial\mathbf{x}} = \sum_g \frac{M_g^T\mathbf{s}}
        {B_g(\mathbf{x})\,\mathbf{s}},\qquad
        \frac{\partial\Phi}{\partial\mathbf{s}} = \sum_g \frac{B_g(\mathbf{x})^T}
        {B_g(\mathbf{x})\,\mathbf{s}} - K\frac{\mathbf{s}}{\|\mathbf{s}\|^2}

    Parameters
    ----------
    cases : LinkCases
    x, s : array_like, shape (3,)

    Returns
    -------
    grad_x, grad_s : numpy.ndarray, shape (3,)
    """
    x = check_array(x, "x", shape=(3,))
    s = check_array(s, "s", shape=(3,))
    return _gradient(cases, x, s)


def _gradient(cases, x, s):
    B = cases.rows(x)
    _, r, zero = _log_terms(cases, B, s)
    inv = np.where(zero, 0.0, 1.0 / np.where(zero, 1.0, r))
    gx = np.einsum("g,gij,i->j", inv, cases.M, s)
    gs = inv @ B - cases.K * s / float(s @ s)
    return gx, gs


def best_axis_at(cases, x):
    """The best axis at one point for the product objective, certified (branch and bound).

    :func:`ftjam.methods.global_max_method` on the rows ``B_g(x)``.

    Parameters
    ----------
    cases : LinkCases
    x : array_like, shape (3,)

    Returns
    -------
    ftjam.methods.MethodResult or None
        ``None`` when a row is zero at ``x`` within the input's precision (a case no axis
        restores there).
    """
    B = cases.rows(check_array(x, "x", shape=(3,)))
    if np.any(cases.rule.zero_rows(B, cases.floors)):
        return None
    return global_max_method(B, cases.d)


def paper_score_at(cases, x):
    """The paper's measure at one point: ``log w_opt`` of eq. (20) at ``s_opt`` (eq. 18).

    Parameters
    ----------
    cases : LinkCases
    x : array_like, shape (3,)

    Returns
    -------
    log_w_opt : float
        ``-inf`` when some case is unrestorable (``f = 0``: a zero row, or a zero ratio at
        ``s_opt``, within the input's precision).
    s_opt : numpy.ndarray, shape (3,) or None
    """
    B = cases.rows(check_array(x, "x", shape=(3,)))
    floors = cases.floors
    if np.any(cases.rule.zero_rows(B, floors)):
        return -np.inf, None
    with warnings.catch_warnings():  # a location that restores nothing scores -inf
        warnings.simplefilter("ignore", UserWarning)
        res = combine(B, cases.d)
    if np.any(cases.rule.zero_ratios(np.abs(B @ res.s_opt), np.linalg.norm(B, axis=1), floors)):
        return -np.inf, res.s_opt
    return float(res.log_w_opt), res.s_opt


def classes_at(cases, x, s):
    """The class of every case with the backup at a point and axis (restored, marginal, ...).

    :meth:`ftjam.failure.RestorationRule.classify` of the ratios ``|B_g(x) s| / d_g``, the zero
    rule applied.

    Parameters
    ----------
    cases : LinkCases
    x : array_like, shape (3,)
        The point, link frame.
    s : array_like, shape (3,) or None
        A unit axis, design frame (``None``: every case is unrestorable).

    Returns
    -------
    numpy.ndarray of int, shape (K,)
        Codes of :data:`ftjam.failure.CASE_CLASSES`.
    """
    f = ratios_at(cases, x, s)
    return cases.rule.classify(f, cases.units, cases.pose_index, cases.n_active)


def ratios_at(cases, x, s):
    """The ratio of every case with the backup at a point and axis, the zero rule applied.

    ``|B_g(x) s| / d_g`` (eq. 12 through the row of eq. 10), in each case's unit; 0 for a case
    that no axis restores at ``x`` (its row is zero within the input's precision) and for one
    whose ratio at ``s`` is zero within it.

    Parameters
    ----------
    cases : LinkCases
    x : array_like, shape (3,)
        The point, link frame.
    s : array_like, shape (3,) or None
        An axis, design frame (normalized here; ``None``: every ratio is 0).

    Returns
    -------
    numpy.ndarray, shape (K,)
    """
    if s is None:
        return np.zeros(cases.K)
    B = cases.rows(check_array(x, "x", shape=(3,)))
    s = check_array(s, "s", shape=(3,))
    s = s / np.linalg.norm(s)
    f = cases.rule.ratios(B, cases.d, cases.floors, s)
    f[cases.rule.zero_rows(B, cases.floors)] = 0.0
    return f


def single_force_optimum(cases, region):
    r"""The closed-form optimum of one failure case whose wrench is a pure force.

    .. math::

        \mathbf{x}^* = \arg\max_{\mathbf{x}\in\text{corners}}
        \operatorname{dist}(\mathbf{o} + R\mathbf{x}, \ell),\qquad
        \mathbf{s}^* \parallel R_r^T\left((\mathbf{X} - \mathbf{A})\times\mathbf{F}\right),
        \qquad f^* = \frac{\|\mathbf{F}\|\operatorname{dist}(\mathbf{A}, \ell)}{d}

    (module notes). Ties between corners go to the lexicographically largest corner.

    Parameters
    ----------
    cases : LinkCases
        One case (``K = 1``) of a revolute backup, with ``n . F = 0``.
    region : Region

    Returns
    -------
    point : numpy.ndarray, shape (3,)
        Link frame.
    axis : numpy.ndarray, shape (3,)
        Canonical sense.
    ratio : float
        Eq. (12) at the optimum.
    """
    if not isinstance(cases, LinkCases) or cases.K != 1 or cases.backup != "R":
        raise ValueError("cases must be the LinkCases of one failure case of a revolute backup")
    if not isinstance(region, Region):
        raise ValueError(f"region must be a Region, got {type(region).__name__}")
    n, F = cases.wrench[0, :3], cases.wrench[0, 3:]
    nF = float(np.linalg.norm(F))
    if nF <= TOL or abs(float(n @ F)) > TOL * nF * max(float(np.linalg.norm(n)), 1.0):
        raise ValueError("cases: the constraint wrench is not a pure force (n . F != 0)")
    u = F / nF
    X = cases.platform[0] + np.cross(F, n) / nF**2  # the point of the line nearest P
    A = cases.origin[0] + region.vertices @ cases.rotation[0].T
    perp = (A - X) - np.outer((A - X) @ u, u)
    dist = np.linalg.norm(perp, axis=1)
    tied = tied_with_best(dist)
    k = np.flatnonzero(tied)[lexicographic_largest(region.vertices[tied])]
    moment = np.cross(X - A[k], F)
    axis = canonical_axis(cases.R_r[0].T @ moment, "axis")
    return region.vertices[k].copy(), axis, float(nF * dist[k] / cases.d[0])
