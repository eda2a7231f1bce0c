"""The study of pairs of jams: every pair of active joints, every pair of backup locations."""

from __future__ import annotations

import time
from dataclasses import dataclass, field

from ..checks import MAX_SPEED_RATIO, MAX_TORQUE_RATIO
from ..model import example_manipulator
from ._cases import COND_MAX
from ._pairs import (
    across_pair,
    branch_pair,
    joint_pairs,
    location_pairs,
    rank_pairs,
)
from ._results import StudyResult, format_number
from ._run import run_study

__all__ = ["PairStudyResult", "run_pair_study", "pair_table", "PAIR_SCORE_HEADER"]

#: The header line of :func:`pair_table`.
PAIR_SCORE_HEADER = (
    "score: the sum of log f over a pair's restored cases, per case (f the pair's ratio of "
    "determinants, unit-free); higher is better, -inf when some case is unrestorable (f = 0)"
)


@dataclass(frozen=True, eq=False)
class PairStudyResult:
    """A study of two jams at once, with the single study it builds on.

    Attributes
    ----------
    single : StudyResult
        The study of one jam at a time over the same poses (its ``s_opt`` are the axes of
        the pairs across branches).
    pairs : dict of tuple to list of PairResult
        Keyed by ``((b1, j1), (b2, j2))``: every location pair of that pair of jams, ranked
        best first (:func:`~ftjam.study.rank_pairs`).
    timing : dict of str to float
        Wall times in seconds.
    """

    single: StudyResult
    pairs: dict
    timing: dict = field(default_factory=dict)

    @property
    def poses(self):
        """The poses studied, shape (c_t, 6)."""
        return self.single.poses

    @property
    def c_t(self):
        """Number of poses."""
        return self.single.c_t

    @property
    def rule(self):
        """The restoration rule (the single study's)."""
        return self.single.rule

    @property
    def model_name(self):
        """The manipulator's name."""
        return self.single.model_name

    def best(self, jams):
        """The best location pair of a pair of jams (:class:`PairResult`).

        Parameters
        ----------
        jams : tuple
            ``((b1, j1), (b2, j2))``.
        """
        return self._ranked(jams)[0]

    def _ranked(self, jams):
        key = tuple(tuple(int(x) for x in j) for j in jams)
        if key not in self.pairs:
            raise ValueError(f"jams = {jams!r} is not a pair of this study")
        return self.pairs[key]

    def restores_all(self, jams):
        """Whether some location pair restores every case of a pair of jams within the band.

        Parameters
        ----------
        jams : tuple
            ``((b1, j1), (b2, j2))``.
        """
        return self.best(jams).restores_all

    def unrestored_pairs(self):
        """The pairs of jams that no location pair restores at every pose within the band.

        Returns
        -------
        list of tuple
        """
        return [k for k in self.pairs if not self.restores_all(k)]

    def unrestorable_pairs(self):
        """The pairs of jams that no location pair restores at all at some pose (a zero case).

        A pair is listed when, at every location pair, some pose's case is restored by no
        axes (its zero case): no backups among the model's locations help that jam there.

        Returns
        -------
        list of tuple
        """
        return [k for k, rs in self.pairs.items() if all(r.n_zero for r in rs)]

    def to_dict(self):
        """A JSON-ready summary: the single study's, and every pair of jams with its rows."""
        out = self.single.to_dict()
        out["jams"] = 2
        out["pairs"] = [
            {
                "jams": [list(j) for j in k],
                "across": rs[0].across,
                "best": rs[0].name,
                "restores_all": rs[0].restores_all,
                "restoring": [r.name for r in rs if r.restores_all],
                "results": [r.to_dict() for r in rs],
            }
            for k, rs in self.pairs.items()
        ]
        out["unrestored_pairs"] = [[list(j) for j in k] for k in self.unrestored_pairs()]
        out["unrestorable_pairs"] = [[list(j) for j in k] for k in self.unrestorable_pairs()]
        out["timing"] = dict(self.timing)
        return out


