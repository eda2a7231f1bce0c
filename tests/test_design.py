import numpy as np
import pytest

import ftjam
from ftjam.design import VALUE_TOL, search_location, search_region
from ftjam.link_cases import best_axis_at, link_cases, log_ratio_sum, paper_score_at
from ftjam.regions import box_region_3d, default_region, unit_free_log_w

MODEL = ftjam.example_manipulator()
POSES = MODEL.sample_poses(12, seed=5)


@pytest.fixture(scope="module")
def base_search():
    return search_location(MODEL, POSES, 0, "base")


def test_the_optimum_beats_the_dense_sample_and_an_independent_check(base_search):
    r = base_search
    assert r.objective == "product" and r.region.kind == "polygon"
    assert r.score >= r.sample_best - VALUE_TOL * abs(r.sample_best)
    assert r.n_at_best >= 1 and r.axis_gap is not None and r.axis_gap <= 1e-5
    assert r.region.contains(np.linalg.lstsq(r.region.E, r.point - r.region.origin, rcond=None)[0])
    # the score is the objective at the reported point and axis, and no axis does better there
    np.testing.assert_allclose(log_ratio_sum(r.cases, r.point, r.axis), r.score, rtol=1e-12)
    cert = best_axis_at(r.cases, r.point)
    assert cert.log_w <= r.score + 1e-6 * abs(r.score)
    # a denser grid than the search's own finds nothing better
    T = r.region.sample(81)
    dense = r.score_at(r.region.point(T))
    assert dense.max() <= r.score + VALUE_TOL * abs(r.score)
    # the paper's measure at the point is at most the product objective at its best axis
    assert r.paper_score <= r.score + VALUE_TOL * abs(r.score)


def test_the_search_beats_every_candidate_on_its_link(base_search):
    on_base = [c for c in base_search.candidates if c["name"] in ("A", "base_mid")]
    assert len(on_base) == 2
    for c in on_base:
        assert c["score"] <= base_search.score + VALUE_TOL * abs(base_search.score)
    slider = base_search.candidates[-1]
    assert slider["type"] == "P" and slider["unit"] == "1/m"
    L = base_search.length
    np.testing.assert_allclose(
        slider["unit_free"], slider["score"] + base_search.cases.K * np.log(L)
    )


def test_the_search_is_deterministic_and_seeded():
    cases = link_cases(MODEL, POSES[:4], 1, "forearm")
    region = box_region_3d([-0.05, -0.05, 0.0], [0.05, 0.05, 0.25])
    a = search_region(cases, region, samples=7, seed=1)
    b = search_region(cases, region, samples=7, seed=1)
    assert a.score == b.score and np.array_equal(a.point, b.point)
    np.testing.assert_array_equal(a.axis, b.axis)
    np.testing.assert_array_equal(a.samples["starts"], b.samples["starts"])
    assert a.axis[np.flatnonzero(np.abs(a.axis) > 1e-9)[0]] > 0  # the canonical sense
    # the seed draws the random starts: another seed starts elsewhere (the sample's best
    # points stay), and finds the same optimum
    other = search_region(cases, region, samples=7, seed=2)
    n_random = 2  # search_region's random_starts
    assert a.samples["starts"].shape == other.samples["starts"].shape == (a.n_starts, 3)
    np.testing.assert_array_equal(
        a.samples["starts"][:-n_random], other.samples["starts"][:-n_random]
    )
    assert (
        np.abs(a.samples["starts"][-n_random:] - other.samples["starts"][-n_random:]).min() > 1e-6
    )
    assert other.score == pytest.approx(a.score, rel=VALUE_TOL)
    none = search_region(cases, region, samples=7, seed=1, random_starts=0)
    assert none.n_starts == a.n_starts - n_random


def test_a_link_on_the_force_line_restores_nothing():
    # the forearm segment: a jam of joint 1 leaves a force along the forearm
    r = search_location(MODEL, POSES[:3], 0, "forearm", candidates=False)
    assert r.score == -np.inf and r.axis is None and r.n_starts == 0


def test_the_paper_objective_is_the_study_measure():
    r = search_location(MODEL, POSES[:4], 0, "base", objective="paper", candidates=False)
    assert r.score >= r.sample_best - VALUE_TOL * abs(r.sample_best)
    loc = ftjam.BackupLocation("found", "base", r.point)
    study = ftjam.run_study(POSES[:4], MODEL, [0], [loc])
    np.testing.assert_allclose(study.results[0, "found"].log_w_opt, r.score, rtol=1e-9)
    np.testing.assert_allclose(paper_score_at(r.cases, r.point)[0], r.score)


@pytest.mark.parametrize("name", ftjam.builtin_manipulators())
def test_the_search_runs_on_every_catalogue_model(name):
    model = (
        ftjam.example_manipulator() if name == "paper-3rrrs" else ftjam.builtin_manipulator(name)
    )
    poses = model.sample_poses(5, seed=0)
    r = search_location(model, poses, 0, 0, samples=15)
    assert np.isfinite(r.score)
    d = r.to_dict()
    assert d["unit"] == r.cases.unit and d["candidates"]
    if r.cases.unit == "m":  # the Gough-Stewart: lever arms; unit-free divides by L per case
        np.testing.assert_allclose(
            d["unit_free_score"], unit_free_log_w(r.score, r.cases.units, r.length)
        )
        assert d["unit_free_score"] != r.score


