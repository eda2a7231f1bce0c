"""Two jams at once: the pair cases of two jammed joints and their backups (notes: the package's
:func:`across_pair` and :func:`branch_pair`)."""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..checks import check_index, rank_by_score
from ..failure import (
    MARGINAL,
    RESTORED,
    UNRESTORABLE,
    batched_backup_rows,
    batched_constraint_wrenches,
    batched_jam_wrenches,
    class_counts,
    jam_pair_matrix,
)
from ..regions import UNIT_EXPONENTS
from ._results import format_number

__all__ = [
    "JAM_COUNTS",
    "PAIR_MAX_CELLS",
    "PairResult",
    "joint_pairs",
    "location_pairs",
    "pair_unit",
    "across_pair",
    "branch_pair",
    "rank_pairs",
]

#: The numbers of jams at once the study handles (``study --jams``).
JAM_COUNTS = (1, 2)

_SKEW = np.array([[0.0, 1.0], [-1.0, 0.0]])


def pair_unit(exponent):
    """The unit of a ratio whose exponent of length is ``exponent``: ``"1"``, ``"m^2"``, ...

    Parameters
    ----------
    exponent : int

    Returns
    -------
    str

    Examples
    --------
    >>> pair_unit(0), pair_unit(1), pair_unit(2), pair_unit(-1)
    ('1', 'm', 'm^2', '1/m')
    """
    e = int(exponent)
    if e == 0:
        return "1"
    power = "" if abs(e) == 1 else f"^{abs(e)}"
    return f"m{power}" if e > 0 else f"1/m{power}"


def _exponent(jammed_types, backup_types):
    """Length exponent of a ratio of determinants: a prismatic jammed column adds 1, a slider -1."""
    return sum(t == "P" for t in jammed_types) - sum(t == "P" for t in backup_types)


def joint_pairs(model, branches=None):
    """Every pair of active joints of the studied branches, in one branch and across.

    Parameters
    ----------
    model : ParallelManipulator
    branches : sequence of int, optional
        Every branch if omitted.

    Returns
    -------
    list of tuple of (int, int)
        ``((b1, j1), (b2, j2))`` with ``(b1, j1) < (b2, j2)``, 0-based.

    Examples
    --------
    >>> from ftjam.model import example_manipulator
    >>> joint_pairs(example_manipulator(), [0, 1])[:3]
    [((0, 0), (0, 2)), ((0, 0), (1, 0)), ((0, 0), (1, 2))]
    """
    branches = range(model.n_branches) if branches is None else branches
    jams = [(b, j) for b in sorted(branches) for j in model.active[b]]
    return list(itertools.combinations(jams, 2))


def location_pairs(locations):
    """Unordered pairs of locations for two backups in one branch, the same one twice included.

    Parameters
    ----------
    locations : sequence of BackupLocation

    Returns
    -------
    list of tuple of (BackupLocation, BackupLocation)

    Examples
    --------
    >>> from ftjam.model import default_backup_locations
    >>> [(a.name, b.name) for a, b in location_pairs(default_backup_locations()[:2])]
    [('A', 'A'), ('A', 'base_mid'), ('base_mid', 'base_mid')]
    """
    return list(itertools.combinations_with_replacement(list(locations), 2))


