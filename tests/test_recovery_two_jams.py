"""Two jams along a path (ftjam.recovery.simulate_jams through simulate_jam(jams=...)).

The checks: at a jam taken together the ratio of determinants is the literal one (the jammed
columns of the healthy branch Jacobians replaced by the backups' columns, built here from the
simulation's backup frames, never from its chains); at two instants the ratio at the second jam
is the ratio before it times the second jam's own; the first chain of two jams in two branches
follows the path exactly as a single jam does; the statuses stop at the first actuation
singularity.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import ftjam
from conftest import fewer_examples
from ftjam.failure import RestorationRule
from ftjam.recovery import JamsSimulation, RecoveryStatus, circle_path, simulate_jam
from ftjam.screws import prismatic_column, revolute_column
from ftjam.study import branch_pair, study_location

MODEL = ftjam.example_manipulator()
POSES, TIMES = circle_path(MODEL, n=11)  # instants 0.0, 1.0, ..., 10.0 s


def _columns(sim, k):
    """The backups' twist columns at instant ``k``, from the simulation's backup frames."""
    out = []
    for n, jam in enumerate(sim.jams):
        a, A = sim.backup_axes[k, n], sim.backup_points[k, n]
        c = (
            prismatic_column(a)
            if jam.backup_type == "P"
            else revolute_column(a, sim.poses[k, 3:] - A)
        )
        out.append((jam.branch, jam.joint, c))
    return out


def _literal_ratio(model, pose, backups):
    """``|det J_a'| / |det J_a|`` with each backup's column in its jammed joint's place."""
    J = model.branch_jacobians(pose)
    Jn = J.copy()
    for b, j, c in backups:
        Jn[b][:, j] = c

    def rows(Js):
        return np.vstack([np.linalg.inv(Js[i])[list(a)] for i, a in enumerate(model.active)])

    return abs(np.linalg.det(rows(J)) / np.linalg.det(rows(Jn)))


@pytest.fixture(scope="module", name="single")
def single_fixture():
    """The jam of joint 2 of branch 0 at 3 s, backup at A (s_opt), alone."""
    return simulate_jam(MODEL, POSES, TIMES, branch=0, joint=2, at=3.0, location="A")


def test_together_in_two_branches_the_ratio_is_the_product_and_the_literal_one(single):
    sim = simulate_jam(MODEL, POSES, TIMES, jams=[(0, 2, 3.0, "A"), (1, 0, 3.0, "A")])
    other = simulate_jam(MODEL, POSES, TIMES, branch=1, joint=0, at=3.0, location="A")
    assert isinstance(sim, JamsSimulation) and not sim.same_branch
    k = sim.jams[0].index
    assert k == sim.jams[1].index == 3 and sim.followed[k]
    assert sim.det_ratio[k] == pytest.approx(single.det_ratio[k] * other.det_ratio[k], rel=1e-9)
    literal = _literal_ratio(MODEL, POSES[k], _columns(sim, k))
    assert sim.det_ratio[k] == pytest.approx(literal, rel=1e-9)
    assert abs(sim.jams[0].ratio) * abs(sim.jams[1].ratio) == pytest.approx(literal, rel=1e-7)


def test_at_two_instants_the_first_chain_follows_as_one_jam_does(single):
    sim = simulate_jam(MODEL, POSES, TIMES, jams=[(1, 0, 6.0, "A"), (0, 2, 3.0, "A")])
    assert [(j.branch, j.joint) for j in sim.jams] == [(0, 2), (1, 0)]  # in the order they happen
    k1, k2 = sim.jams[0].index, sim.jams[1].index
    assert (k1, k2) == (3, 6)
    both = sim.followed & single.followed
    np.testing.assert_allclose(sim.backup_values[both, 0], single.backup_value[both], atol=1e-9)
    np.testing.assert_allclose(sim.det_ratio[k1:k2], single.det_ratio[k1:k2], rtol=1e-9)
    # at the second jam: the ratio before it times the second jam's own, and the literal one
    assert sim.det_ratio[k2] == pytest.approx(
        single.det_ratio[k2] * abs(sim.jams[1].ratio), rel=1e-7
    )
    assert np.all(sim.backup_values[:k2, 1] == 0)
    assert np.isnan(sim.backup_points[:k1]).all()


