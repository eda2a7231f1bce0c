"""The results of a study: the ranking by eq. (20), cases restored, ties, the table and the
output's units.

The room ``ftjam.study._results``.
"""

import numpy as np
import pytest
from study_helpers import (
    LOCATIONS,
    poses_fixture,  # noqa: F401 (the fixture ``poses``)
)

import ftjam
from ftjam.model import EXAMPLE_POSE, LOCATION_A
from ftjam.study import run_study


def test_ranking_follows_eq_20_and_unrestorable_locations_come_last(poses):
    res = run_study(poses, branches=[0, 1])
    for b in (0, 1):
        order = res.ranking(b)
        scores = [res.results[b, n].log_w_opt for n in order]
        assert scores == sorted(scores, reverse=True)
        assert res.best_location(b) == order[0]
        assert sorted(order) == sorted(loc.name for loc in LOCATIONS)
    # jam of joint 1 leaves a force along the forearm: no backup on its line helps
    for name in ("link1_end", "forearm_quarter", "forearm_mid"):
        r = res.results[0, name]
        assert r.log_w_opt == -np.inf
        np.testing.assert_array_equal(r.restorable, r.cases.joint != 0)
        assert np.all(r.f_opt[r.cases.joint == 0] == 0.0)
        assert np.all(r.f_opt[r.cases.joint == 2] > 0.0)
    assert np.isfinite(res.results[0, "A"].log_w_opt)
    with pytest.raises(ValueError, match="was not studied"):
        res.ranking(2)


def test_ratio_units_in_the_study_output():
    gs = ftjam.builtin_manipulator("gough-stewart")
    res = run_study(gs.sample_poses(3, seed=1), gs, locations=gs.backup_locations[:2])
    rows = res.to_dict()["results"]
    assert len(rows) == 6 * 2 and {r["unit"] for r in rows} == {"m"}
    example = run_study([EXAMPLE_POSE], branches=[0], locations=[LOCATION_A]).to_dict()
    assert example["results"][0]["unit"] == "1" and example["model"] == "paper-3rrrs"


# -- rankings that mean what they say -----------------------------------------------------