@dataclass(frozen=True, eq=False)
class PairResult:
    """The pair cases of two jammed joints at one pair of backup locations, at the chosen axes.

    Attributes
    ----------
    jams : tuple of (int, int)
        ``((b1, j1), (b2, j2))``, 0-based branches and joints.
    locations : tuple of str
        The backups' locations, in the order of ``jams`` (one branch: the pair's order).
    types : tuple of str
        The backups' joint types.
    axes : tuple of numpy.ndarray or None
        The backups' axes ``(s_1, s_2)`` (world frame at the design pose), None where no case
        is restorable.
    f : numpy.ndarray, shape (c_t,)
        The pair's ratio at every pose at those axes, the zero rule applied.
    zero : numpy.ndarray of bool, shape (c_t,)
        The cases that no axes restore at these locations.
    speed, torque : numpy.ndarray, shape (c_t,)
        Unit-free speed and torque ratios (``inf`` where not restored).
    exponent : int
        The ratio's exponent of length (its unit, :func:`pair_unit`).
    length : float
        The length that makes the ratios unit-free.
    max_speed_ratio, max_torque_ratio : float
        The actuator band.
    bound : float or None
        For a pair in one branch, the upper bound of ``log w`` over every pair of axes of the
        combination's branch and bound (:func:`ftjam.combination.combine_pair`).
    certified : bool or None
        For a pair in one branch, whether that bound closed to the search's gap.
    """

    jams: tuple
    locations: tuple
    types: tuple
    axes: tuple | None
    f: np.ndarray
    zero: np.ndarray
    speed: np.ndarray
    torque: np.ndarray
    exponent: int
    length: float
    max_speed_ratio: float
    max_torque_ratio: float
    bound: float | None = None
    certified: bool | None = None

    @property
    def across(self):
        """Whether the two jams are in different branches."""
        return self.jams[0][0] != self.jams[1][0]

    @property
    def name(self):
        """The location pair, ``"A+B"``."""
        return "+".join(self.locations)

    @property
    def K(self):
        """Number of pair cases (poses)."""
        return self.f.shape[0]

    @property
    def unit(self):
        """The unit of the ratios, str (see pair_unit)."""
        return pair_unit(self.exponent)

    @cached_property
    def classes(self):
        """The class of every pair case, shape (c_t,) of int.

        Codes of :data:`ftjam.failure.CASE_CLASSES`.
        """
        band = (self.speed <= self.max_speed_ratio) & (self.torque <= self.max_torque_ratio)
        return np.where(self.f > 0, np.where(band, RESTORED, MARGINAL), UNRESTORABLE)

    @property
    def n_restored(self):
        """Cases restored within the actuator band."""
        return class_counts(self.classes)["n_restored"]

    @property
    def n_marginal(self):
        """Cases restored outside the band."""
        return class_counts(self.classes)["n_marginal"]

    @property
    def n_unrestorable(self):
        """Cases with ratio zero."""
        return class_counts(self.classes)["n_unrestorable"]

    @property
    def n_zero(self):
        """Cases that no axes restore at these locations."""
        return int(np.count_nonzero(self.zero))

    @property
    def n_restored_paper(self):
        """Cases with ``f > 0`` (restored or marginal)."""
        return self.n_restored + self.n_marginal

    @property
    def restores_all(self):
        """Whether every pair case is restored within the band."""
        return self.n_restored == self.K

    @property
    def log_w(self):
        """``sum log f`` over the cases (``-inf`` if one is zero), in the ratios' unit."""
        return float(np.sum(np.log(self.f))) if np.all(self.f > 0) else -math.inf

    @property
    def unit_free_f(self):
        """The ratios divided by ``L^e``."""
        return self.f / self.length**self.exponent

    @property
    def score(self):
        """The ranking's unit-free score, ``sum log(f / L^e)`` over the cases with ``f > 0``."""
        f = self.unit_free_f[self.f > 0]
        return float(np.sum(np.log(f))) if f.size else -math.inf

    def to_dict(self):
        """A JSON-ready row (no negative zeros; ``-inf`` as None)."""
        ok = self.f > 0

        def num(x):
            x = float(x)
            return x + 0.0 if math.isfinite(x) else None

        return {
            "jams": [list(j) for j in self.jams],
            "across": self.across,
            "locations": list(self.locations),
            "types": list(self.types),
            "axes": None if self.axes is None else [[num(x) for x in s] for s in self.axes],
            "unit": self.unit,
            "K": self.K,
            "n_restored": self.n_restored,
            "n_marginal": self.n_marginal,
            "n_unrestorable": self.n_unrestorable,
            "zero_cases": self.n_zero,
            "restores_all": self.restores_all,
            "log_w": num(self.log_w),
            "score_unit_free": num(self.score),
            "min_f": num(self.f.min()),
            "max_speed_ratio": num(self.speed[ok].max()) if ok.any() else None,
            "max_torque_ratio": num(self.torque[ok].max()) if ok.any() else None,
            "bound": None if self.bound is None else num(self.bound),
            "certified": self.certified,
        }

    def axes_text(self):
        """The two axes as ``[+x, +y, +z] [+x, +y, +z]`` (``[none]`` without axes)."""
        if self.axes is None:
            return "[none]"
        return " ".join(
            "[" + ", ".join(format_number(x, "+.3f") for x in s) + "]" for s in self.axes
        )


