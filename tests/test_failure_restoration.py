"""The restoration rule: the zero rule within a description's precision (bounded by perturbing
every number of a description within it), the same decision on symmetric legs, the actuator
band and the torque of eq. (23) checked against the jam simulation.

The room ``ftjam.failure._restoration``.
"""

from importlib import resources

import numpy as np
import pytest
import tomllib
from hypothesis import given
from hypothesis import strategies as st
from study_helpers import hexaglide_description

import ftjam
from conftest import fewer_examples
from ftjam.catalogue import manipulator_from_dict
from ftjam.failure import (
    MARGINAL,
    RESTORED,
    UNRESTORABLE,
    RestorationRule,
    torque_ratios,
    unit_free_ratios,
)
from ftjam.study import failure_cases, run_study

#: Keys whose values are not geometry (left alone by the perturbation).
_NOT_GEOMETRY = {"active", "name", "type", "link", "workspace", "home_joint_values", "precision"}


def _perturbed(data, eps, rng):
    """Every number of the geometry times ``1 + u``, ``|u| <= eps``: a description as it might
    have been written within its precision."""
    if isinstance(data, dict):
        return {k: v if k in _NOT_GEOMETRY else _perturbed(v, eps, rng) for k, v in data.items()}
    if isinstance(data, list):
        return [_perturbed(v, eps, rng) for v in data]
    if isinstance(data, float | int) and not isinstance(data, bool):
        return float(data) * (1.0 + eps * rng.uniform(-1.0, 1.0))
    return data


def _catalogue_dict(name):
    text = resources.files("ftjam.manipulators").joinpath(f"{name}.toml").read_text()
    return tomllib.loads(text)


_SOURCES = {
    "hexaglide": lambda: hexaglide_description(17),
    "paper-3rrrs": lambda: _catalogue_dict("paper-3rrrs"),
    "gough-stewart": lambda: _catalogue_dict("gough-stewart"),
    "6-rus": lambda: _catalogue_dict("6-rus"),
}


@pytest.mark.parametrize("name", sorted(_SOURCES))
@fewer_examples(15)  # a study of a perturbed description per example
@given(seed=st.integers(0, 2**32 - 1))
def test_numbers_moved_within_the_precision_move_no_ratio_past_the_zero_rule(name, seed):
    """The derivation of the zero rule, checked: move every number of a description by up to
    its precision (six digits: a relative 5e-6) and no |B_g s| at any location and axis moves
    by more than theta |B_g| + c delta |F_g|, the threshold of the rule."""
    exact = manipulator_from_dict(_SOURCES[name]())
    poses = exact.sample_poses(6, seed=1)
    rng = np.random.default_rng(seed)
    moved = manipulator_from_dict(_perturbed(_SOURCES[name](), 5e-6, rng))
    rule = RestorationRule.for_model(moved)
    axes = rng.normal(size=(16, 3))
    axes /= np.linalg.norm(axes, axis=1)[:, None]
    checked = 0
    for branch in range(exact.n_branches):
        for loc_e, loc_m in zip(exact.backup_locations, moved.backup_locations, strict=True):
            if loc_e.branch_points is not None and loc_e.local_point(branch) is None:
                continue
            a, b = (
                failure_cases(exact, poses, branch, loc_e),
                failure_cases(moved, poses, branch, loc_m),
            )
            change = np.abs(np.abs(axes @ a.B.T) - np.abs(axes @ b.B.T))
            bound = rule.angle * np.linalg.norm(b.B, axis=1) + rule.floors(b.force, loc_m.type)
            assert np.all(change <= bound), (
                name,
                branch,
                loc_e.name,
                float((change / bound).max()),
            )
            checked += 1
    assert checked >= exact.n_branches * 2


def _symmetric_poses():
    """Poses that the legs of the Hexaglide see alike: the home pose raised and lowered (the
    legs are images of each other by turns of 120 degrees and mirrors)."""
    return np.array([[0.0, 0.0, 0.0, 0.0, 0.0, z] for z in (0.48, 0.5, 0.52)])


