"""The interactive notebook's logic, without a browser: the state and its numbers."""

from __future__ import annotations

import matplotlib
import numpy as np
import pytest

import ftjam
import ftjam.reproduction as rep
from ftjam.interactive import (
    POSE_NAMES,
    SLIDER_RANGES,
    format_state,
    interactive_state,
)
from ftjam.model import ACTIVE, EXAMPLE_POSE, default_backup_locations, example_manipulator

matplotlib.use("Agg")
MODEL = example_manipulator()
POSES = [
    EXAMPLE_POSE,
    (10.0, -5.0, 8.0, 0.03, -0.02, 0.40),
    (-15.0, 12.0, -10.0, -0.05, 0.04, 0.44),
]


@pytest.mark.parametrize("pose", POSES)
@pytest.mark.parametrize("joint", ACTIVE[0])
def test_state_agrees_with_the_literal_determinants(pose, joint):
    """f at a_r is the ratio of eq. (12) computed from the two determinants of J_a."""
    s = interactive_state(*pose, joint=joint, model=MODEL)
    Js = MODEL.branch_jacobians(pose)
    loc = ftjam.LOCATION_A
    p_r, R_r = loc.p_r(MODEL, pose), loc.R_r(MODEL, pose)
    column = ftjam.revolute_column(R_r @ s.a_r, p_r)
    literal = ftjam.fault_tolerance_ratio_det(list(Js), ACTIVE, 0, joint, column)
    assert s.f == pytest.approx(literal, rel=1e-9)
    assert s.f == pytest.approx(np.linalg.norm(s.B) / s.d, rel=1e-12)
    N = ftjam.constraint_wrench(Js[0], joint)
    assert np.allclose(s.N, N)
    # the sense rule: the first non-negligible component is positive
    assert s.a_r[np.flatnonzero(np.abs(s.a_r) > 1e-9)[0]] > 0
    assert np.isclose(np.linalg.norm(s.a_r), 1.0)


@pytest.mark.parametrize("pose", POSES)
def test_state_combination_is_the_library_combination(pose):
    s = interactive_state(*pose, model=MODEL)
    J = MODEL.branch_jacobians(pose)[0]
    p_r = ftjam.LOCATION_A.p_r(MODEL, pose)
    R_r = ftjam.LOCATION_A.R_r(MODEL, pose)
    cases = [ftjam.failure_case(J, j, p_r, R_r) for j in ACTIVE[0]]
    r = ftjam.combine([B for B, _ in cases], [d for _, d in cases])
    assert np.allclose(s.result.s_opt, r.s_opt) and np.allclose(s.result.f_opt, r.f_opt)


def test_default_state_reproduces_the_published_ratio():
    s = interactive_state()
    published = dict((p.key, p.value) for p in rep.PUBLISHED)
    assert abs(s.f - published["f1"][0]) <= rep.TOLERANCE
    assert abs(interactive_state(joint=2).f - published["f3"][0]) <= rep.TOLERANCE


def test_every_location_gives_a_state_and_useless_ones_say_so():
    for loc in default_backup_locations():
        s = interactive_state(location=loc.name, model=MODEL)
        text = format_state(s)
        if np.linalg.norm(s.B) <= ftjam.TOL:
            assert s.a_r is None and s.f == 0.0 and "B = 0" in text
        else:
            assert s.a_r is not None and s.f > 0
        assert text.count("\n") == 8


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"joint": 1}, "joint must be an active joint"),
        ({"joint": 7}, "joint = 7 is out of range"),
        ({"location": "roof"}, "location must be one of"),
        ({"p_z": 2.0}, "unreachable"),
        ({"theta_x": float("nan")}, "theta_x must be finite"),
    ],
)
def test_bad_slider_values_raise_clear_errors(kwargs, message):
    with pytest.raises(ValueError, match=message):
        interactive_state(model=MODEL, **kwargs)


def test_format_state_rejects_other_objects():
    with pytest.raises(ValueError, match="InteractiveState"):
        format_state({"f": 1.0})


def test_slider_ranges_are_reachable_at_their_ends():
    """Each slider alone at either end of its range gives a reachable pose."""
    for k, name in enumerate(POSE_NAMES):
        lo, hi, _ = SLIDER_RANGES[name]
        for value in (lo, hi):
            pose = list(EXAMPLE_POSE)
            pose[k] = value
            assert MODEL.reachable(pose), (name, value)


@pytest.mark.parametrize("pose", POSES)
@pytest.mark.parametrize("joint", ACTIVE[0])
def test_printed_a_r_says_which_sense_of_eq_11_it_is(pose, joint):
    """a_r is printed in the canonical sense, and the line says whether that is +B/|B| or -B/|B|
    (eq. 11 gives only the line), so a page can state eq. (11) and print a_r without
    contradicting itself."""
    s = interactive_state(*pose, joint=joint, model=MODEL)
    assert np.allclose(s.a_r, ftjam.checks.canonical_axis(s.a_r))
    unit = s.B / np.linalg.norm(s.B)
    sign = "+" if np.allclose(s.a_r, unit) else "-"
    assert np.allclose(s.a_r, unit if sign == "+" else -unit)
    line = next(t for t in format_state(s).splitlines() if t.startswith("a_r"))
    assert f"{sign}B/|B|" in line and "canonical sense" in line