def across_pair(r1, a1, r2, a2):
    r"""The pair cases of two jams in different branches from the two single studies.

    The rows of ``J_a^{-1}`` of one branch depend on that branch alone, so each branch's rows
    change on their own and the ratio of determinants is the product of the two single ratios
    of eq. (12):

    .. math::

        f_{12}(\mathbf{s}_1, \mathbf{s}_2) = f_1(\mathbf{s}_1)\, f_2(\mathbf{s}_2).

    Over every pair of jams of branches ``b1`` and ``b2`` at the ``c_t`` poses (``n_1 n_2 c_t``
    pair cases, ``n_i`` the active joints of branch ``i``) the log weight of eq. (16) separates,

    .. math::

        \log w_{12}(\mathbf{s}_1, \mathbf{s}_2) = n_2 \log w_1(\mathbf{s}_1)
        + n_1 \log w_2(\mathbf{s}_2),

    so the axes that maximize it are each branch's own single-jam optimum: the combination of
    eqs. (13)-(20) of the pairs is the single study's, and a pair across branches uses each
    branch's ``s_opt`` at its location. A pair case is restored when both of its single cases
    are (each backup serves its own branch: its speed and torque ratios are the single case's),
    and its class is the lower of theirs.

    Parameters
    ----------
    r1, r2 : LocationResult
        The single studies of the two branches at the two locations (the same poses).
    a1, a2 : int
        The jammed joints' indices among their branch's active joints.

    Returns
    -------
    PairResult
    """
    if r1.branch == r2.branch:
        raise ValueError(f"r1 and r2 must be of different branches, both are of {r1.branch}")
    if r1.cases.K // r1.cases.n_active != r2.cases.K // r2.cases.n_active:
        raise ValueError("r1 and r2 must be studies of the same poses")

    def column(x, r, a):
        return np.asarray(x).reshape(-1, r.cases.n_active)[:, a]

    f = column(r1.f_opt, r1, a1) * column(r2.f_opt, r2, a2)
    zero = ~column(r1.restorable, r1, a1) | ~column(r2.restorable, r2, a2)
    speed = np.maximum(column(r1.speed_ratios, r1, a1), column(r2.speed_ratios, r2, a2))
    torque = np.maximum(column(r1.torque_ratios, r1, a1), column(r2.torque_ratios, r2, a2))
    speed = np.where(f > 0, speed, np.inf)
    torque = np.where(f > 0, torque, np.inf)
    j1 = int(column(r1.cases.joint, r1, a1)[0])
    j2 = int(column(r2.cases.joint, r2, a2)[0])
    t1 = str(column(r1.cases.jammed_type, r1, a1)[0])
    t2 = str(column(r2.cases.jammed_type, r2, a2)[0])
    types = (getattr(r1.location, "type", "R"), getattr(r2.location, "type", "R"))
    axes = None if r1.s_opt is None or r2.s_opt is None else (r1.s_opt, r2.s_opt)
    rule = r1.rule
    return PairResult(
        jams=((r1.branch, j1), (r2.branch, j2)),
        locations=(r1.location.name, r2.location.name),
        types=types,
        axes=axes,
        f=f,
        zero=zero,
        speed=speed,
        torque=torque,
        exponent=_exponent((t1, t2), types),
        length=rule.length,
        max_speed_ratio=rule.max_speed_ratio,
        max_torque_ratio=rule.max_torque_ratio,
    )


def _pair_rows(N, p, R, backup):
    """``B_k`` (P, k, 3): the backup rows of eq. (10) of every column of ``N`` (P, 6, k)."""
    return np.stack(
        [batched_backup_rows(N[:, :, i], p, R, backup) for i in range(N.shape[2])], axis=1
    )