def test_the_six_symmetric_legs_of_a_rounded_description_decide_alike():
    """A point on each leg's line of force by construction (``leg_mid``), written with six
    digits, lies off the line by rounding: it is unrestorable on all six legs, and every other
    location is decided alike on the six legs and as on the exact description."""
    rounded = manipulator_from_dict(hexaglide_description(6))
    exact = manipulator_from_dict(hexaglide_description(17))
    poses = _symmetric_poses()
    res, ref = run_study(poses, rounded), run_study(poses, exact)
    names = [loc.name for loc in rounded.backup_locations]
    for name in names:
        classes = {tuple(res.results[b, name].classes) for b in range(6)}
        assert len(classes) == 1, name  # one decision on the six legs
        assert classes == {tuple(ref.results[0, name].classes)}, name
    for b in range(6):
        r = res.results[b, "leg_mid"]
        assert r.n_unrestorable == r.cases.K == 3 and r.s_opt is None and r.n_restored == 0
        assert res.results[b, "rail_end"].n_restored == 3
    # the ratios the rule sets to zero are rounding noise: a millionth of the platform's radius
    cases = failure_cases(rounded, poses, 0, rounded.backup_locations[names.index("leg_mid")])
    noise = np.linalg.norm(cases.B, axis=1) / cases.d
    assert 0 < noise.max() < 1e-5 * rounded.length_scale


def test_a_stated_precision_length_decides_what_lies_on_a_line():
    """``slider_side`` lies 5 cm beside the leg's universal joint: a backup there with
    the default six digits, none when the description says each coordinate is known within
    1 cm (the zero rule's point term is then 4 sqrt(3) cm = 6.9 cm times |F|, more than 5 cm
    times |F|); ``rail_end``, about 16 cm from the line, is still a backup."""
    data = hexaglide_description(6)
    poses = _symmetric_poses()
    plain = run_study(poses, manipulator_from_dict(data), branches=[0])
    vague = manipulator_from_dict({**data, "precision": {"length": 0.01}})
    assert vague.description.precision.stated and vague.description.precision.length == 0.01
    coarse = run_study(poses, vague, branches=[0])
    assert plain.results[0, "slider_side"].n_unrestorable == 0
    assert coarse.results[0, "slider_side"].n_unrestorable == 3
    assert coarse.results[0, "rail_end"].n_unrestorable == 0  # far from the line: still one


def test_the_rule_is_the_same_in_millimetres():
    data = hexaglide_description(6)
    mm = {
        **data,
        "home_pose": [*data["home_pose"][:3], *(1000 * x for x in data["home_pose"][3:])],
        "workspace": {
            k: [*v[:3], *(1000 * x for x in v[3:])] for k, v in data["workspace"].items()
        },
        "branches": [_scaled(b, 1000.0) for b in data["branches"]],
    }
    poses = _symmetric_poses()
    m, k = manipulator_from_dict(data), manipulator_from_dict(mm)
    res_m, res_k = run_study(poses, m), run_study(poses * [1, 1, 1, 1000, 1000, 1000], k)
    for key, r in res_m.results.items():
        np.testing.assert_array_equal(r.classes, res_k.results[key].classes)
        np.testing.assert_allclose(r.torque_ratios, res_k.results[key].torque_ratios, rtol=1e-6)
    for b in range(6):
        assert res_m.ranking(b) == res_k.ranking(b)


def _scaled(branch, c):
    def pts(joint):
        return {**joint, "point": [c * x for x in joint["point"]]} if "point" in joint else joint

    return {
        **branch,
        "joints": [pts(j) for j in branch["joints"]],
        "base_point": [c * x for x in branch["base_point"]],
        "backups": [pts(b) for b in branch["backups"]],
    }


# -- the actuator band ---------------------------------------------------------------------


@given(
    f=st.lists(st.floats(0.0, 50.0), min_size=2, max_size=8).filter(lambda v: len(v) % 2 == 0),
    speed=st.floats(0.5, 20.0),
    torque=st.floats(0.5, 40.0),
)
def test_the_band_classifies_by_speed_and_torque_and_widening_it_demotes_nothing(f, speed, torque):
    f = np.array(f)
    pose = np.arange(f.size) // 2
    rule = RestorationRule(max_speed_ratio=speed, max_torque_ratio=torque)
    classes = rule.classify(f, ["1"] * f.size, pose, 2)
    total = f.reshape(-1, 2).sum(axis=1)[pose]
    expected = np.where(
        f == 0, UNRESTORABLE, np.where((f >= 1 / speed) & (total <= torque), RESTORED, MARGINAL)
    )
    np.testing.assert_array_equal(classes, expected)
    wider = RestorationRule(max_speed_ratio=2 * speed, max_torque_ratio=2 * torque)
    assert np.all(wider.classify(f, ["1"] * f.size, pose, 2) >= classes)