def _location_result(name, B, d, branch=0):
    """A LocationResult of made-up cases (zero rows of B: cases no axis restores)."""
    from ftjam.model import BackupLocation
    from ftjam.study import FailureCases, LocationResult

    B, d = np.asarray(B, float), np.asarray(d, float)
    K = B.shape[0]
    loc = BackupLocation(name, 0)
    cases = FailureCases(B, d, np.arange(K) // 2, np.tile([0, 2], K // 2), branch, loc)
    restorable = np.linalg.norm(B, axis=1) > 0
    combined = ftjam.combine(B[restorable], d[restorable]) if restorable.any() else None
    return LocationResult(branch, loc, cases, combined, restorable, 0.0)


def _table_rows(lines):
    """The rows of a location table: the lines after its column header."""
    header = next(k for k, line in enumerate(lines) if line.startswith("rank "))
    return [line for line in lines[header + 1 :] if not line.startswith("no location")]


def _made_up_study(*locations):
    from ftjam.study import StudyResult

    results = {(0, r.location.name): r for r in locations}
    return StudyResult(poses=np.zeros((2, 6)), results=results, model_name="made-up")


_ONES = np.ones(4)


#: four cases along one direction; scaled rows give worse (finite) scores
_ALL = np.array([[1.0, 0.1, 0.0], [1.0, -0.1, 0.0], [1.0, 0.0, 0.1], [1.0, 0.0, -0.1]])


_THREE = np.array([[1.0, 0.1, 0.0], [1.0, -0.1, 0.0], [1.0, 0.0, 0.1], [0.0, 0.0, 0.0]])


_ONE = np.array([[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]])


def test_locations_that_restore_every_case_rank_first_then_by_cases_restored():
    """Two locations that each leave a case unrestored have log w_opt = -inf; the one that
    restores more cases ranks first, whatever their names, and the ones that restore every
    case rank above both, by eq. (20)."""
    study = _made_up_study(
        _location_result("a_one", _ONE, _ONES),  # first by name among the -inf scores
        _location_result("b_three", _THREE, _ONES),
        _location_result("c_all_weak", 0.5 * _ALL, _ONES),
        _location_result("d_all", _ALL, _ONES),
    )
    r = study.results
    assert [r[0, n].n_restored for n in ("a_one", "b_three", "c_all_weak", "d_all")] == [1, 3, 4, 4]
    assert [r[0, n].restores_all for n in ("a_one", "b_three", "d_all")] == [False, False, True]
    assert r[0, "a_one"].log_w_opt == r[0, "b_three"].log_w_opt == -np.inf
    assert study.ranking(0) == ["d_all", "c_all_weak", "b_three", "a_one"]
    assert study.best_location(0) == "d_all" and study.restores_all(0)
    assert study.restoring_locations(0) == ["d_all", "c_all_weak"]
    assert study.ties(0) == []
    assert r[0, "d_all"].log_w_restored == pytest.approx(r[0, "d_all"].log_w_opt)


def test_a_branch_where_no_location_restores_every_case_says_so():
    study = _made_up_study(
        _location_result("a_one", _ONE, _ONES), _location_result("b_three", _THREE, _ONES)
    )
    assert not study.restores_all(0) and study.restoring_locations(0) == []
    assert study.best_location(0) == "b_three"
    table = ftjam.study.location_table(study, 0).splitlines()
    assert table[-1] == "no location restores every case of branch 0 within the band"
    assert _table_rows(table)[0].split()[:3] == ["1", "b_three", "R"]
    assert "3/4" in _table_rows(table)[0]
    out = study.to_dict()
    assert out["restores_all"] == {"0": False}
    rows = {row["location"]: row for row in out["results"]}
    assert (rows["b_three"]["n_restored"], rows["b_three"]["restores_all"]) == (3, False)


def test_tied_locations_are_flagged_and_ordered_by_name_in_the_table():
    study = _made_up_study(
        _location_result("twin_b", _ALL, _ONES),
        _location_result("twin_a", _ALL, _ONES),
        _location_result("weak", 0.5 * _ALL, _ONES),
    )
    assert study.ranking(0) == ["twin_a", "twin_b", "weak"]
    assert study.ties(0) == [("twin_a", "twin_b")]
    table = ftjam.study.location_table(study, 0).splitlines()
    assert [line.split()[0] for line in _table_rows(table)] == ["1=", "1=", "3"]
    assert all("4/4" in line for line in _table_rows(table))
    assert "no location restores" not in table[-1]


# -- the restoration rule and rankings across units ----------------------------------------


def _hexaglide():
    from study_helpers import hexaglide_description

    model = ftjam.manipulator_from_dict(hexaglide_description(6))
    return model, model.sample_poses(12, seed=4)


def test_locations_with_ratios_in_different_units_rank_by_the_unit_free_score():
    """A revolute backup of a jammed slider has ratios in metres, a prismatic one pure numbers:
    the ranking compares them divided by L^e; with a short L the revolute points come first
    although their raw log w_opt (in log metres) is far below the slider's."""
    model, poses = _hexaglide()
    short = run_study(poses, model, branches=[0], length=0.05)
    r = short.results
    assert r[0, "slider_P"].unit == "1" and r[0, "rail_end"].unit == "m"
    assert r[0, "slider_P"].log_w_opt > r[0, "rail_end"].log_w_opt  # raw: the slider first
    assert short.ranking(0).index("rail_end") < short.ranking(0).index("slider_P")
    order = short.ranking(0)
    keys = [(r[0, n].n_restored, r[0, n].n_restored_paper, r[0, n].unit_free_log_w_restored)
            for n in order]  # fmt: skip
    assert keys == sorted(keys, reverse=True)
    K = r[0, "rail_end"].cases.K
    np.testing.assert_allclose(
        r[0, "rail_end"].unit_free_log_w_opt, r[0, "rail_end"].log_w_opt - K * np.log(0.05)
    )
    assert "ratios in different units" in short.ranking_rule(
        0
    ) and "L = 0.05" in short.ranking_rule(0)
    # the platform's radius, the default: the slider's unit-free score is the larger
    default = run_study(poses, model, branches=[0])
    assert default.rule.length == pytest.approx(model.length_scale)
    assert default.ranking(0)[0] == "slider_P"
    assert "L = 0.2" in location_table_text(default)


def location_table_text(study):
    return ftjam.study.location_table(study, study.branches[0])


def test_the_actuator_band_makes_cases_marginal_and_ranks_within_it_first(poses):
    default = run_study(poses, branches=[1])
    narrow = run_study(poses, branches=[1], max_speed_ratio=1.25, max_torque_ratio=3.0)
    assert narrow.rule.max_speed_ratio == 1.25 and narrow.rule.max_torque_ratio == 3.0
    moved = 0
    for name in narrow.ranking(1):
        a, b = default.results[1, name], narrow.results[1, name]
        assert a.n_restored + a.n_marginal + a.n_unrestorable == a.cases.K
        assert b.n_restored + b.n_marginal + b.n_unrestorable == b.cases.K
        np.testing.assert_array_equal(a.f_opt, b.f_opt)  # the band decides, not the ratios
        assert b.n_restored_paper == a.n_restored_paper and b.n_restored <= a.n_restored
        ok = b.f_opt > 0
        inside = (b.speed_ratios <= 1.25) & (b.torque_ratios <= 3.0) & ok
        np.testing.assert_array_equal(b.classes == ftjam.failure.RESTORED, inside)
        moved += a.n_restored - b.n_restored
    assert moved > 0  # the narrow band demotes some cases to marginal
    counts = [narrow.results[1, n].n_restored for n in narrow.ranking(1)]
    assert counts == sorted(counts, reverse=True)
    rows = {row["location"]: row for row in narrow.to_dict()["results"]}
    assert {"n_marginal", "n_unrestorable", "restores_all_paper", "max_torque_ratio"} <= set(
        rows["A"]
    )
    assert narrow.to_dict()["restoration"]["max_speed_ratio"] == 1.25


def test_a_branch_with_two_active_joints_carries_both_ratios_as_torque(poses):
    """Eq. (23): the backup of the example's branch (joints 1 and 3 active) carries f_j plus
    |alpha| = the ratio of the other joint's case at the same pose."""
    r = run_study(poses, branches=[0], locations=[LOCATION_A]).results[0, "A"]
    by_pose = r.pose_ratios.sum(axis=1)
    np.testing.assert_allclose(r.torque_ratios, np.repeat(by_pose, 2))
    assert np.all(r.torque_ratios > r.unit_free_f_opt)