def test_together_in_one_branch_the_ratio_is_the_literal_one_at_the_pairs_axes():
    locs = {loc.name: loc for loc in MODEL.backup_locations}
    jams = [(0, 0, 4.0, "A"), (0, 2, 4.0, "link1_mid")]
    sim = simulate_jam(MODEL, POSES, TIMES, jams=jams)
    assert sim.same_branch
    assert [j.axis_source for j in sim.jams] == ["pair", "pair"]
    pair = branch_pair(MODEL, POSES, 0, (0, 2), (locs["A"], locs["link1_mid"]), RestorationRule())
    np.testing.assert_allclose(sim.jams[0].axis, pair.axes[0], atol=1e-12)
    np.testing.assert_allclose(sim.jams[1].axis, pair.axes[1], atol=1e-12)
    k = sim.jams[0].index
    assert sim.followed[k]
    literal = _literal_ratio(MODEL, POSES[k], _columns(sim, k))
    assert sim.det_ratio[k] == pytest.approx(literal, rel=1e-9)
    # the pair study's ratio at that pose (the same axes): the same number
    assert pair.f[k] == pytest.approx(literal, rel=1e-9)


def _s_opt(branch, name):
    loc = {x.name: x for x in MODEL.backup_locations}[name]
    return study_location(MODEL, POSES, branch, loc).s_opt


def test_at_two_instants_in_one_branch_the_second_ratio_multiplies_the_first():
    a1, a2 = _s_opt(0, "A"), _s_opt(0, "link1_end")
    sim = simulate_jam(
        MODEL, POSES, TIMES, jams=[(0, 2, 2.0, "A", a1), (0, 0, 5.0, "link1_end", a2)]
    )
    alone = simulate_jam(MODEL, POSES, TIMES, branch=0, joint=2, at=2.0, location="A", axis=a1)
    k1, k2 = sim.jams[0].index, sim.jams[1].index
    assert (k1, k2) == (2, 5) and sim.followed.all()
    assert [j.axis_source for j in sim.jams] == ["given", "given"]
    np.testing.assert_allclose(sim.det_ratio[k1:k2], alone.det_ratio[k1:k2], rtol=1e-9)
    np.testing.assert_allclose(sim.backup_values[:k2, 0], alone.backup_value[:k2], atol=1e-12)
    assert sim.det_ratio[k2] == pytest.approx(
        alone.det_ratio[k2] * abs(sim.jams[1].ratio), rel=1e-7
    )
    assert np.all(sim.backup_values[:k2, 1] == 0)
    # both backups move after the second jam, the first one from where it was
    assert np.all(np.isfinite(sim.backup_values[k2:])) and sim.backup_rates[k2 + 1, 1] != 0


def test_the_same_location_and_axis_twice_is_a_singular_reconfiguration():
    """Two backups at one point with one axis are one column twice: f = 0, nothing is solved."""
    a1 = _s_opt(0, "A")
    sim = simulate_jam(MODEL, POSES, TIMES, jams=[(0, 2, 2.0, "A", a1), (0, 0, 5.0, "A", a1)])
    assert (sim.status[5:] == RecoveryStatus.SINGULAR_RECONFIGURATION).all()
    assert (sim.status[2:5] == RecoveryStatus.FOLLOWED).all()
    assert abs(sim.jams[1].ratio) < 1e-12
    assert np.isnan(sim.det_ratio[5:]).all()


def test_following_stops_at_the_first_actuation_singularity_before_the_second_jam():
    """A first backup whose chain reaches an actuation singularity at instant 4 (axis z at A):
    the two jams stop there as the single jam does, and the second jam is never reached."""
    alone = simulate_jam(MODEL, POSES, TIMES, branch=0, joint=2, at=2.0, location="A",
                         axis=[0, 0, 1])  # fmt: skip
    assert alone.stopped_at is not None
    late = float(TIMES[alone.stopped_at + 1])
    sim = simulate_jam(MODEL, POSES, TIMES, jams=[(0, 2, 2.0, "A", [0, 0, 1]), (1, 0, late, "A")])
    assert sim.stopped_at == alone.stopped_at
    np.testing.assert_array_equal(sim.status, alone.status)
    assert (sim.status[sim.stopped_at :] == RecoveryStatus.ACTUATION_SINGULAR).all()
    assert np.isnan(sim.jams[1].ratio)
    assert np.isnan(sim.det_ratio[sim.stopped_at :]).all()
    assert sim.failures()[0][2] == RecoveryStatus.ACTUATION_SINGULAR


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"jams": [(0, 2, 3.0, "A")]}, "jams must hold two jams"),
        ({"jams": [(0, 2, 3.0, "A"), (0, 2, 4.0, "A")]}, "two different joints"),
        ({"jams": [(0, 2, 3.0, "A"), (0, 1, 4.0, "A")]}, "jams\\[1\\]: joint = 1 is not an active"),
        ({"jams": [(0, 2, 3.0, "A"), (1, 0, 4.0, "nowhere")]}, "jams\\[1\\]: location 'nowhere'"),
        ({"jams": [(0, 2, 3.0, "A"), (1, 0)]}, "jams\\[1\\] must be"),
        ({"jams": [(0, 2, 3.0, "A"), (1, 0, 4.0, "A", [0, 0, 0])]}, "axis"),
        ({"jams": [(0, 2, 3.0, "A"), (1, 0, 40.0, "A")]}, "at = 40.0 must lie within"),
        ({"jams": [(0, 2, 3.0, "A"), (1, 0, 4.0, "A")], "branch": 0}, "not branch too"),
        ({"joint": 2, "at": 3.0, "location": "A"}, "branch must be given"),
    ],
)
def test_bad_jams_are_refused_with_the_argument_named(kwargs, message):
    with pytest.raises(ValueError, match=message):
        simulate_jam(MODEL, POSES, TIMES, **kwargs)