def run_pair_study(
    poses,
    model=None,
    branches=None,
    locations=None,
    design_pose=None,
    progress=False,
    keep_near_singular=False,
    cond_max=COND_MAX,
    workers=None,
    max_speed_ratio=MAX_SPEED_RATIO,
    max_torque_ratio=MAX_TORQUE_RATIO,
    length=None,
    max_cells=None,
):
    """The study of two jams at once over poses, pairs of active joints and backup locations.

    First the single study (:func:`run_study`, the same arguments), then every pair of
    active joints of the studied branches (:func:`~ftjam.study.joint_pairs`): across
    branches at every pair of the two branches' locations, each backup at its branch's
    ``s_opt`` (:func:`~ftjam.study.across_pair`: the product of the single ratios, whose
    combination is the single one); in one branch at every unordered pair of locations, the same
    one twice included (:func:`~ftjam.study.branch_pair`, combined over the poses by
    :func:`ftjam.combination.combine_pair`).

    Parameters
    ----------
    poses, model, branches, locations, design_pose, progress
        Those of :func:`run_study`.
    keep_near_singular, cond_max, workers, max_speed_ratio, max_torque_ratio, length
        Those of :func:`run_study`.
    max_cells : int, optional
        The budget of each combination of a pair in one branch
        (:func:`~ftjam.study.branch_pair`; :data:`~ftjam.study.PAIR_MAX_CELLS` if omitted).

    Returns
    -------
    PairStudyResult

    Examples
    --------
    >>> from ftjam.model import EXAMPLE_POSE, LOCATION_A
    >>> res = run_pair_study([EXAMPLE_POSE], branches=[0, 1], locations=[LOCATION_A])
    >>> len(res.pairs), res.best(((0, 0), (1, 0))).name
    (6, 'A+A')
    """
    t0 = time.perf_counter()
    single = run_study(poses, model, branches, locations, design_pose, progress,
                       keep_near_singular, cond_max, workers, max_speed_ratio,
                       max_torque_ratio, length)  # fmt: skip
    t1 = time.perf_counter()
    model = example_manipulator() if model is None else model
    locations = model.backup_locations if locations is None else list(locations)
    poses = single.poses
    J = model.branch_jacobians(poses)
    pairs = {}
    for (b1, j1), (b2, j2) in joint_pairs(model, single.branches):
        if b1 == b2:
            rows = [
                branch_pair(
                    model, poses, b1, (j1, j2), lp, single.rule, J, design_pose, max_cells
                )  # fmt: skip
                for lp in location_pairs(locations)
            ]
        else:
            a1, a2 = model.active[b1].index(j1), model.active[b2].index(j2)
            rows = [
                across_pair(single.results[b1, l1.name], a1, single.results[b2, l2.name], a2)
                for l1 in locations
                for l2 in locations
            ]
        pairs[(b1, j1), (b2, j2)] = rank_pairs(rows)
    t2 = time.perf_counter()
    timing = dict(single.timing)
    timing.update({"single": t1 - t0, "pairs": t2 - t1, "total": t2 - t0})
    return PairStudyResult(single=single, pairs=pairs, timing=timing)


def pair_table(study):
    """The pairs of jams as a text table: one row per pair, its best location pair.

    A header that says what the score is; then per pair of jams (``b1.j1 + b2.j2``, 0-based
    branch and joint; ``in`` one branch or ``across`` two): the best location pair by the
    study's ranking rule, its axes (across branches each branch's ``s_opt``), the cases
    restored within the band, marginal and unrestorable, the unit of the ratio, the
    unit-free score per case, the worst ratio and the number of location pairs that restore
    every case within the band. Last, the pairs no location pair restores within the band,
    and those that no location pair can restore at some pose.

    Parameters
    ----------
    study : PairStudyResult

    Returns
    -------
    str
    """
    if not isinstance(study, PairStudyResult):
        raise ValueError(f"study must be a PairStudyResult, got {type(study).__name__}")
    lines = [
        PAIR_SCORE_HEADER,
        "jams: branch.joint + branch.joint (0-based); in: one branch, two backups there, their "
        "axes combined over the poses; across: two branches, each backup at its branch's s_opt; "
        "restoring: the location pairs that restore every case within the band, of all",
    ]
    lines.append(
        f"{'jams':13s} {'kind':6s}  {'locations':17s}  {'axes':51s}  {'restored':>9s}  "
        f"{'marginal':>8s}  {'unrestorable':>12s}  {'unit':5s}  {'unit-free/K':>11s}  "
        f"{'min f':>9s}  {'restoring':>9s}"
    )
    for k, rs in study.pairs.items():
        r = rs[0]
        name = " + ".join(f"{b}.{j}" for b, j in k)
        kind = "across" if r.across else "in"
        n_ok = sum(x.restores_all for x in rs)
        lines.append(
            f"{name:13s} {kind:6s}  {r.name:17s}  {r.axes_text():51s}  "
            f"{f'{r.n_restored}/{r.K}':>9s}  {r.n_marginal:8d}  {r.n_unrestorable:12d}  "
            f"{r.unit:5s}  {format_number(r.score / r.K, '+.3f'):>11s}  "
            f"{format_number(r.f.min(), '.4f'):>9s}  {f'{n_ok}/{len(rs)}':>9s}"
        )
    unrestored = study.unrestored_pairs()
    if unrestored:
        names = ", ".join(" + ".join(f"{b}.{j}" for b, j in k) for k in unrestored)
        lines.append(f"no location pair restores every case within the band of: {names}")
    else:
        lines.append("every pair of jams has a location pair that restores it within the band")
    inside = [r for rs in study.pairs.values() for r in rs if r.certified is not None]
    if inside:
        n_cert = sum(r.certified for r in inside)
        lines.append(
            f"axes of the pairs in one branch: {n_cert} of {len(inside)} location pairs "
            "certified optimal within the search's gap (the others: the best found, below "
            "their bound)"
        )
    hopeless = study.unrestorable_pairs()
    if hopeless:
        names = ", ".join(" + ".join(f"{b}.{j}" for b, j in k) for k in hopeless)
        lines.append(f"no location pair can restore at some pose (a zero case): {names}")
    return "\n".join(lines)