def test_unit_free_ratios_and_torque_ratios():
    np.testing.assert_allclose(
        unit_free_ratios([0.1, 3.0, 2.0], ["m", "1/m", "1"], 0.5), [0.2, 1.5, 2]
    )
    np.testing.assert_allclose(
        torque_ratios([0.5, 0.25, 2.0, 1.0], [1, 1, 0, 0], 2), [0.75, 0.75, 3, 3]
    )
    with pytest.raises(ValueError, match="all 2 active joints"):
        torque_ratios([0.5, 0.25, 2.0], [0, 0, 1], 2)
    with pytest.raises(ValueError, match="units"):
        unit_free_ratios([0.1], ["cm"], 0.5)


def test_the_torque_of_eq_23_is_the_simulations():
    """tau_r = f_s tau_j + alpha tau_l: the jam simulation's torques (J_a^T w in service, of
    ftjam.recovery) under two loads give f_s and alpha; |alpha| is the ratio of the case
    "joint 3 jams" at that pose, location and axis, as the restoration rule takes it."""
    from ftjam.recovery import circle_path

    model = ftjam.example_manipulator()
    poses, times = circle_path(model, n=41, fraction=0.3)
    at = float(times[13])  # the jam at an instant: the branch is as healthy there
    sim = ftjam.simulate_jam(model, poses, times, branch=0, joint=0, at=at, location="A")
    k, slot = sim.jam_index, sim.slot
    assert k == 13 and sim.jam_time == at
    w = np.array([[0.5, 0.0, 0.0, 0.0, 0.0, -50.0], [0.0, 0.3, -0.2, 20.0, 5.0, 10.0]])
    healthy = np.array([sim.active_torques(x, healthy=True)[k] for x in w])
    service = np.array([sim.active_torques(x)[k] for x in w])
    f_s, alpha = np.linalg.solve(healthy[:, [slot, slot + 1]], service[:, slot])
    loc = next(loc for loc in model.backup_locations if loc.name == "A")
    cases = failure_cases(model, poses[k : k + 1], 0, loc)
    rule = RestorationRule.for_model(model)
    f = rule.ratios(cases.B, cases.d, rule.floors(cases.force), sim.axis)
    np.testing.assert_allclose(f, [abs(f_s), abs(alpha)], rtol=1e-9)
    np.testing.assert_allclose(abs(f_s), abs(sim.jam_ratio), rtol=1e-9)
    np.testing.assert_allclose(torque_ratios(f, [0, 0], 2), abs(f_s) + abs(alpha), rtol=1e-9)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"point_error": -1.0}, "point_error must be a number >= 0"),
        ({"angle_error": 1.5}, "angle_error must be a number >= 0 and below 1.0"),
        ({"angle_error": float("nan")}, "angle_error"),
        ({"length": 0.0}, "length must be a positive length"),
        ({"max_speed_ratio": 0.0}, "max_speed_ratio must be a positive number"),
        ({"max_torque_ratio": -2.0}, "max_torque_ratio must be a positive number"),
        ({"max_torque_ratio": "ten"}, "max_torque_ratio must be a positive number"),
    ],
)
def test_a_bad_rule_is_refused(kwargs, message):
    with pytest.raises(ValueError, match=message):
        RestorationRule(**kwargs)


def test_no_bound_is_allowed_and_states_itself():
    rule = RestorationRule(max_speed_ratio=np.inf, max_torque_ratio=np.inf)
    assert rule.classify([1e-3, 0.0], ["1", "1"], [0, 1], 1).tolist() == [RESTORED, UNRESTORABLE]
    assert "rate <= inf x" in rule.describe()
    with pytest.raises(ValueError, match="backup"):
        rule.floors([1.0], "S")
