"""The study of two jams at once (ftjam.study: run_pair_study, across_pair, branch_pair).

The independent check is the literal one: the ratio of the determinants of the stacked rows of
``J_a^{-1}`` with the jammed columns of each branch Jacobian replaced by the backups' columns,
built here from the model's branch Jacobians and the locations' points and axes, never from the
study's rows.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given

import ftjam
from conftest import fewer_examples, unit_vectors
from ftjam.failure import MARGINAL, RESTORED, UNRESTORABLE, RestorationRule
from ftjam.screws import prismatic_column, revolute_column
from ftjam.study import (
    across_pair,
    branch_pair,
    joint_pairs,
    location_pairs,
    pair_table,
    pair_unit,
    run_pair_study,
    run_study,
    sample_poses,
)

MODELS = {name: ftjam.builtin_manipulator(name) for name in ftjam.builtin_manipulators()}
MODELS["paper-3rrrs"] = ftjam.example_manipulator()
POSES = {name: sample_poses(3, 7, m) for name, m in MODELS.items()}
_STUDIES = {}


def _full_study(name):
    """The pair study of every branch and location of a model at two poses (computed once)."""
    if name not in _STUDIES:
        _STUDIES[name] = run_pair_study(POSES[name][:2], MODELS[name])
    return _STUDIES[name]


@pytest.fixture(scope="module", name="paper")
def paper_fixture():
    """The pairs of branches 0 and 1 of the paper's example at three poses, four locations."""
    m = MODELS["paper-3rrrs"]
    return run_pair_study(
        POSES["paper-3rrrs"], m, branches=[0, 1], locations=m.backup_locations[:4]
    )


def _column(model, pose, branch, location, axis):
    """The twist column of a backup at ``pose``: its point and its axis carried from the design."""
    A = location.position(model, pose, branch)
    a = location.R_r(model, pose, None, branch) @ np.asarray(axis, dtype=float)
    if location.type == "P":
        return prismatic_column(a)
    return revolute_column(a, np.asarray(pose[3:]) - A)


def _literal_ratio(model, pose, backups):
    """``|det J_a'| / |det J_a|`` with the columns of ``backups`` in the jammed joints' places.

    ``backups``: ``[(branch, joint, column), ...]``; each backup takes its jammed joint's column
    in its branch Jacobian and its row in the stacked rows of ``J_a^{-1}`` (eq. 6).
    """
    J = model.branch_jacobians(pose)
    Jn = J.copy()
    for b, j, c in backups:
        Jn[b][:, j] = c

    def rows(Js):
        return np.vstack([np.linalg.inv(Js[i])[list(a)] for i, a in enumerate(model.active)])

    return abs(np.linalg.det(rows(J)) / np.linalg.det(rows(Jn)))


def test_joint_pairs_cover_every_pair_of_active_joints_once():
    for name, m in MODELS.items():
        pairs = joint_pairs(m)
        n = sum(len(a) for a in m.active)
        assert len(pairs) == n * (n - 1) // 2, name
        assert len(set(pairs)) == len(pairs)
        for (b1, j1), (b2, j2) in pairs:
            assert j1 in m.active[b1] and j2 in m.active[b2]
            assert (b1, j1) < (b2, j2)


def test_location_pairs_are_unordered_with_the_same_location_twice():
    locs = MODELS["paper-3rrrs"].backup_locations
    pairs = location_pairs(locs)
    assert len(pairs) == len(locs) * (len(locs) + 1) // 2
    assert {(a.name, b.name) for a, b in pairs} >= {(loc.name, loc.name) for loc in locs}


def test_pair_unit_names_the_exponent():
    assert [pair_unit(e) for e in (-2, -1, 0, 1, 2)] == ["1/m^2", "1/m", "1", "m", "m^2"]