def branch_pair(
    model, poses, branch, joints, locations, rule, J=None, design_pose=None, max_cells=None
):
    r"""The pair cases of two jams in one branch, two backups there, combined over the poses.

    With the constraint wrenches ``N`` (6 x 2, orthonormal) of the branch without both jammed
    columns, the ratio of determinants is

    .. math::

        f = \frac{|\det(N^T C_r)|}{|\det(N^T C_j)|}
          = \frac{|\mathbf{s}_1^T M\, \mathbf{s}_2|}{|\det(N^T C_j)|},\qquad
        N^T C_r = [B_1 \mathbf{s}_1,\ B_2 \mathbf{s}_2]

    with the backup rows ``B_k = N^T C(p_k) R_k`` (2 x 3: eqs. 9-10 for each column of ``N``)
    and ``M`` of :func:`ftjam.failure.jam_pair_matrix`; not the product of the two single
    ratios. The two axes over the poses are :func:`ftjam.combination.combine_pair`'s.

    **The same location twice.** A pair of locations is unordered (swapping the backups swaps
    the columns of ``C_r``: the same ``|det|``), and one location may serve both backups: two
    revolute joints through one point of one link with different axes are a universal joint,
    two sliders at one point a cross-slide, both buildable. ``M`` is then antisymmetric and
    the ratio is zero for ``s_1 = s_2`` (the two columns coincide), which the combination
    avoids.

    **The zero rule for two columns** (:class:`ftjam.failure.RestorationRule`). Each backup
    column ``u_k = B_k s_k`` may move, within the input's precision, by at most ``e_k = theta
    |B_k| + lambda delta |F|`` (the single rule's bound, ``|F|`` the largest force of a unit wrench
    of ``N``; no ``delta`` term for a slider), and a 2 x 2 determinant by at most ``e_1 |u_2| +
    e_2 |u_1| + e_1 e_2``: a ratio below that is zero. A location pair restores no case of a
    pose (a *zero case*) when even the largest determinant over all axes, ``sigma_max(M)``,
    lies within ``e_1 |B_2| + e_2 |B_1| + e_1 e_2``.

    **The actuator band of two backups.** ``N^T xdot`` is the same through both sets of
    columns, so the backups' rates are ``qdot_r = H qdot_j`` with ``H = (N^T C_r)^{-1} N^T
    C_j``: the speed ratio is ``|H|_inf`` (unit-free: entry ``(k, l)`` times ``L^e`` of its
    unit). A branch that transmits the same wrench has each backup carry ``tau_r = sum_a
    (iJ^{-1})_a c_r tau_a`` over the branch's active joints ``a`` (eq. 23), whose coefficients
    are the single ratios of the cases "``a`` jams" at that backup: the torque ratio is the
    larger of the two backups' single torque ratios.

    Parameters
    ----------
    model : ParallelManipulator
    poses : array_like, shape (c_t, 6)
    branch : int
    joints : tuple of int
        Two distinct active joints of the branch, 0-based.
    locations : tuple of BackupLocation
        The two backups' locations (the same one twice allowed, module notes).
    rule : ftjam.failure.RestorationRule
    J : array_like, shape (c_t, n_branches, 6, 6), optional
        The branch Jacobians of the poses.
    design_pose : array_like, shape (6,), optional
    max_cells : int, optional
        The budget of the branch and bound of :func:`ftjam.combination.combine_pair`
        (:data:`PAIR_MAX_CELLS` if omitted; about ``4 * 10**5`` certifies the axes of the
        paper's example within the search's gap at ten poses).

    Returns
    -------
    PairResult
    """
    branch = check_index(branch, model.n_branches, "branch", of="branches")
    j1, j2 = (int(j) for j in joints)
    if j1 == j2 or j1 not in model.active[branch] or j2 not in model.active[branch]:
        raise ValueError(
            f"joints must be two distinct active joints of branch {branch} "
            f"(active: {list(model.active[branch])}), got {list(joints)}"
        )
    poses = np.asarray(poses, dtype=float)
    J = model.branch_jacobians(poses) if J is None else np.asarray(J, dtype=float)
    Jb = J[:, branch]
    N = batched_jam_wrenches(Jb, (j1, j2))  # orthonormal: B_k's norms are the wrenches'
    Nj = np.einsum("pik,pil->pkl", N, Jb[:, :, [j1, j2]])
    d = np.abs(np.linalg.det(Nj))
    geometry = [loc.p_r_and_R_r(model, poses, design_pose, branch) for loc in locations]
    types = tuple(getattr(loc, "type", "R") for loc in locations)
    (p1, R1), (p2, R2) = geometry
    M = jam_pair_matrix(N, p1, p2, R1, R2, backups=types)
    B = [_pair_rows(N, p, R, t) for (p, R), t in zip(geometry, types, strict=True)]
    force = np.linalg.norm(N[:, 3:, :], ord=2, axis=(1, 2))
    e = [
        rule.angle * np.linalg.norm(Bk, ord=2, axis=(1, 2)) + rule.floors(force, t)
        for Bk, t in zip(B, types, strict=True)
    ]
    Bn = [np.linalg.norm(Bk, ord=2, axis=(1, 2)) for Bk in B]
    top = np.linalg.norm(M, ord=2, axis=(1, 2))
    zero = top <= e[0] * Bn[1] + e[1] * Bn[0] + e[0] * e[1]
    jammed = tuple(model.joint_types[branch][j] for j in (j1, j2))
    exponent = _exponent(jammed, types)
    c_t = poses.shape[0]
    f = np.zeros(c_t)
    speed = np.full(c_t, np.inf)
    torque = np.full(c_t, np.inf)
    axes, bound, certified = None, None, None
    if not zero.all():
        cells = PAIR_MAX_CELLS if max_cells is None else max_cells
        s1, s2, bound, certified = _combined_axes(M[~zero], d[~zero], cells)
        axes = (s1, s2)
        u = [np.einsum("pki,i->pk", Bk, s) for Bk, s in zip(B, axes, strict=True)]
        det = np.abs(np.einsum("pi,pj,ij->p", u[0], u[1], _SKEW))
        nu = [np.linalg.norm(uk, axis=1) for uk in u]
        small = det <= e[0] * nu[1] + e[1] * nu[0] + e[0] * e[1]
        f = np.where(zero | small, 0.0, det / d)
        ok = f > 0
        if ok.any():
            Nr = np.stack(u, axis=2)[ok]  # N^T C_r, columns the backups'
            H = np.linalg.solve(Nr, Nj[ok])
            # entry (k, l): the exponent of L that makes backup k's rate over joint l's unit-free
            scale = np.array([_unit_row(jammed, t) for t in types], dtype=float)
            Ht = np.abs(H) * rule.length**scale
            speed[ok] = Ht.sum(axis=2).max(axis=1)
            torque[ok] = np.max(
                [
                    _torque(
                        model,
                        Jb[ok],
                        branch,
                        p[ok],
                        None if R is None else R[ok],
                        t,
                        s,
                        rule.length,
                    )  # fmt: skip
                    for (p, R), t, s in zip(geometry, types, axes, strict=True)
                ],
                axis=0,
            )
    return PairResult(
        jams=((branch, j1), (branch, j2)),
        locations=tuple(loc.name for loc in locations),
        types=types,
        axes=axes,
        f=f,
        zero=zero,
        speed=speed,
        torque=torque,
        exponent=exponent,
        length=rule.length,
        max_speed_ratio=rule.max_speed_ratio,
        max_torque_ratio=rule.max_torque_ratio,
        bound=bound,
        certified=certified,
    )