def test_the_summary_is_json_ready():
    import json

    sim = simulate_jam(MODEL, POSES, TIMES, jams=[(0, 2, 3.0, "A"), (1, 0, 6.0, "A")])
    data = json.loads(json.dumps(sim.to_dict()))
    assert [j["index"] for j in data["jams"]] == [3, 6]
    assert len(data["det_ratio"]) == sim.T
    assert data["det_ratio_after_both"]["min"] <= data["det_ratio_after_both"]["max"]


def test_simulate_jams_alone_is_simulate_jam_with_jams():
    from ftjam.recovery import simulate_jams

    jams = [(0, 2, 3.0, "A"), (1, 0, 6.0, "A")]
    a = simulate_jams(MODEL, POSES, TIMES, jams)
    b = simulate_jam(MODEL, POSES, TIMES, jams=jams)
    np.testing.assert_array_equal(a.status, b.status)
    np.testing.assert_array_equal(a.det_ratio, b.det_ratio)


@fewer_examples(15)
@given(st.floats(0.0, 10.0), st.sampled_from([(1, 0), (1, 2), (2, 0)]))
def test_jams_together_in_two_branches_multiply_at_any_time(at, second):
    """At any time, two jams taken together in two branches: the product of their own ratios is
    the literal ratio of jams_ratio_det at the jam's pose, with the backups' columns there."""
    from ftjam.failure import jams_ratio_det

    jams = [(0, 2, at, "A"), (*second, at, "A")]
    sim = simulate_jam(MODEL, POSES, TIMES, jams=jams)
    pose = sim.jams[0].pose
    loc = {x.name: x for x in MODEL.backup_locations}["A"]
    cols = []
    for jam in sim.jams:
        A = loc.position(MODEL, pose, jam.branch)
        a = loc.R_r(MODEL, pose, None, jam.branch) @ jam.axis
        cols.append(revolute_column(a, pose[3:] - A))
    literal = jams_ratio_det(
        MODEL.branch_jacobians(pose), MODEL.active, [(j.branch, j.joint) for j in sim.jams], cols
    )
    assert abs(sim.jams[0].ratio * sim.jams[1].ratio) == pytest.approx(literal, rel=1e-10)


#: A jam of each catalogue model (its active joint and a restorable location), as the
#: simulation command's tests take them.
CATALOGUE_JAMS = {"paper-3rrrs": (2, "A"), "gough-stewart": (2, "base_out"), "6-rus": (0, "A")}


@pytest.mark.parametrize("name", list(CATALOGUE_JAMS))
def test_two_jams_together_and_at_two_instants_on_every_catalogue_model(name):
    """Jams of branches 0 and 1: the ratio at a joint jam is the literal one and the product of
    the single jams'; jammed one after the other, the second jam's ratio multiplies the first
    chain's."""
    model = (
        ftjam.example_manipulator() if name == "paper-3rrrs" else ftjam.builtin_manipulator(name)
    )
    joint, location = CATALOGUE_JAMS[name]
    poses, times = circle_path(model, n=11)
    together = simulate_jam(
        model, poses, times, jams=[(0, joint, 3.0, location), (1, joint, 3.0, location)]
    )
    k = together.jams[0].index
    assert together.followed[k] and not together.same_branch
    literal = _literal_ratio(model, poses[k], _columns(together, k))
    assert together.det_ratio[k] == pytest.approx(literal, rel=1e-9)
    singles = [
        simulate_jam(model, poses, times, branch=b, joint=joint, at=3.0, location=location)
        for b in (0, 1)
    ]
    product = singles[0].det_ratio[k] * singles[1].det_ratio[k]
    assert together.det_ratio[k] == pytest.approx(product, rel=1e-9)
    apart = simulate_jam(
        model, poses, times, jams=[(0, joint, 3.0, location), (1, joint, 6.0, location)]
    )
    k2 = apart.jams[1].index
    assert apart.followed[k2]
    # before the second jam the first chain moves as the single jam's does; at it, the second
    # jam's own ratio multiplies that
    np.testing.assert_allclose(apart.det_ratio[k:k2], singles[0].det_ratio[k:k2], rtol=1e-9)
    assert apart.det_ratio[k2] == pytest.approx(
        singles[0].det_ratio[k2] * abs(apart.jams[1].ratio), rel=1e-7
    )