@pytest.mark.parametrize("name", sorted(MODELS))
def test_across_pairs_are_the_product_of_the_singles_and_the_literal_determinants(name):
    m, poses = MODELS[name], POSES[name]
    single = run_study(poses, m)
    for (b1, j1), (b2, j2) in joint_pairs(m):
        if b1 == b2:
            continue
        a1, a2 = m.active[b1].index(j1), m.active[b2].index(j2)
        for l1 in m.backup_locations[:2]:
            for l2 in m.backup_locations[:2]:
                r1, r2 = single.results[b1, l1.name], single.results[b2, l2.name]
                pair = across_pair(r1, a1, r2, a2)
                f1 = r1.f_opt.reshape(-1, len(m.active[b1]))[:, a1]
                f2 = r2.f_opt.reshape(-1, len(m.active[b2]))[:, a2]
                np.testing.assert_array_equal(pair.f, f1 * f2)
                c1 = r1.classes.reshape(-1, len(m.active[b1]))[:, a1]
                c2 = r2.classes.reshape(-1, len(m.active[b2]))[:, a2]
                np.testing.assert_array_equal(pair.classes, np.minimum(c1, c2))
                if pair.axes is None:
                    continue
                for g, pose in enumerate(single.poses):
                    if pair.f[g] == 0:
                        continue
                    cols = [
                        (b1, j1, _column(m, pose, b1, l1, pair.axes[0])),
                        (b2, j2, _column(m, pose, b2, l2, pair.axes[1])),
                    ]
                    literal = _literal_ratio(m, pose, cols)
                    assert pair.f[g] == pytest.approx(literal, rel=1e-9), (name, l1.name, l2.name)


@fewer_examples(2)
@given(unit_vectors(), unit_vectors())
def test_the_across_weight_separates_so_each_branch_single_optimum_is_the_pairs(s1, s2):
    """log w of every pair of jams of two branches = n2 log w1(s1) + n1 log w2(s2): the axes
    that maximize the pairs' weight are each branch's own (here on the rows, without rules)."""
    m = MODELS["paper-3rrrs"]
    single = run_study(POSES["paper-3rrrs"], m, branches=[0, 1], locations=m.backup_locations[:1])
    c1, c2 = single.results[0, "A"].cases, single.results[1, "A"].cases
    n1, n2 = c1.n_active, c2.n_active
    f1 = (np.abs(c1.B @ s1) / c1.d).reshape(-1, n1)
    f2 = (np.abs(c2.B @ s2) / c2.d).reshape(-1, n2)
    pair_log_w = np.sum(np.log(f1[:, :, None] * f2[:, None, :]))
    separated = n2 * np.sum(np.log(f1)) + n1 * np.sum(np.log(f2))
    assert pair_log_w == pytest.approx(separated, rel=1e-12, abs=1e-12)


def test_across_pair_refuses_one_branch():
    m = MODELS["paper-3rrrs"]
    single = run_study(POSES["paper-3rrrs"][:1], m, branches=[0], locations=m.backup_locations[:1])
    r = single.results[0, "A"]
    with pytest.raises(ValueError, match="different branches"):
        across_pair(r, 0, r, 1)


def test_branch_pair_refuses_joints_that_are_not_two_active_ones():
    m = MODELS["paper-3rrrs"]
    locs = m.backup_locations[:2]
    with pytest.raises(ValueError, match="two distinct active joints"):
        branch_pair(m, POSES["paper-3rrrs"], 0, (0, 0), locs, RestorationRule())
    with pytest.raises(ValueError, match="two distinct active joints"):
        branch_pair(m, POSES["paper-3rrrs"], 0, (0, 1), locs, RestorationRule())


def test_the_pair_classes_follow_the_ratios_and_the_band(paper):
    for rows in paper.pairs.values():
        for r in rows:
            assert np.all((r.classes == UNRESTORABLE) == (r.f == 0))
            band = (r.speed <= r.max_speed_ratio) & (r.torque <= r.max_torque_ratio)
            assert np.all((r.classes == RESTORED) == ((r.f > 0) & band))
            assert np.all((r.classes == MARGINAL) == ((r.f > 0) & ~band))
            assert np.all(r.f[r.zero] == 0)


def test_a_narrow_band_turns_restored_pairs_marginal(paper):
    m = MODELS["paper-3rrrs"]
    wide = paper
    narrow = run_pair_study(POSES["paper-3rrrs"], m, branches=[0, 1],
                            locations=m.backup_locations[:4], max_speed_ratio=1e-3)  # fmt: skip
    for k in wide.pairs:
        assert sum(r.n_restored for r in narrow.pairs[k]) == 0
        assert sum(r.n_restored_paper for r in narrow.pairs[k]) == sum(
            r.n_restored_paper for r in wide.pairs[k]
        )


