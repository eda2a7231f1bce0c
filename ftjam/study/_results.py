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
from ..failure import (
    RestorationRule,
    class_counts,
    torque_ratios,
    unit_free_ratios,
)
from ..model import (
    EXAMPLE_POSE,  # noqa: F401 (the doctests' pose)
    BackupLocation,
)
from ..regions import unit_free_log_w
from ._cases import COND_MAX, FailureCases

__all__ = [
    "LocationResult",
    "StudyResult",
    "SCORE_HEADER",
    "location_table",
    "format_number",
]


@dataclass(frozen=True, eq=False)
class LocationResult:
    """The combined backup axis of one branch at one location, and how well it serves.

    A case whose row ``B`` is zero within the input's precision (the zero rule of
    :class:`ftjam.failure.RestorationRule`) cannot be restored by any backup axis at this
    location: the constraint wrench passes through the backup's point as a pure force (on the
    example manipulator, a jam of joint 1 leaves a force along the forearm, so no backup on the
    forearm's line or at joint 2 helps). Such cases have ratio 0 at every axis; eqs.
    (13)-(18) combine the other cases, and ``log w_opt = -inf``.

    Every case is then, at ``s_opt`` (:attr:`classes`): **restored** (within the actuator
    band), **marginal** (restored in the paper's sense, ``f > 0``, outside the band) or
    **unrestorable** (``f = 0``).

    Attributes
    ----------
    branch : int
    location : BackupLocation
    cases : FailureCases
    combined : CombineResult or None
        Eqs. (13)-(20) on the restorable cases (``None`` if there is none).
    restorable : numpy.ndarray of bool, shape (K,)
        Cases with a row ``B`` that is not zero within the precision.
    seconds : float
        Wall time to build the cases and combine them.
    rule : ftjam.failure.RestorationRule
        When a case counts as restored (exact input and the default band if omitted).
    """

    branch: int
    location: BackupLocation
    cases: FailureCases
    combined: CombineResult | None
    restorable: np.ndarray
    seconds: float
    rule: RestorationRule = None

    def __post_init__(self):
        if self.rule is None:
            object.__setattr__(self, "rule", RestorationRule())

    @property
    def n_zero_rows(self):
        """Number of cases that no axis at this location restores (zero rows ``B``)."""
        return int(np.count_nonzero(~self.restorable))

    @cached_property
    def classes(self):
        """The class of every case at ``s_opt``, shape (K,) of int.

        Codes of :data:`ftjam.failure.CASE_CLASSES`: restored within the actuator band,
        marginal, unrestorable.
        """
        c = self.cases
        return self.rule.classify(self.f_opt, c.unit, c.pose_index, c.n_active)

    @property
    def n_restored(self):
        """Number of cases that ``s_opt`` restores within the actuator band."""
        return class_counts(self.classes)["n_restored"]

    @property
    def n_marginal(self):
        """Number of cases that ``s_opt`` restores in the paper's sense, outside the band."""
        return class_counts(self.classes)["n_marginal"]

    @property
    def n_unrestorable(self):
        """Number of cases that ``s_opt`` does not restore (``f = 0`` within the precision).

        The cases no axis restores here (:attr:`n_zero_rows`) and those ``s_opt`` misses.
        """
        return class_counts(self.classes)["n_unrestorable"]

    @property
    def n_restored_paper(self):
        """Number of cases restored in the paper's sense (``f > 0``), restored or marginal."""
        return self.n_restored + self.n_marginal

    @property
    def restores_all(self):
        """Whether ``s_opt`` restores every one of the ``K`` cases within the band."""
        return self.n_restored == self.cases.K

    @property
    def restores_all_paper(self):
        """Whether every ratio at ``s_opt`` is above zero (eq. 19; the paper's sense)."""
        return self.n_restored_paper == self.cases.K

    @property
    def log_w_restored(self):
        """Sum of ``log f_opt`` over the cases restored in the paper's sense (``-inf`` if none).

        Equal to ``log_w_opt`` (eq. 20) when every case is; in the ratios' units.
        """
        f = self.f_opt[self.f_opt > 0]
        return float(np.sum(np.log(f))) if f.size else -np.inf

    @property
    def unit_free_f_opt(self):
        """The ratios at ``s_opt`` made pure numbers by the rule's length, shape (K,)."""
        return unit_free_ratios(self.f_opt, self.cases.unit, self.rule.length)

    @property
    def unit_free_log_w_opt(self):
        """``log w_opt`` of the unit-free ratios (``-inf`` when a ratio is zero)."""
        if not np.isfinite(self.log_w_opt):
            return -np.inf
        return unit_free_log_w(self.log_w_opt, self.cases.unit, self.rule.length)

    @property
    def unit_free_log_w_restored(self):
        """The score of the ranking, :attr:`log_w_restored` of the unit-free ratios."""
        f = self.unit_free_f_opt
        f = f[f > 0]
        return float(np.sum(np.log(f))) if f.size else -np.inf

    @property
    def speed_ratios(self):
        """The backup's rate over the jammed joint's, ``1 / f`` unit-free, shape (K,).

        ``inf`` where the case is not restored.
        """
        f = self.unit_free_f_opt
        with np.errstate(divide="ignore", over="ignore"):
            return np.where(f > 0, 1.0 / np.where(f > 0, f, 1.0), np.inf)

    @property
    def torque_ratios(self):
        """The backup's torque over the jammed joint's by eq. (23), unit-free, shape (K,)."""
        c = self.cases
        return torque_ratios(self.unit_free_f_opt, c.pose_index, c.n_active)

    @property
    def s_opt(self):
        """Backup axis of eq. (18), in world coordinates at the design pose, shape (3,).

        ``None`` when no case is restorable.
        """
        return None if self.combined is None else self.combined.s_opt

    @cached_property
    def f_opt(self):
        """Ratios of every case at ``s_opt``, eq. (19), shape (K,), the zero rule applied.

        0 for the cases no axis restores and for those whose ratio at ``s_opt`` is zero
        within the input's precision (:meth:`ftjam.failure.RestorationRule.zero_ratios`).
        """
        f = np.zeros(self.cases.K)
        if self.combined is not None:
            f[self.restorable] = self.combined.f_opt
            c = self.cases
            floors = self.rule.floors(c.force, getattr(c.location, "type", "R"))
            proj = np.abs(c.B @ self.combined.s_opt)
            f[self.rule.zero_ratios(proj, np.linalg.norm(c.B, axis=1), floors)] = 0.0
        return f

    @property
    def log_w_opt(self):
        """Log weight of ``s_opt``, eq. (20) (``-inf`` if a ratio is zero)."""
        if self.combined is None or not np.all(self.f_opt > 0):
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
        return self.f_opt.reshape(-1, self.cases.n_active)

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
    rule : ftjam.failure.RestorationRule
        When a case counts as restored: the zero rule within the description's precision, the
        actuator band and the length that makes ratios unit-free (exact input and the default
        band if omitted).
    """

    poses: np.ndarray
    results: dict
    timing: dict = field(default_factory=dict)
    near_singular: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    kept_near_singular: bool = False
    cond_max: float = COND_MAX
    model_name: str = ""
    rule: RestorationRule = None

    def __post_init__(self):
        if self.rule is None:
            object.__setattr__(self, "rule", RestorationRule())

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

        The order: by the number of cases ``s_opt`` restores within the actuator band
        (:attr:`LocationResult.n_restored`, more first: the locations that restore every case
        within it come first), then by the number restored in the paper's sense (restored or
        marginal), then by the unit-free score :attr:`LocationResult.unit_free_log_w_restored`
        (``log w_opt`` of eq. 20 when every case is restored, with every ratio divided by
        ``L^e``, ``L`` the rule's length: locations whose ratios have different units, a
        revolute and a prismatic backup, are compared as pure numbers; when they have one
        unit it orders them as ``log w_opt`` does). Scores within the tie tolerance count as equal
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
            strata.setdefault((r.n_restored, r.n_restored_paper), []).append((name, r))
        order, groups = [], []
        for key in sorted(strata, reverse=True):  # within the band, then in the paper's sense
            items = strata[key]
            scores = [r.unit_free_log_w_restored for _, r in items]
            o, g = rank_by_score([n for n, _ in items], scores)
            order += o
            groups += g
        return order, groups

    def units(self, branch):
        """The units of the ratios of one branch's locations, sorted (one unit: comparable).

        Parameters
        ----------
        branch : int
            0-based branch that was studied.

        Returns
        -------
        list of str
        """
        return sorted({u for _, r in self._items(branch) for u in set(r.cases.unit)})

    def rank_labels(self, branch):
        """The printed rank of every location of one branch: ``"2="`` for tied locations.

        The ranks of :func:`location_table` and of
        :func:`ftjam.plotting.plot_location_ranking`: locations that :meth:`ranking` cannot
        tell apart share the rank of the first of them, marked ``=``.

        Parameters
        ----------
        branch : int
            0-based branch that was studied.

        Returns
        -------
        dict of str to str
            Location name to its rank, in the order of :meth:`ranking`.
        """
        order, groups = self._ranked(branch)
        rank = {}
        for g in groups:
            first = 1 + len(rank)
            for name in g:
                rank[name] = f"{first}=" if len(g) > 1 else f"{first}"
        return {name: rank[name] for name in order}

    def ranking_rule(self, branch):
        """The ranking rule of :meth:`ranking` in one sentence, with the length when it matters.

        Parameters
        ----------
        branch : int
            0-based branch that was studied.

        Returns
        -------
        str
        """
        text = (
            "ranked by the cases restored within the band, then restored or marginal, then "
            "the score unit-free/K (the sum of log f over the cases with f > 0, restored or "
            "marginal, per case: log w_opt / K when no case is unrestorable)"
        )
        units = self.units(branch)
        if units != ["1"]:
            what = "ratios in different units" if len(units) > 1 else f"ratios in {units[0]}"
            text += (
                f"; {what}: the score is unit-free, each ratio divided by L^e with "
                f"L = {self.rule.length:.4g} (e = 1 for m, -1 for 1/m)"
            )
        return text

    def restoring_locations(self, branch):
        """The locations of one branch whose ``s_opt`` restores every case in the band, best first.

        Parameters
        ----------
        branch : int
            0-based branch that was studied.

        Returns
        -------
        list of str
            Empty when no location studied restores every case of the branch within the band.
        """
        return [n for n in self.ranking(branch) if self.results[branch, n].restores_all]

    def restores_all(self, branch):
        """Whether some location of one branch restores every case within the actuator band.

        Its best location does then.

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
        """A JSON-ready summary (``-inf`` log weights become ``None``; no negative zeros).

        Each row has the counts of the three classes (``n_restored`` within the band,
        ``n_marginal``, ``n_unrestorable``; ``zero_rows``: the cases no axis restores there),
        ``restores_all`` (every case within the band) and ``restores_all_paper``, the raw and
        unit-free ``log w_opt``, the worst speed and torque ratios of the restored cases; the
        summary has the rule (``restoration``) and each branch's ranking rule.
        """
        rows = []
        for (b, name), r in self.results.items():
            ok = r.f_opt > 0
            rows.append(
                {
                    "branch": b,
                    "location": name,
                    "link": r.location.link,
                    "type": getattr(r.location, "type", "R"),
                    "K": r.cases.K,
                    "unit": r.unit,
                    "s_opt": None if r.s_opt is None else [_num(x) for x in r.s_opt],
                    "log_w_opt": _finite_or_none(r.log_w_opt),
                    "log_w_opt_unit_free": _finite_or_none(r.unit_free_log_w_opt),
                    "score_unit_free": _finite_or_none(r.unit_free_log_w_restored),
                    "min_f_opt": _num(r.min_f_opt),
                    "degenerate": None if r.combined is None else bool(r.combined.degenerate),
                    "n_restored": r.n_restored,
                    "n_marginal": r.n_marginal,
                    "n_unrestorable": r.n_unrestorable,
                    "unrestorable_cases": r.n_zero_rows,
                    "zero_rows": r.n_zero_rows,
                    "n_restored_paper": r.n_restored_paper,
                    "restores_all": r.restores_all,
                    "restores_all_paper": r.restores_all_paper,
                    "max_speed_ratio": _num(r.speed_ratios[ok].max()) if ok.any() else None,
                    "max_torque_ratio": _num(r.torque_ratios[ok].max()) if ok.any() else None,
                    "worst_case": {
                        "joint": r.worst_joint,
                        "pose": [_num(x) for x in self.poses[r.worst_pose_index]],
                        "f_opt": _num(r.min_f_opt),
                    },
                    "seconds": r.seconds,
                    "pruning": _pruning_summary(r),
                }
            )
        rule = self.rule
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
            "restoration": {
                "rule": rule.describe(),
                "point_error": rule.point_error,
                "angle_error": rule.angle,
                "length": rule.length,
                "max_speed_ratio": _finite_or_none(rule.max_speed_ratio),
                "max_torque_ratio": _finite_or_none(rule.max_torque_ratio),
            },
            "results": rows,
            "best_location": {str(b): self.best_location(b) for b in self.branches},
            "restores_all": {str(b): self.restores_all(b) for b in self.branches},
            "ranking": {str(b): self.ranking(b) for b in self.branches},
            "ranking_rule": {str(b): self.ranking_rule(b) for b in self.branches},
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


