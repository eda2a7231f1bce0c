"""The results of a study: one branch and location, the whole study, the ranking and the table."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ..checks import (
    rank_by_score,
)
from ..combination import CombineResult
from ..model import (
    EXAMPLE_POSE,  # noqa: F401 (the doctests' pose)
    BackupLocation,
)
from ._cases import COND_MAX, FailureCases

__all__ = [
    "LocationResult",
    "StudyResult",
    "location_table",
]


@dataclass(frozen=True, eq=False)
class LocationResult:
    """The combined backup axis of one branch at one location, and how well it serves.

    A case whose row ``B`` is zero (within ``TOL`` of the largest row) cannot be restored by
    any backup axis at this location: the constraint wrench passes through the backup's point
    as a pure force (on the example manipulator, a jam of joint 1 leaves a force along the
    forearm, so no backup on the forearm's line or at joint 2 helps). Such cases have ratio
    0 at every axis; eqs. (13)-(18) combine the other cases, and ``log w_opt = -inf``.

    Attributes
    ----------
    branch : int
    location : BackupLocation
    cases : FailureCases
    combined : CombineResult or None
        Eqs. (13)-(20) on the restorable cases (``None`` if there is none).
    restorable : numpy.ndarray of bool, shape (K,)
        Cases with a nonzero row ``B``.
    seconds : float
        Wall time to build the cases and combine them.
    """

    branch: int
    location: BackupLocation
    cases: FailureCases
    combined: CombineResult | None
    restorable: np.ndarray
    seconds: float

    @property
    def n_unrestorable(self):
        """Number of cases that no axis at this location restores."""
        return int(np.count_nonzero(~self.restorable))

    @property
    def n_restored(self):
        """Number of cases that ``s_opt`` restores: a ratio of eq. (19) above zero.

        Zero by the zero rule of :mod:`ftjam.combination` means the jammed joint stays jammed
        for the platform (no motion lost by the jam is regained); unrestorable cases count as
        not restored.
        """
        return int(np.count_nonzero(self.f_opt > 0))

    @property
    def restores_all(self):
        """Whether ``s_opt`` restores every one of the ``K`` cases (``n_restored == K``)."""
        return self.n_restored == self.cases.K

    @property
    def log_w_restored(self):
        """Sum of ``log f_opt`` over the restored cases (``-inf`` if none is restored).

        Equal to ``log_w_opt`` (eq. 20) when the location restores every case; for the others
        it is the score that orders locations restoring the same number of cases
        (:meth:`StudyResult.ranking`).
        """
        f = self.f_opt[self.f_opt > 0]
        return float(np.sum(np.log(f))) if f.size else -np.inf

    @property
    def s_opt(self):
        """Backup axis of eq. (18), in world coordinates at the design pose, shape (3,).

        ``None`` when no case is restorable.
        """
        return None if self.combined is None else self.combined.s_opt

    @cached_property
    def f_opt(self):
        """Ratios of every case at ``s_opt``, eq. (19), shape (K,); 0 for unrestorable cases."""
        f = np.zeros(self.cases.K)
        if self.combined is not None:
            f[self.restorable] = self.combined.f_opt
        return f

    @property
    def log_w_opt(self):
        """Log weight of ``s_opt``, eq. (20) (``-inf`` if a ratio is zero)."""
        if self.combined is None or not self.restorable.all():
            return -np.inf
        return self.combined.log_w_opt

    @property
    def min_f_opt(self):
        """The worst-case ratio at ``s_opt``."""
        return float(self.f_opt.min())

    @property
    def worst_case(self):
        """Index of the case with the smallest ratio at ``s_opt`` (lowest index on ties)."""
        return int(np.argmin(self.f_opt))

    @property
    def pose_ratios(self):
        """Ratios at ``s_opt`` by pose and active joint, shape (c_t, n_ia)."""
        n_ia = len(np.unique(self.cases.joint))
        return self.f_opt.reshape(-1, n_ia)

    @property
    def worst_joint(self):
        """0-based jammed joint of the worst case."""
        return int(self.cases.joint[self.worst_case])

    @property
    def worst_pose_index(self):
        """Index, among the study's poses, of the worst case's pose."""
        return int(self.cases.pose_index[self.worst_case])

    @property
    def unit(self):
        """The unit of the ratios of this branch and location, ``"1"``, ``"m"`` or ``"mixed"``.

        ``"m"`` when every jammed joint is prismatic (the Gough-Stewart's legs: each ratio is a
        lever arm, :func:`ftjam.failure.leg_force_ratio`), ``"1"`` when every one is revolute,
        ``"mixed"`` otherwise (then ``log w`` adds logarithms of lengths and of pure numbers;
        ``s_opt`` and the ranking are unaffected by the unit, see
        :func:`ftjam.failure.ratio_unit`).
        """
        units = sorted(set(self.cases.unit))
        return units[0] if len(units) == 1 else "mixed"


@dataclass(frozen=True, eq=False)
class StudyResult:
    """A design study: poses, the result of every branch and location, and the ranking.

    Attributes
    ----------
    poses : numpy.ndarray, shape (c_t, 6)
        The poses studied (without the nearly singular ones unless they were kept).
    results : dict of (int, str) to LocationResult
        Keyed by branch and location name.
    timing : dict of str to float
        Wall times in seconds (``"jacobians"``, ``"cases_and_combine"``, ``"total"``).
    near_singular : numpy.ndarray of int
        Indices, among the poses given to :func:`run_study`, of the poses whose condition
        number (:func:`pose_conditions`) exceeds ``cond_max``.
    kept_near_singular : bool
        Whether those poses were studied (``True``) or excluded (``False``, the default).
    cond_max : float
        The threshold used (:data:`COND_MAX` by default).
    model_name : str
        The manipulator's name.
    """

    poses: np.ndarray
    results: dict
    timing: dict = field(default_factory=dict)
    near_singular: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    kept_near_singular: bool = False
    cond_max: float = COND_MAX
    model_name: str = ""

    @property
    def n_excluded(self):
        """Number of nearly singular poses left out of the study."""
        return 0 if self.kept_near_singular else int(self.near_singular.size)

    @property
    def c_t(self):
        """Number of task poses."""
        return self.poses.shape[0]

    @property
    def branches(self):
        """The branches studied, in order."""
        return sorted({b for b, _ in self.results})

    def ranking(self, branch):
        """Location names of one branch, best first.

        The order: first the locations whose ``s_opt`` restores every case
        (:attr:`LocationResult.restores_all`), by ``log w_opt`` of eq. (20); then the others, by
        the number of cases they restore (more first) and, among equal numbers, by
        :attr:`LocationResult.log_w_restored`. Scores within the tie tolerance count as equal
        and are ordered by name (the tie rule of :func:`ftjam.checks.rank_by_score`), so that
        rounding noise and the order the locations were given in cannot reorder them;
        :meth:`ties` lists the tied groups and :meth:`restores_all` says whether the first
        location restores every case.

        Parameters
        ----------
        branch : int
            0-based branch that was studied.
        """
        return self._ranked(branch)[0]

    def ties(self, branch):
        """The groups of locations of one branch that are tied in :meth:`ranking`, best first.

        Parameters
        ----------
        branch : int
            0-based branch that was studied.

        Returns
        -------
        list of tuple of str
            Only the groups of two or more locations (the same number of restored cases and
            scores within the tolerance).
        """
        return [g for g in self._ranked(branch)[1] if len(g) > 1]

    def _items(self, branch):
        items = [(name, r) for (b, name), r in self.results.items() if b == branch]
        if not items:
            raise ValueError(f"branch = {branch!r} was not studied")
        return items

    def _ranked(self, branch):
        strata = {}
        for name, r in self._items(branch):
            strata.setdefault((r.restores_all, r.n_restored), []).append((name, r))
        order, groups = [], []
        for key in sorted(strata, reverse=True):  # restoring every case first, then by count
            items = strata[key]
            o, g = rank_by_score([n for n, _ in items], [r.log_w_restored for _, r in items])
            order += o
            groups += g
        return order, groups

    def restoring_locations(self, branch):
        """The locations of one branch whose ``s_opt`` restores every case, best first.

        Parameters
        ----------
        branch : int
            0-based branch that was studied.

        Returns
        -------
        list of str
            Empty when no location studied restores every case of the branch.
        """
        return [n for n in self.ranking(branch) if self.results[branch, n].restores_all]

    def restores_all(self, branch):
        """Whether some location of one branch restores every case (its best location does).

        Parameters
        ----------
        branch : int
            0-based branch that was studied.
        """
        return bool(self.restoring_locations(branch))

    def best_location(self, branch):
        """The first location of :meth:`ranking` (among tied locations, the first by name).

        It restores every case whenever some location does; :meth:`restores_all` says whether
        it does.

        Parameters
        ----------
        branch : int
            0-based branch that was studied.
        """
        return self.ranking(branch)[0]

    def to_dict(self):
        """A JSON-ready summary (``-inf`` log weights become ``None``)."""
        rows = []
        for (b, name), r in self.results.items():
            rows.append(
                {
                    "branch": b,
                    "location": name,
                    "link": r.location.link,
                    "K": r.cases.K,
                    "unit": r.unit,
                    "s_opt": None if r.s_opt is None else [float(x) for x in r.s_opt],
                    "log_w_opt": _finite_or_none(r.log_w_opt),
                    "min_f_opt": r.min_f_opt,
                    "degenerate": None if r.combined is None else bool(r.combined.degenerate),
                    "unrestorable_cases": r.n_unrestorable,
                    "n_restored": r.n_restored,
                    "restores_all": r.restores_all,
                    "worst_case": {
                        "joint": r.worst_joint,
                        "pose": [float(x) for x in self.poses[r.worst_pose_index]],
                        "f_opt": r.min_f_opt,
                    },
                    "seconds": r.seconds,
                    "pruning": _pruning_summary(r),
                }
            )
        return {
            "model": self.model_name,
            "c_t": self.c_t,
            "near_singular": {
                "cond_max": self.cond_max,
                "count": int(self.near_singular.size),
                "excluded": self.n_excluded,
                "kept": bool(self.kept_near_singular),
                "pose_indices": [int(m) for m in self.near_singular],
            },
            "results": rows,
            "best_location": {str(b): self.best_location(b) for b in self.branches},
            "restores_all": {str(b): self.restores_all(b) for b in self.branches},
            "ranking": {str(b): self.ranking(b) for b in self.branches},
            "ties": {str(b): [list(g) for g in self.ties(b)] for b in self.branches},
            "timing": dict(self.timing),
        }


def _pruning_summary(r):
    """What the combination of one (branch, location) pair evaluated, for the study's JSON.

    Parameters
    ----------
    r : LocationResult

    Returns
    -------
    dict
        ``method`` (``"full"``, ``"pruned"`` or ``None`` without a restorable case),
        ``candidates`` (the restorable cases, each a candidate axis), ``kept_by_pruning``
        (candidates the pruning evaluated exactly), ``kept`` (all evaluated exactly, with those
        the robust realignment's order needed), ``fragile`` (whether the realignment was
        fragile), ``terms`` (ratios ``f_{g,k}`` evaluated, bounds included; ``candidates**2``
        on the full path), ``terms_per_candidate`` and ``seconds`` (the pair's wall time,
        cases and combination).
    """
    c = r.combined
    stats = {} if c is None else c.pruning
    K = 0 if c is None else int(c.K)
    return {
        "method": None if c is None else c.method,
        "candidates": K,
        "kept_by_pruning": int(stats.get("kept_by_pruning", stats.get("kept", 0))),
        "kept": int(stats.get("kept", 0)),
        "fragile": c is not None and bool(c.fragile),
        "terms": int(stats.get("terms", 0)),
        "terms_per_candidate": stats.get("terms", 0) / max(K, 1),
        "seconds": r.seconds,
    }


def location_table(study, branch):
    """The ranking of one branch's backup locations as a text table, best first.

    One row per location, in the order of :meth:`StudyResult.ranking`: its rank (``2=`` marks
    locations tied by the tie rule, ordered by name), how many of the ``K`` cases its
    ``s_opt`` restores, ``log w_opt / K`` (eq. 20 per case), the worst ratio ``min f_opt``,
    the unit of the ratios and the number of cases no axis at the location restores. A last
    line says so when no location restores every case of the branch.

    Parameters
    ----------
    study : StudyResult
        A study (:func:`run_study`).
    branch : int
        0-based branch that was studied.

    Returns
    -------
    str

    Examples
    --------
    >>> from ftjam.model import LOCATION_A
    >>> from ftjam.study import run_study
    >>> study = run_study([EXAMPLE_POSE], locations=[LOCATION_A])
    >>> print(location_table(study, 0))
    rank  location          restored   log w_opt/K   min f_opt   unit   unrestorable cases
    1     A                      2/2        +0.052      0.9150   1          0
    """
    if not isinstance(study, StudyResult):
        raise ValueError(f"study must be a StudyResult, got {type(study).__name__}")
    order, groups = study._ranked(branch)
    rank = {}
    for g in groups:
        first = 1 + len(rank)
        for name in g:
            rank[name] = f"{first}=" if len(g) > 1 else f"{first}"
    lines = [
        "rank  location          restored   log w_opt/K   min f_opt   unit   unrestorable cases"
    ]
    for name in order:
        r = study.results[branch, name]
        score = r.log_w_opt / r.cases.K
        score = "-inf" if not np.isfinite(score) else f"{score:+.3f}"
        restored = f"{r.n_restored}/{r.cases.K}"
        lines.append(
            f"{rank[name]:5s} {name:16s} {restored:>9s}  {score:>12s}   {r.min_f_opt:9.4f}   "
            f"{r.unit:4s}   {r.n_unrestorable:5d}"
        )
    if not study.restores_all(branch):
        lines.append(f"no location restores every case of branch {branch}")
    return "\n".join(lines)


def _finite_or_none(x):
    x = float(x)
    return x if math.isfinite(x) else None