@pytest.mark.parametrize("name", sorted(MODELS))
def test_the_pair_study_runs_on_every_catalogue_model(name):
    m = MODELS[name]
    res = _full_study(name)
    assert list(res.pairs) == joint_pairs(m)
    data = json.loads(json.dumps(res.to_dict()))
    assert data["jams"] == 2
    assert len(data["pairs"]) == len(res.pairs)
    for entry, rows in zip(data["pairs"], res.pairs.values(), strict=True):
        assert entry["best"] == rows[0].name
        n_loc = len(m.backup_locations)
        assert len(rows) == (n_loc * n_loc if rows[0].across else n_loc * (n_loc + 1) // 2)
    text = pair_table(res)
    assert len(text.splitlines()) >= 2 + len(res.pairs)
    unrestored = res.unrestored_pairs()
    if unrestored:
        assert "no location pair restores every case within the band of" in text
    else:
        assert "every pair of jams has a location pair that restores it" in text


def test_the_ranking_puts_the_location_pairs_that_restore_more_first(paper):
    for rows in paper.pairs.values():
        keys = [(r.n_restored, r.n_restored_paper) for r in rows]
        assert keys == sorted(keys, reverse=True)


@pytest.mark.parametrize("name", sorted(MODELS))
def test_every_pair_ratio_is_the_literal_one_of_jams_ratio_det(name):
    """On every catalogue model: each pair's ratio at its axes (in one branch and across), at
    every pose where it is not zero, equals ftjam.failure.jams_ratio_det to 1e-10."""
    from ftjam.failure import jams_ratio_det

    m = MODELS[name]
    res = _full_study(name)
    locs = {loc.name: loc for loc in m.backup_locations}
    checked = 0
    for jams, rows in res.pairs.items():
        for r in rows[:3]:
            if r.axes is None:
                continue
            for g, pose in enumerate(res.poses):
                if r.f[g] == 0:
                    continue
                cols = [
                    _column(m, pose, b, locs[n], s)
                    for (b, _), n, s in zip(jams, r.locations, r.axes, strict=True)
                ]
                literal = jams_ratio_det(m.branch_jacobians(pose), m.active, jams, cols)
                assert r.f[g] == pytest.approx(literal, rel=1e-10), (name, jams, r.name)
                checked += 1
    assert checked > 0


def test_the_same_location_twice_has_a_zero_ratio_for_one_axis_twice():
    """Two backups at one point with one axis: two equal columns, a zero determinant, while
    the pair's own axes (not parallel) restore."""
    from ftjam.failure import jams_ratio_det

    m = MODELS["paper-3rrrs"]
    loc = {x.name: x for x in m.backup_locations}["A"]
    pose = POSES["paper-3rrrs"][0]
    r = branch_pair(m, [pose], 0, (0, 2), (loc, loc), RestorationRule.for_model(m))
    assert r.f[0] > 0 and abs(float(np.dot(*r.axes))) < 1 - 1e-6
    c = _column(m, pose, 0, loc, r.axes[0])
    assert jams_ratio_det(
        m.branch_jacobians(pose), m.active, [(0, 0), (0, 2)], [c, c]
    ) == pytest.approx(0.0, abs=1e-9)


def test_a_larger_budget_certifies_the_axes_of_a_pair_in_one_branch():
    """The combination's budget: a small one leaves the bound open, a large one closes it, and
    the axes it certifies are at least as good as those the small budget found."""
    m = MODELS["paper-3rrrs"]
    locs = m.backup_locations[:2]
    rule = RestorationRule.for_model(m)
    small = branch_pair(m, POSES["paper-3rrrs"], 0, (0, 2), locs, rule, max_cells=500)
    large = branch_pair(m, POSES["paper-3rrrs"], 0, (0, 2), locs, rule, max_cells=400_000)
    assert large.certified and not small.certified
    assert large.log_w >= small.log_w - 1e-9
    assert large.bound <= small.bound + 1e-9
