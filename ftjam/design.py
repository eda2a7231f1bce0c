r"""Where and what kind: the backup's location over a region of a link, and its type.

The paper optimizes the backup's axis at a given location (eqs. 10-11) and compares locations
by "repeating the analysis at a number of potential locations". Here the location is a design
variable too: a point ``x`` of a :class:`~ftjam.regions.Region` of one link of one branch, in
the link's frame, searched together with the axis. The row of eq. (10) is affine in the point,
``B_g(x) = b0_g + M_g x`` (:mod:`ftjam.link_cases`), and the ratio of eq. (12) is
``f_g(x, s) = |B_g(x) s| / d_g``.

Objectives (``objective=``)
---------------------------
``"product"`` (the default)
    ``Phi(x, s) = sum_g log f_g(x, s)``, the log of the product of the ratios (eq. 16's
    weight at the axis ``s``, eq. 20), maximized over the point *and* the axis jointly, with
    the closed-form gradient of :func:`ftjam.link_cases.log_ratio_sum_gradient`.
``"paper"``
    ``log w_opt(x)`` of eq. (20) at the library's ``s_opt(x)``, the measure the study ranks
    locations by: :func:`ftjam.combination.combine`'s axis, eqs. (13)-(18) with the senses
    realigned robustly where the paper's choice of eq. (17) is fragile, so it can differ from
    eq. (18) taken literally (``paper_s_opt`` of
    :class:`ftjam.combination.CombineResult`).
    ``s_opt(x)`` is only piecewise smooth in ``x`` (the realignment switches), so this
    objective is differentiated numerically.

The search: a dense sample of the region, then multi-start local optimization
(``scipy.optimize.minimize``, SLSQP, with the region's linear constraints) from the best
sample points and a few seeded random ones. How good the answer is: the best sample value (a
lower bound the optimum must reach), how many starts reached the best value, and for the
product objective a certified gap on the axis at the best point
(:func:`ftjam.methods.global_max_method`). There is no certificate over the point. For one
case with a pure constraint force the optimum is known in closed form
(:func:`ftjam.link_cases.single_force_optimum`), which the tests compare with the search.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from scipy.optimize import minimize

from .backups import BackupLocation
from .checks import (
    MAX_SPEED_RATIO,
    MAX_TORQUE_RATIO,
    TOL,
    canonical_axis,
    check_array,
    check_count,
    check_seed,
    lexicographic_largest,
    rank_by_score,
    tied_with_best,
)
from .failure import RestorationRule, class_counts, unit_free_ratios
from .link_cases import (
    LinkCases,
    _gradient,
    _log_terms,
    best_axis_at,
    classes_at,
    link_cases,
    log_ratio_sum,
    paper_score_at,
    ratios_at,
)
from .methods import global_max_method
from .regions import Region, characteristic_length, default_region, unit_free_log_w
from .study import study_location

__all__ = [
    "OBJECTIVES",
    "VALUE_TOL",
    "DEFAULT_SAMPLES",
    "POINT_TOL",
    "LocationSearch",
    "search_region",
    "search_location",
]

#: The objectives of the search (module notes).
OBJECTIVES = ("product", "paper")

#: Values of the local optimizer are compared to within ``sqrt(TOL)`` (relative): it converges
#: the value to about ``TOL``, and two runs to one optimum agree to about its square root.
VALUE_TOL = float(np.sqrt(TOL))
#: Points are compared to within ``TOL ** 0.25`` times the region's size: near a smooth maximum
#: the value's error is quadratic in the point's, so a value known to ``VALUE_TOL`` places the
#: point to about its square root.
POINT_TOL = float(TOL**0.25)

#: Default sample densities (:meth:`ftjam.regions.Region.sample`) by objective and region kind:
#: the paper's objective costs one combination per point.
DEFAULT_SAMPLES = {
    "product": {"segment": 201, "polygon": 41, "box": 15},
    "paper": {"segment": 21, "polygon": 9, "box": 5},
}
_FIXED_AXES = 256


def _fixed_axes(n=_FIXED_AXES):
    """``n`` directions of the upper hemisphere, a Fibonacci spiral (deterministic)."""
    k = np.arange(n) + 0.5
    z = 1.0 - k / n
    phi = np.pi * (3.0 - np.sqrt(5.0)) * k
    r = np.sqrt(1.0 - z**2)
    return np.column_stack([r * np.cos(phi), r * np.sin(phi), z])


def _sample_product(cases, points, chunk=8):
    """Best value over K single-case axes and fixed axes at each point: (S,), (S, 3)."""
    fixed = _fixed_axes()
    values = np.empty(points.shape[0])
    axes = np.empty((points.shape[0], 3))
    logd = np.log(cases.d).sum()
    for i in range(0, points.shape[0], chunk):
        B = cases.rows(points[i : i + chunk])  # (c, K, 3)
        norms = np.linalg.norm(B, axis=-1, keepdims=True)
        S = np.concatenate(
            [B / np.maximum(norms, 1e-300), np.broadcast_to(fixed, (B.shape[0],) + fixed.shape)],
            axis=1,
        )
        R = np.abs(np.einsum("cgi,cai->cag", B, S))  # (c, axes, K)
        # the zero rule of a ratio and of a row, within the input's precision (cases.rule)
        floors = cases.floors
        rows_zero = np.stack([cases.rule.zero_rows(b, floors) for b in B])  # (c, K)
        zero = cases.rule.zero_ratios(R, norms[:, None, :, 0], floors) | rows_zero[:, None, :]
        with np.errstate(divide="ignore"):
            V = np.where(zero.any(axis=-1), -np.inf, np.log(np.maximum(R, 1e-300)).sum(-1) - logd)
        best = np.argmax(V, axis=1)
        values[i : i + chunk] = V[np.arange(V.shape[0]), best]
        axes[i : i + chunk] = S[np.arange(V.shape[0]), best]
    return values, axes


def _sample_paper(cases, points):
    out = [paper_score_at(cases, x) for x in points]
    axes = np.array([np.full(3, np.nan) if s is None else s for _, s in out])
    return np.array([v for v, _ in out]), axes


def _constraints(region):
    A, b, n = region.A, region.b, region.dim
    return [
        {
            "type": "ineq",
            "fun": lambda z: b - A @ z[:n],
            "jac": lambda z: np.hstack([-A, np.zeros((A.shape[0], z.size - n))]),
        }
    ]


def _local_product(cases, region, t0, s0, maxiter):
    n, K, E = region.dim, cases.K, region.E

    def fun(z):
        x, s = region.point(z[:n]), z[n:]
        terms, _, _ = _log_terms(cases, cases.rows(x), s)
        gx, gs = _gradient(cases, x, s)
        value = terms.sum() - K * np.log(np.linalg.norm(s))
        return -value / K, -np.r_[E.T @ gx, gs] / K

    z0 = np.r_[t0, s0 / np.linalg.norm(s0)]
    res = minimize(fun, z0, jac=True, method="SLSQP", constraints=_constraints(region),
                   options={"maxiter": maxiter, "ftol": TOL})  # fmt: skip
    t = _into(region, res.x[:n])
    s = canonical_axis(res.x[n:], "s")
    return t, s, log_ratio_sum(cases, region.point(t), s), int(res.nit)


def _local_paper(cases, region, t0, maxiter):
    K = cases.K
    penalty = -1e3 * K  # a point where a case is lost: far below every restorable point

    def fun(t):
        v, _ = paper_score_at(cases, region.point(t))
        return -(v if np.isfinite(v) else penalty) / K

    res = minimize(fun, t0, method="SLSQP", constraints=_constraints(region),
                   options={"maxiter": maxiter, "ftol": TOL, "eps": POINT_TOL * 1e-2})  # fmt: skip
    t = _into(region, res.x)
    v, s = paper_score_at(cases, region.point(t))
    return t, (None if s is None else canonical_axis(s, "s")), v, int(res.nit)


def _into(region, t):
    """Clip parameters into the domain (the unit box; a polygon's result is kept as is)."""
    return np.clip(t, 0.0, 1.0) if region.kind != "polygon" else np.asarray(t, dtype=float)


@dataclass(frozen=True, eq=False)
class LocationSearch:
    """The best backup point and axis over a region of a link, and how good the answer is.

    Attributes
    ----------
    objective : {"product", "paper"}
    point : numpy.ndarray, shape (3,)
        The best point, link frame (metres).
    axis : numpy.ndarray, shape (3,) or None
        Its axis, design frame, canonical sense (``None`` if no point restores every case).
    score : float
        The objective at the optimum (``-inf`` if no point restores every case).
    paper_score : float
        ``log w_opt`` of eq. (20) at the best point (the paper's measure, whatever the
        objective).
    sample_best : float
        The best value of the dense sample (the optimum must reach it).
    n_starts, n_at_best : int
        Local starts, and how many reached ``score`` within :data:`VALUE_TOL`.
    axis_gap : float or None
        Product objective: certified bound on how much a better axis at ``point`` could add.
    alternatives : tuple of numpy.ndarray
        Tied optima (points), the chosen one first.
    cases : LinkCases
    region : Region
    samples : dict
        ``"params"``, ``"points"``, ``"values"`` of the dense sample, and ``"starts"``: the
        parameters of every local start (the best sample points, then the seeded random
        ones).
    candidates : list of dict
        The description's candidate locations (and the slider on the link) scored the same
        way: ``name``, ``link``, ``type``, ``score``, ``unit``, ``unit_free`` (the
        score of :meth:`ranking`).
    length : float or None
        The characteristic length of the unit-free scores.
    seconds : float
    """

    objective: str
    point: np.ndarray
    axis: np.ndarray | None
    score: float
    paper_score: float
    sample_best: float
    n_starts: int
    n_at_best: int
    axis_gap: float | None
    alternatives: tuple
    cases: LinkCases
    region: Region
    samples: dict
    candidates: list = field(default_factory=list)
    length: float | None = None
    seconds: float = 0.0

    @cached_property
    def classes(self):
        """The class of every case at the best point and axis, shape (K,) of int.

        Codes of :data:`ftjam.failure.CASE_CLASSES` (restored within the actuator band,
        marginal, unrestorable). Refused (``ValueError``) for cases of some of the branch's
        active joints only: the torque of eq. (23) needs every one's ratio.
        """
        return classes_at(self.cases, self.point, self.axis)

    @cached_property
    def ratios(self):
        """The ratio of every case at the best point and axis, shape (K,), the zero rule applied.

        In each case's unit (:func:`ftjam.link_cases.ratios_at`); all 0 without an axis.
        """
        return ratios_at(self.cases, self.point, self.axis)

    @property
    def classified(self):
        """Whether the cases hold every active joint's jam at every pose (:attr:`classes`)."""
        c = self.cases
        return len(np.unique(c.joint)) == c.n_active

    @property
    def n_restored(self):
        """Cases restored within the actuator band at the best point and axis."""
        return class_counts(self.classes)["n_restored"]

    @property
    def n_marginal(self):
        """Cases restored in the paper's sense, outside the band, at the best point and axis."""
        return class_counts(self.classes)["n_marginal"]

    @property
    def n_unrestorable(self):
        """Cases not restored (``f = 0`` within the input's precision) there."""
        return class_counts(self.classes)["n_unrestorable"]

    @property
    def restores_all(self):
        """Whether the best point and axis restore every case within the band."""
        return self.n_restored == self.cases.K

    def ranking(self):
        """The search's optimum and the candidates, best first, and the rule that ranks them.

        The rule of the study (:meth:`ftjam.study.StudyResult.ranking`, in words
        :meth:`ftjam.study.StudyResult.ranking_rule`): the cases restored within the band (more
        first), then restored or marginal, then the **unit-free** score, the sum of ``log f``
        over the cases with ``f > 0`` (restored or marginal) with every ratio divided by
        ``L^e`` (``L`` = :attr:`length`), so that a revolute point (ratios in metres for a
        jammed slider) and a prismatic backup (pure numbers) compare as pure numbers, and a
        location that restores some cases only has a finite score, as in the study (it is
        ``score`` made unit-free when every case has ``f > 0``); ties by the tie rule (by
        name). The optimum is named ``"search"``. With ``objective="paper"`` each candidate is
        scored at its ``s_opt`` and ranked exactly as :meth:`ftjam.study.StudyResult.ranking`
        ranks it over the same poses; with the product objective, at its best axis.

        Returns
        -------
        list of dict
            ``name``, ``type``, ``score`` (the objective, raw: ``-inf`` when a case has
            ``f = 0``), ``unit``, ``unit_free`` (the ranking's score above), ``n_restored``,
            ``n_marginal``, ``n_unrestorable`` and ``rank`` (``"2="`` for a tie).

        Raises
        ------
        ValueError
            Without a :attr:`length` (raw scores of different units cannot be ranked).
        """
        if self.length is None:
            raise ValueError("length: a search without a length has no unit-free ranking")
        free = _restored_log_sum(self.ratios, self.cases.units, self.length)
        rows = [{"name": "search", "type": self.cases.backup, "score": self.score,
                 "unit": self.unit, "unit_free": free,
                 "n_restored": self.n_restored, "n_marginal": self.n_marginal,
                 "n_unrestorable": self.n_unrestorable}]  # fmt: skip
        rows += [dict(c) for c in self.candidates]
        strata = {}
        for row in rows:
            key = (row["n_restored"], row["n_restored"] + row["n_marginal"])
            strata.setdefault(key, []).append(row)
        out = []
        for key in sorted(strata, reverse=True):
            items = {r["name"]: r for r in strata[key]}
            order, groups = rank_by_score(list(items), [items[n]["unit_free"] for n in items])
            for g in groups:
                first = 1 + len(out)
                for name in g:
                    out.append({**items[name], "rank": f"{first}=" if len(g) > 1 else f"{first}"})
        return out

    @property
    def unit(self):
        """The unit of the ratios (:attr:`LinkCases.unit`)."""
        return self.cases.unit

    @property
    def unit_free_score(self):
        """``score`` with every ratio made a pure number by :attr:`length` (or ``None``)."""
        if self.length is None:
            return None
        return unit_free_log_w(self.score, self.cases.units, self.length)

    @property
    def tie(self):
        """Whether tied optima were found (the first by the tie rule is returned)."""
        return len(self.alternatives) > 1

    def score_at(self, points):
        """The objective at points of the link, as the dense sample computes it.

        For the product objective: the best of the single-case axes and a fixed set of 256
        directions (a lower bound of the best axis); for the paper's, ``log w_opt``.

        Parameters
        ----------
        points : array_like, shape (..., 3)
            Link frame.

        Returns
        -------
        numpy.ndarray, shape (...,)
        """
        P = np.asarray(points, dtype=float)
        flat = P.reshape(-1, 3)
        sampler = _sample_product if self.objective == "product" else _sample_paper
        return sampler(self.cases, flat)[0].reshape(P.shape[:-1])

    def to_dict(self):
        """A JSON-ready summary (``-inf`` becomes ``None``)."""

        def num(x):  # JSON: -inf as None, never a negative zero
            return None if x is None or not np.isfinite(x) else float(x) + 0.0

        return {
            "objective": self.objective,
            "branch": self.cases.branch,
            "link": self.cases.link,
            "region": self.region.kind,
            "K": self.cases.K,
            "unit": self.unit,
            "point": [num(x) for x in self.point],
            "axis": None if self.axis is None else [num(x) for x in self.axis],
            "score": num(self.score),
            "paper_score": num(self.paper_score),
            "unit_free_score": num(self.unit_free_score),
            "length": self.length,
            "sample_best": num(self.sample_best),
            "n_starts": self.n_starts,
            "n_at_best": self.n_at_best,
            "axis_gap": num(self.axis_gap),
            "tie": self.tie,
            "alternatives": [[num(x) for x in a] for a in self.alternatives],
            "n_restored": self.n_restored if self.classified else None,
            "n_marginal": self.n_marginal if self.classified else None,
            "n_unrestorable": self.n_unrestorable if self.classified else None,
            "restores_all": self.restores_all if self.classified else None,
            "candidates": [
                {**c, "score": num(c["score"]), "unit_free": num(c["unit_free"])}
                for c in self.candidates
            ],
            "ranking": None
            if self.length is None or not self.classified
            else [
                {**c, "score": num(c["score"]), "unit_free": num(c["unit_free"])}
                for c in self.ranking()
            ],
            "seconds": self.seconds,
        }


def search_region(cases, region, objective="product", samples=None, starts=4, seed=0,
                  random_starts=2, maxiter=200):  # fmt: skip
    """Search the best point of a region (and its axis) for a set of link cases.

    A dense sample of the region (:meth:`ftjam.regions.Region.sample`), then local optimization
    (SLSQP) from the ``starts`` best sample points and ``random_starts`` seeded random points
    of the region; tied optima (values within :data:`VALUE_TOL`, points apart by more than
    :data:`POINT_TOL` of the region's size) are listed and the lexicographically largest point is
    returned.

    Parameters
    ----------
    cases : LinkCases
    region : Region
    objective : {"product", "paper"}, optional
    samples : int, optional
        Sample density (:meth:`ftjam.regions.Region.sample`); :data:`DEFAULT_SAMPLES` if
        omitted.
    starts, random_starts : int, optional
    seed : int, optional
        Seed of ``numpy.random.default_rng`` for the random starts.
    maxiter : int, optional
        Iterations of each local optimization.

    Returns
    -------
    LocationSearch
        Without candidates and length (:func:`search_location` adds them).
    """
    t0 = time.perf_counter()
    if not isinstance(cases, LinkCases):
        raise ValueError(f"cases must be LinkCases, got {type(cases).__name__}")
    if not isinstance(region, Region):
        raise ValueError(f"region must be a Region, got {type(region).__name__}")
    if objective not in OBJECTIVES:
        raise ValueError(f"objective must be one of {OBJECTIVES}, got {objective!r}")
    starts = check_count(starts, "starts")
    if isinstance(random_starts, bool) or not isinstance(random_starts, int) or random_starts < 0:
        raise ValueError(f"random_starts must be a non-negative integer, got {random_starts!r}")
    rng = np.random.default_rng(check_seed(seed))
    samples = DEFAULT_SAMPLES[objective][region.kind] if samples is None else samples
    T = region.sample(samples)
    X = region.point(T)
    sampler = _sample_product if objective == "product" else _sample_paper
    values, axes = sampler(cases, X)
    sample_best = float(values.max())
    # starts: the best sample points, at least two sample spacings apart, and random points
    order = np.argsort(-values, kind="stable")
    spacing = 2.0 * region.size / (samples - 1)
    chosen = []
    for k in order:
        if not np.isfinite(values[k]) or len(chosen) == starts:
            break
        if all(np.linalg.norm(X[k] - X[c]) > spacing for c in chosen):
            chosen.append(k)
    lo, hi = region.parameter_box()
    extra = []
    while len(extra) < random_starts and np.isfinite(sample_best):
        t = lo + (hi - lo) * rng.random(region.dim)
        if region.contains(t):
            extra.append(t)
    if extra:
        ev, ea = sampler(cases, region.point(np.array(extra)))
        pairs = [(T[k], axes[k]) for k in chosen]
        pairs += [(t, a) for t, a, v in zip(extra, ea, ev, strict=True) if np.isfinite(v)]
    else:
        pairs = [(T[k], axes[k]) for k in chosen]
    results = []
    for t_start, s_start in pairs:
        if objective == "product":
            results.append(_local_product(cases, region, t_start, s_start, maxiter))
        else:
            results.append(_local_paper(cases, region, t_start, maxiter))
    starts_used = np.array([t for t, _ in pairs]).reshape(-1, region.dim)
    sampled = {"params": T, "points": X, "values": values, "starts": starts_used}
    if not results:  # every sample point loses a case
        k = int(order[0])
        return LocationSearch(objective, X[k], None, -np.inf, -np.inf, sample_best, 0, 0, None,
                              (X[k],), cases, region, sampled,
                              seconds=time.perf_counter() - t0)  # fmt: skip
    vals = np.array([r[2] for r in results])
    tied = np.flatnonzero(tied_with_best(vals, VALUE_TOL))
    best_val = float(vals.max())
    pts = []
    for k in tied:  # distinct tied optima
        p = region.point(results[k][0])
        if all(np.linalg.norm(p - q) > POINT_TOL * region.size for q, _ in pts):
            pts.append((p, k))
    first = lexicographic_largest(np.array([p for p, _ in pts]), POINT_TOL)
    point, k_best = pts[first]
    alternatives = (point,) + tuple(p for i, (p, _) in enumerate(pts) if i != first)
    axis, score = results[k_best][1], float(results[k_best][2])
    gap = None
    if objective == "product":
        cert = best_axis_at(cases, point)
        if cert is not None:
            if cert.log_w > score + VALUE_TOL * max(1.0, abs(score)):
                axis, score = cert.axis, float(cert.log_w)
            gap = float(cert.upper_bound - score)
        paper = paper_score_at(cases, point)[0]
    else:
        paper = score
    return LocationSearch(
        objective=objective,
        point=point,
        axis=axis,
        score=score,
        paper_score=float(paper),
        sample_best=sample_best,
        n_starts=len(results),
        n_at_best=int(np.sum(vals >= best_val - VALUE_TOL * max(1.0, abs(best_val)))),
        axis_gap=gap,
        alternatives=alternatives,
        cases=cases,
        region=region,
        samples=sampled,
        seconds=time.perf_counter() - t0,
    )


def _restored_log_sum(f, units, length):
    """The ranking's score: ``sum log (f_g / L^e_g)`` over the cases with ``f_g > 0``.

    ``-inf`` when no case has ``f > 0``; ``None`` without a length (no unit-free ranking).
    The study's :attr:`ftjam.study.LocationResult.unit_free_log_w_restored`.
    """
    if length is None:
        return None
    free = unit_free_ratios(f, list(units), length)
    free = free[np.asarray(f) > 0]
    return float(np.sum(np.log(free))) if free.size else -np.inf


def _candidate_score(model, poses, branch, loc, objective, design_pose, rule):
    """A candidate's score, the units of its ratios, its classes and its ratios (at its axis).

    The paper's objective: the study's ``s_opt`` (:func:`ftjam.study.study_location`). The
    product objective: the certified maximum of ``sum log f`` over the cases that some axis
    restores there (all of them, or the score is ``-inf``).
    """
    r = study_location(model, poses, branch, loc, design_pose=design_pose, rule=rule)
    units = list(r.cases.unit)
    if objective == "paper":
        return float(r.log_w_opt), units, r.classes, r.f_opt
    c = r.cases
    f = np.zeros(c.K)
    if not r.restorable.any():
        return -np.inf, units, r.classes, f
    best = global_max_method(c.B[r.restorable], c.d[r.restorable])
    f = rule.ratios(c.B, c.d, rule.floors(c.force, loc.type), best.axis)
    f[~r.restorable] = 0.0
    classes = rule.classify(f, c.unit, c.pose_index, c.n_active)
    return (float(best.log_w) if np.all(f > 0) else -np.inf), units, classes, f


def search_location(model, poses, branch, link, region=None, objective="product", length="platform",
                    samples=None, starts=4, seed=0, design_pose=None, keep_near_singular=False,
                    candidates=True, max_speed_ratio=MAX_SPEED_RATIO,
                    max_torque_ratio=MAX_TORQUE_RATIO):  # fmt: skip
    """Search the backup's point on a link of a branch and its axis, over the study's cases.

    The cases are every active joint's jam at every pose
    (:func:`ftjam.link_cases.link_cases`); the region is the description's
    (:func:`ftjam.regions.default_region`) unless given. The result compares
    the optimum with the description's candidate locations of the branch and with a prismatic
    backup on the same link, each scored by the same objective, raw and unit-free, and
    classifies the cases of each (restored within the actuator band, marginal, unrestorable:
    :class:`ftjam.failure.RestorationRule`); :meth:`LocationSearch.ranking` ranks them all.

    Parameters
    ----------
    model : ParallelManipulator
    poses : array_like, shape (c_t, 6)
    branch : int
    link : int or str
    region : Region, optional
        In the link's frame.
    objective : {"product", "paper"}, optional
        Module notes.
    length : str or float or None, optional
        The characteristic length (:func:`ftjam.regions.characteristic_length`) of the unit-free
        scores; ``None`` for raw scores only.
    samples, starts, seed : optional
        As for :func:`search_region`.
    design_pose : array_like, shape (6,), optional
    keep_near_singular : bool, optional
    candidates : bool, optional
        Score the candidate locations (and the slider) too.
    max_speed_ratio, max_torque_ratio : float, optional
        The actuator band (:func:`ftjam.study.run_study`); the band's unit-free ratios use
        ``length`` (the model's ``length_scale`` if ``None``).

    Returns
    -------
    LocationSearch

    Examples
    --------
    >>> from ftjam.model import EXAMPLE_POSE, example_manipulator
    >>> m = example_manipulator()
    >>> r = search_location(m, [EXAMPLE_POSE], 0, "base", candidates=False)
    >>> r.region.kind, bool(r.score >= r.sample_best)
    ('polygon', True)
    """
    region = default_region(model, link, branch) if region is None else region
    L = None if length is None else characteristic_length(model, length)
    rule = RestorationRule.for_model(model, max_speed_ratio, max_torque_ratio)
    if L is not None:
        rule = dataclasses.replace(rule, length=L)
    cases = link_cases(model, poses, branch, link, design_pose=design_pose,
                       keep_near_singular=keep_near_singular, rule=rule)  # fmt: skip
    res = search_region(cases, region, objective, samples, starts, seed)
    rows = []
    if candidates:
        kept = np.unique(cases.pose_index)
        P = check_array(poses, "poses", shape=(None, 6))[kept]
        locs = [loc for loc in model.backup_locations if _has_branch(loc, branch)]
        locs.append(BackupLocation(f"slider on {link}", link, type="P"))
        for loc in locs:
            score, units, classes, f = _candidate_score(model, P, branch, loc, objective,
                                                        design_pose, cases.rule)  # fmt: skip
            rows.append({
                "name": loc.name, "link": loc.link, "type": loc.type, "score": score,
                "unit": units[0] if len(set(units)) == 1 else "mixed",
                "unit_free": _restored_log_sum(f, units, L),
                **class_counts(classes),
            })  # fmt: skip
    fields = {f.name: getattr(res, f.name) for f in dataclasses.fields(res)}
    return LocationSearch(**{**fields, "candidates": rows, "length": L})


def _has_branch(loc, branch):
    return loc.branch_points is None or (
        branch < len(loc.branch_points) and loc.branch_points[branch] is not None
    )