def test_bad_arguments_are_refused():
    cases = link_cases(MODEL, POSES[:2], 0, "base")
    region = default_region(MODEL, "base", 0)
    with pytest.raises(ValueError, match="objective"):
        search_region(cases, region, objective="max")
    with pytest.raises(ValueError, match="region"):
        search_region(cases, "base")
    with pytest.raises(ValueError, match="starts"):
        search_region(cases, region, starts=0)
    with pytest.raises(ValueError, match="seed"):
        search_region(cases, region, seed=-1)


# -- the three classes ---------------------------------------------------------------------


def _hexaglide():
    from study_helpers import hexaglide_description

    model = ftjam.manipulator_from_dict(hexaglide_description(6))
    return model, model.sample_poses(6, seed=4)


def test_a_leg_on_its_own_line_of_force_restores_nothing_within_the_precision():
    """The Hexaglide's leg (link 3) carries the leg's force line: every point of its segment,
    written with six digits, lies on it within rounding, so no point restores a case (the
    study's zero rule); the slider's carriage (link 1) beside it does."""
    model, poses = _hexaglide()
    leg = search_location(model, poses, 0, 3, candidates=False, samples=21)
    assert leg.score == -np.inf and leg.axis is None and leg.n_unrestorable == leg.cases.K
    side = next(loc for loc in model.backup_locations if loc.name == "slider_side")
    U = model.description.branches[0].points[1]  # the universal joint on the carriage
    P = np.asarray(side.local_point(0))
    region = ftjam.regions.segment_region(P, U + 2 * (P - U))  # 5 to 10 cm beside it
    carriage = search_location(model, poses, 0, 1, region=region, candidates=False, samples=21)
    assert np.isfinite(carriage.score) and carriage.n_unrestorable == 0


def test_the_search_classifies_its_optimum_and_ranks_it_with_the_candidates():
    model, poses = _hexaglide()
    r = search_location(model, poses, 0, 0, samples=41, max_speed_ratio=10, max_torque_ratio=10)
    assert r.n_restored + r.n_marginal + r.n_unrestorable == r.cases.K
    assert r.restores_all == (r.n_restored == r.cases.K)
    ranking = r.ranking()
    assert {c["name"] for c in ranking} == {"search"} | {c["name"] for c in r.candidates}
    keys = [(c["n_restored"], c["n_restored"] + c["n_marginal"], c["unit_free"]) for c in ranking]
    assert keys == sorted(keys, reverse=True)
    # the optimum's lever arms are several times the platform's radius: a backup that may
    # carry at most twice the slider's force restores them outside the band only
    free = ftjam.failure.unit_free_ratios(
        r.cases.rule.ratios(r.cases.rows(r.point), r.cases.d, r.cases.floors, r.axis),
        r.cases.units, r.length,
    )  # fmt: skip
    assert np.median(free) > 2
    narrow = search_location(model, poses, 0, 0, samples=41, max_torque_ratio=2,
                             candidates=False)  # fmt: skip
    assert narrow.n_marginal == int(np.count_nonzero(free > 2))
    assert narrow.n_marginal > 0 and narrow.n_restored < r.n_restored
    np.testing.assert_array_equal(narrow.point, r.point)  # the band ranks, it does not search
    assert r.to_dict()["n_marginal"] == r.n_marginal and r.to_dict()["ranking"]


@pytest.mark.parametrize(("branch", "link"), [(0, "link1"), (1, "forearm")])
def test_the_search_ranks_the_candidates_as_the_study_does(branch, link):
    """One ranking rule: with the paper's objective, the candidates of a location search come in
    the order of the study's ranking over the same poses, with the study's unit-free scores
    (the sum of log f over the cases with f > 0), so that locations restoring some cases only
    are not all tied at -inf."""
    from ftjam.regions import characteristic_length

    poses = POSES[:6]
    r = search_location(MODEL, poses, branch, link, objective="paper", samples=5)
    locs = [loc for loc in MODEL.backup_locations]
    locs.append(ftjam.BackupLocation(f"slider on {link}", link, type="P"))
    study = ftjam.run_study(poses, MODEL, [branch], locs,
                            length=characteristic_length(MODEL))  # fmt: skip
    rows = [c for c in r.ranking() if c["name"] != "search"]
    assert [c["name"] for c in rows] == list(study.ranking(branch))
    labels = study.rank_labels(branch)
    for c in rows:
        res = study.results[branch, c["name"]]
        np.testing.assert_allclose(c["unit_free"], res.unit_free_log_w_restored, rtol=1e-9)
        assert c["n_restored"] == res.n_restored and c["n_marginal"] == res.n_marginal
    # the ranks agree within the candidates (the search's row may shift their numbers)
    partial = [c for c in rows if 0 < c["n_restored"] + c["n_marginal"] < r.cases.K]
    assert partial, "no candidate restores some cases only: the case this test is about"
    assert all(np.isfinite(c["unit_free"]) for c in partial)
    ties = {c["rank"] for c in rows if c["rank"].endswith("=")}
    assert {labels[c["name"]].endswith("=") for c in rows if c["rank"] in ties} <= {True}