#: The header line of :func:`location_table`: what the score is and which way is better.
SCORE_HEADER = (
    "score: log w_opt / K, eq. (20) per case, the mean natural log of the ratios of eq. (12) "
    "at s_opt; higher is better, -inf when some case is unrestorable (f = 0)"
)


def location_table(study, branch, header=True):
    """The ranking of one branch's backup locations as a text table, best first.

    A header that says what the score is and which way is better, the restoration rule and
    the ranking rule (with the length that makes ratios unit-free when they carry a unit),
    then one row per location, in the order of :meth:`StudyResult.ranking`: its rank (``2=``
    marks locations tied by the tie rule, ordered by name), the backup's type, ``s_opt``
    (``[none]`` when no case is restorable there), the cases restored within the actuator
    band, marginal (restored outside it) and unrestorable, ``log w_opt / K`` (eq. 20 per case)
    in the row's unit, the ranking's unit-free score per case (over the cases with a nonzero
    ratio, restored or marginal: the unit-free ``log w_opt / K`` when no case is unrestorable)
    and the worst ratio
    ``min f_opt``. A last line says so when no location restores every case of the branch
    within the band. No number is printed as a negative zero.

    Parameters
    ----------
    study : StudyResult
        A study (:func:`run_study`).
    branch : int
        0-based branch that was studied.
    header : bool, optional
        Begin with the score's line and the restoration rule (``False``: the ranking rule and
        the rows only, for a report that states them once).

    Returns
    -------
    str

    Examples
    --------
    >>> from ftjam.model import LOCATION_A
    >>> from ftjam.study import run_study
    >>> study = run_study([EXAMPLE_POSE], locations=[LOCATION_A])
    >>> print(location_table(study, 0))  # doctest: +NORMALIZE_WHITESPACE
    score: log w_opt / K, eq. (20) per case, the mean natural log of the ratios of eq. (12)
    at s_opt; higher is better, -inf when some case is unrestorable (f = 0)
    restored: f > 0 beyond the input's precision (points within 4.3e-06, directions within
    4.3e-05 rad) and a backup rate <= 10 x, torque <= 10 x the jammed joint's (eq. 23;
    unit-free, L = 0.2); marginal: f > 0 outside that band; unrestorable: f = 0
    ranked by the cases restored within the band, then restored or marginal, then the score
    unit-free/K (the sum of log f over the cases with f > 0, restored or marginal, per case:
    log w_opt / K when no case is unrestorable)
    rank  location          type  s_opt                      restored  marginal  unrestorable
    log w_opt/K  unit   unit-free/K  min f_opt
    1     A                 R     [+0.688, -0.707, -0.165]        2/2         0             0
    +0.052  1           +0.052     0.9150
    """
    if not isinstance(study, StudyResult):
        raise ValueError(f"study must be a StudyResult, got {type(study).__name__}")
    rank = study.rank_labels(branch)
    order = list(rank)
    lines = [SCORE_HEADER, study.rule.describe()] if header else []
    lines.append(study.ranking_rule(branch))
    lines.append(
        f"{'rank':5s} {'location':16s}  {'type':4s}  {'s_opt':25s}  {'restored':>9s}  "
        f"{'marginal':>8s}  {'unrestorable':>12s}  {'log w_opt/K':>11s}  {'unit':5s}  "
        f"{'unit-free/K':>11s}  {'min f_opt':>9s}"
    )
    for name in order:
        r = study.results[branch, name]
        K = r.cases.K
        s = "[none]"
        if r.s_opt is not None:
            s = "[" + ", ".join(format_number(x, "+.3f") for x in r.s_opt) + "]"
        kind = getattr(r.location, "type", "R")
        score = format_number(r.log_w_opt / K, "+.3f")
        free = format_number(r.unit_free_log_w_restored / K, "+.3f")
        lines.append(
            f"{rank[name]:5s} {name:16s}  {kind:4s}  {s:25s}  {f'{r.n_restored}/{K}':>9s}  "
            f"{r.n_marginal:8d}  {r.n_unrestorable:12d}  {score:>11s}  {r.unit:5s}  "
            f"{free:>11s}  {format_number(r.min_f_opt, '.4f'):>9s}"
        )
    if not study.restores_all(branch):
        lines.append(f"no location restores every case of branch {branch} within the band")
    return "\n".join(lines)


def format_number(x, spec):
    """``format(x, spec)`` without a negative zero: what rounds to zero prints as ``+0.000``.

    Parameters
    ----------
    x : float
        ``-inf`` and ``inf`` print as such.
    spec : str
        A format specification, e.g. ``"+.3f"``.

    Returns
    -------
    str

    Examples
    --------
    >>> format_number(-1e-9, "+.3f"), format_number(-0.0, ".1f"), format_number(-2.5, ".1f")
    ('+0.000', '0.0', '-2.5')
    """
    x = float(x)
    if not math.isfinite(x):
        return "-inf" if x < 0 else ("inf" if x > 0 else "nan")
    text = format(x, spec)
    if float(text) == 0.0:
        text = format(0.0, spec)
    return text


def _num(x):
    """A float for JSON, never a negative zero."""
    return float(x) + 0.0


def _finite_or_none(x):
    x = float(x)
    return x + 0.0 if math.isfinite(x) else None