def _unit_row(jammed, backup):
    """Length exponents of a backup's rate over each jammed joint's rate (the ratio's unit)."""
    return [UNIT_EXPONENTS["m" if t == "P" else "1"] - (backup == "P") for t in jammed]


def _torque(model, Jb, branch, p, R, backup, s, length):
    """A backup's torque ratio of eq. (23): the sum of the branch's single unit-free ratios."""
    total = np.zeros(Jb.shape[0])
    for a in model.active[branch]:
        Na, da = batched_constraint_wrenches(Jb, a)
        row = batched_backup_rows(Na, p, R, backup)
        jam = model.joint_types[branch][a]
        total += np.abs(row @ s) / da / length ** _exponent((jam,), (backup,))
    return total


#: Pairs of caps that the branch and bound of :func:`ftjam.combination.combine_pair` may bound
#: for one pair of locations of the study (a budget of time: a search that reaches it returns
#: its axes, its bound and ``certified`` false, which the study reports).
PAIR_MAX_CELLS = 20_000


def _combined_axes(M, d, max_cells):
    """The pair of axes of :func:`ftjam.combination.combine_pair` over the cases, its bound and
    whether it is certified."""
    from ..combination import combine_pair

    out = combine_pair(M, d, max_cells=max_cells)
    return out.s1, out.s2, float(out.bound), bool(out.certified)


def rank_pairs(results):
    """The location pairs of one pair of jams, best first, by the study's ranking rule.

    By the cases restored within the band, then restored or marginal, then the unit-free score
    (ties within the tolerance by name, :func:`ftjam.checks.rank_by_score`).

    Parameters
    ----------
    results : sequence of PairResult

    Returns
    -------
    list of PairResult
    """
    strata = {}
    for r in results:
        strata.setdefault((r.n_restored, r.n_restored_paper), []).append(r)
    order = []
    for key in sorted(strata, reverse=True):
        items = {r.name: r for r in strata[key]}
        names, _ = rank_by_score(list(items), [r.score for r in items.values()])
        order += [items[n] for n in names]
    return order
