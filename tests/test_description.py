"""Manipulator descriptions: validation of every bad-description class."""

from __future__ import annotations

import copy
import math
import re
from importlib import resources

import numpy as np
import pytest

import ftjam
from ftjam.catalogue import builtin_manipulator, load_manipulator, manipulator_from_dict
from ftjam.description import description_from_dict, read_description, tomllib
from ftjam.model import EXAMPLE_POSE, Geometry, example_description, example_manipulator


def _data(name):
    text = resources.files("ftjam.manipulators").joinpath(f"{name}.toml").read_text()
    return tomllib.loads(text)


GOUGH = _data("gough-stewart")


def _changed(change):
    d = copy.deepcopy(GOUGH)
    change(d)
    return d


def _set(path, value):
    def change(d):
        target = d
        for key in path[:-1]:
            target = target[key]
        target[path[-1]] = value

    return change


def _delete(path):
    def change(d):
        target = d
        for key in path[:-1]:
            target = target[key]
        del target[path[-1]]

    return change


J0 = ("branches", 0, "joints")
BAD = [
    # unknown joint type
    (_set((*J0, 0, "type"), "X"), r"branch 0, joint 0, field 'type': unknown joint type 'X'"),
    # wrong joint count
    (lambda d: d["branches"][0]["joints"].pop(), r"branch 0, field 'joints': must expand to six"),
    (
        lambda d: d["branches"][1]["joints"].append(
            {"type": "R", "axis": [0, 0, 1], "point": [0, 0, 0]}
        ),
        r"branch 1, field 'joints': must expand to six one-DOF joints, got 7",
    ),  # fmt: skip
    # zero or non-finite axis
    (
        _set((*J0, 1, "axis"), [0, 0, 0]),
        r"branch 0, joint 1 \(P\), field 'axis': must be a nonzero",
    ),
    (
        _set((*J0, 1, "axis"), [math.nan, 0, 1]),
        r"branch 0, joint 1 \(P\), field 'axis': must be fin",
    ),
    (
        _set((*J0, 0, "axes"), [[0, 0, 0], [1, 0, 0]]),
        r"joint 0 \(U\), field 'axes\[0\]': must be a no",
    ),
    (_set((*J0, 2, "point"), [0, math.inf, 0]), r"joint 2 \(S\), field 'point': must be finite"),
    (_set((*J0, 1, "axis"), [1, 0]), r"branch 0, joint 1 \(P\), field 'axis': must be a list of 3"),
    # active on a U or S
    (_set((*J0, 0, "active"), True), r"joint 0 \(U\), field 'active': only an R or P joint"),
    (_set((*J0, 2, "active"), True), r"joint 2 \(S\), field 'active': only an R or P joint"),
    # wrong number of active joints
    (_set((*J0, 1, "active"), False), r"field 'active': a 6-DOF platform needs six active joints"),
    (_set((*J0, 1, "active"), "yes"), r"joint 1 \(P\), field 'active': must be true or false"),
    # unknown keys, missing keys
    (_set((*J0, 2, "radius"), 0.1), r"branch 0, joint 2 \(S\), field 'radius': unknown key"),
    (_set(("branches", 3, "colour"), "red"), r"branch 3, field 'colour': unknown key"),
    (_set(("mass",), 3.0), r"description, field 'mass': unknown key"),
    (_set(("workspace", "centre"), [0] * 6), r"workspace, field 'centre': unknown key"),
    (_set(("branches", 0, "backups", 0, "axis"), [0, 0, 1]), r"backup 0, field 'axis': unknown"),
    (_delete((*J0, 0, "point")), r"branch 0, joint 0 \(U\), field 'point': missing"),
    (_delete(("home_pose",)), r"description, field 'home_pose': missing"),
    # a branch singular at home: the universal joint's two axes parallel
    (
        lambda d: d["branches"][2]["joints"][0].update(
            axes=[d["branches"][2]["joints"][0]["axes"][0]] * 2
        ),
        r"branch 2, field 'joints': the branch is singular at the home pose",
    ),
    # bad backups, home values, workspace
    (_set(("branches", 0, "backups", 1, "link"), 7), r"backup 1, field 'link': must be an int"),
    (_set(("branches", 0, "backups", 1, "name"), "A"), r"backup 1, field 'name': must be a non"),
    (_set(("branches", 0, "backups", 1, "type"), "S"), r"backup 1, field 'type': must be 'R'"),
    (_set(("branches", 0, "home_joint_values"), [0] * 5), r"field 'home_joint_values': must be"),
    (_set(("workspace", "low"), [1] * 6), r"workspace, field 'low': must not exceed high"),
    (_set(("branches",), []), r"field 'branches': must be a non-empty list"),
]


@pytest.mark.parametrize(("change", "match"), BAD, ids=[m for _, m in BAD])
def test_every_bad_description_is_rejected_naming_branch_joint_and_field(change, match):
    with pytest.raises(ValueError, match=match):
        description_from_dict(_changed(change))


def test_files_that_are_not_descriptions(tmp_path):
    with pytest.raises(ValueError, match="cannot read the description"):
        read_description(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("name = \n")
    with pytest.raises(ValueError, match="bad.toml is not valid TOML"):
        load_manipulator(bad)


def test_joint_expansion_of_the_catalogue():
    d = read_description(resources.files("ftjam.manipulators").joinpath("6-rus.toml"))
    b = d.branches[0]
    assert b.joint_types == ("R",) * 6 and b.active == (0,)
    assert b.groups == (("R", 0), ("U", 1), ("S", 3))
    np.testing.assert_allclose(np.linalg.norm(b.axes, axis=1), 1.0, atol=1e-15)
    np.testing.assert_array_equal(b.points[1], b.points[2])  # the U's two axes meet
    np.testing.assert_array_equal(b.points[3:], [b.points[5]] * 3)
    np.testing.assert_allclose(b.axes[3:], np.eye(3))  # S axes default to world x, y, z
    g = read_description(resources.files("ftjam.manipulators").joinpath("gough-stewart.toml"))
    assert g.branches[0].joint_types == ("R", "R", "P", "R", "R", "R")
    assert [b.active for b in g.branches] == [(2,)] * 6


def test_the_paper_file_is_the_description_built_from_the_geometry():
    file_model, code = builtin_manipulator("paper-3rrrs"), example_description(Geometry())
    built = description_from_dict(code)
    # The file was written on one processor, the description is built here: numpy's sin and
    # cos may take another SIMD code path and differ in the last digit, so floats are compared
    # with a tolerance far below the file's precision and far above a few rounding errors.
    for a, b in zip(file_model.description.branches, built.branches, strict=True):
        np.testing.assert_allclose(a.axes, b.axes, rtol=0, atol=1e-14)
        np.testing.assert_allclose(a.points, b.points, rtol=0, atol=1e-14)
        np.testing.assert_allclose(a.home_joint_values, b.home_joint_values, rtol=0, atol=1e-14)
        assert a.active == b.active == (0, 2)
        assert [(s.name, s.link) for s in a.backups] == [(s.name, s.link) for s in b.backups]
        np.testing.assert_allclose(
            [s.point for s in a.backups], [s.point for s in b.backups], rtol=0, atol=1e-14
        )
    assert file_model.description.home_pose == EXAMPLE_POSE
    # and example_manipulator() reads that file, with the example's own link frames
    m = example_manipulator()
    assert m.description.branches[0].backups == file_model.description.branches[0].backups
    assert m.geometry == Geometry() and set(m.link_frames) == {"base", "link1", "forearm"}


def _with_sliders(types_by_branch):
    """The Gough-Stewart with a backup 'slide' of the given type on every branch's base."""
    d = copy.deepcopy(GOUGH)
    for b, t in zip(d["branches"], types_by_branch, strict=True):
        b["backups"].append({"name": "slide", "link": 0, "point": [0.5, 0.0, 0.0], "type": t})
    return d


def test_prismatic_backups_go_through_the_pipeline():
    model = manipulator_from_dict(_with_sliders(["P"] * 6))
    loc = model.backup_locations[-1]
    assert loc.name == "slide" and loc.type == "P"
    assert [x.type for x in model.backup_locations[:-1]] == ["R"] * 4  # the default
    poses = model.sample_poses(4, seed=1)
    study = ftjam.run_study(poses, model, [0], [loc])
    r = study.results[0, "slide"]
    # a slider for a jammed slider: a pure number, and the best direction is along the leg
    assert r.unit == "1" and r.n_unrestorable == 0
    # its ratio at any direction u is |F . u| / d (F the leg force, d = |F . u_leg|): the
    # literal determinants of eq. (12) with the column [0; u] agree
    J = model.branch_jacobians(poses[0])
    u = r.s_opt
    det = ftjam.fault_tolerance_ratio_det(list(J), model.active, 0, 2, np.r_[np.zeros(3), u])
    np.testing.assert_allclose(r.f_opt[0], det, rtol=1e-9)


def test_a_backup_of_two_types_is_refused():
    with pytest.raises(ValueError, match="different types"):
        _ = manipulator_from_dict(_with_sliders(["P"] + ["R"] * 5)).backup_locations


# -- the unit of length ---------------------------------------------------------------------


def test_the_home_check_does_not_depend_on_the_unit_of_length():
    """Every catalogue description with every length times 1e-3, 1e3 or 0.0254 is accepted:
    the home Jacobian's ``sigma_min / sigma_max`` is taken unit-free (the Gough-Stewart
    platform in millimetres has 4.6e-6 in radians and millimetres, below ``sqrt(TOL)``), and
    the description's length scale and size are its own times the factor."""
    from units_helpers import FACTORS, catalogue_data, scaled_data

    data = {name: catalogue_data(name) for name in ftjam.builtin_manipulators()}
    scaled = {
        (name, factor): description_from_dict(scaled_data(d, factor))
        for name, d in data.items()
        for factor in FACTORS
    }
    for (name, factor), ds in scaled.items():
        d = description_from_dict(data[name])
        assert ds.length_scale == pytest.approx(factor * d.length_scale, rel=1e-12)
        assert ds.size == pytest.approx(factor * d.size, rel=1e-12)


def test_a_branch_singular_at_home_is_refused_in_every_unit():
    """Two revolute joints of a branch on one line: singular at home in metres and in
    millimetres alike."""
    from units_helpers import FACTORS, catalogue_data, scaled_data

    data = catalogue_data("6-rus")
    crank, universal = data["branches"][0]["joints"][:2]  # R (active), U, S
    assert (crank["type"], universal["type"]) == ("R", "U")
    universal["point"] = list(crank["point"])
    universal["axes"][0] = list(crank["axis"])  # the U's first axis on the crank's line
    for factor in (1.0, *FACTORS):
        with pytest.raises(ValueError, match="branch 0, field 'joints'.*singular at the home"):
            description_from_dict(scaled_data(data, factor))


# -- the precision of a description --------------------------------------------------------


def test_a_description_states_its_precision_or_has_six_digits():
    from ftjam.checks import DEFAULT_DIGITS
    from ftjam.description import Precision

    plain = description_from_dict(GOUGH)
    assert plain.precision == Precision() and not plain.precision.stated
    assert plain.precision.digits == DEFAULT_DIGITS == 6
    # six digits: half a unit of the sixth digit of a number that starts with 1
    assert plain.precision.relative == pytest.approx(5e-6, rel=1e-12)
    extent = max(abs(x) for b in GOUGH["branches"] for j in b["joints"] for x in j.get("point", []))
    assert plain.coordinate_extent >= extent
    assert plain.point_error == pytest.approx(math.sqrt(3) * 5e-6 * plain.coordinate_extent)
    stated = description_from_dict({**GOUGH, "precision": {"digits": 4}})
    assert stated.precision.stated and stated.point_error == pytest.approx(100 * plain.point_error)
    absolute = description_from_dict({**GOUGH, "precision": {"length": 1e-4}})
    assert absolute.point_error == pytest.approx(math.sqrt(3) * 1e-4)
    assert absolute.angle_error == pytest.approx(2 * absolute.point_error / absolute.length_scale)


def test_the_precision_is_the_same_in_millimetres():
    def mm(d):
        for b in d["branches"]:
            for j in b["joints"]:
                if "point" in j:
                    j["point"] = [1000 * x for x in j["point"]]
            for k in b.get("backups", []):
                k["point"] = [1000 * x for x in k["point"]]
            b["home_joint_values"] = [1000 * x if i == 2 else x
                                      for i, x in enumerate(b["home_joint_values"])]  # fmt: skip
        d["home_pose"] = d["home_pose"][:3] + [1000 * x for x in d["home_pose"][3:]]
        for key in ("low", "high"):
            d["workspace"][key] = d["workspace"][key][:3] + [
                1000 * x for x in d["workspace"][key][3:]
            ]

    m, k = description_from_dict(GOUGH), description_from_dict(_changed(mm))
    assert k.point_error == pytest.approx(1000 * m.point_error)
    assert k.point_error / k.length_scale == pytest.approx(m.point_error / m.length_scale)
    assert k.angle_error == pytest.approx(m.angle_error)


@pytest.mark.parametrize(
    ("precision", "match"),
    [
        (6, "description, field 'precision': must be a table such as {digits = 6}"),
        ({}, "precision, field 'digits': the table must state digits, length or both"),
        ({"digit": 6}, "precision, field 'digit': unknown key; the keys are"),
        ({"digits": 0}, "precision, field 'digits': must be an integer 1..15, got 0"),
        ({"digits": 16}, "precision, field 'digits': must be an integer 1..15, got 16"),
        ({"digits": 6.5}, "precision, field 'digits': must be an integer 1..15, got 6.5"),
        ({"digits": True}, "precision, field 'digits': must be an integer 1..15, got True"),
        ({"length": 0}, "precision, field 'length': must be a positive finite length"),
        ({"length": -1e-3}, "precision, field 'length': must be a positive finite length"),
        ({"length": float("inf")}, "precision, field 'length': must be a positive finite length"),
        ({"length": "1 mm"}, "precision, field 'length': must be a positive finite length"),
    ],
)
def test_a_bad_precision_is_refused_naming_the_field(precision, match):
    with pytest.raises(ValueError, match=re.escape(match)):
        description_from_dict({**GOUGH, "precision": precision})


def test_a_precision_table_in_a_file(tmp_path):
    text = resources.files("ftjam.manipulators").joinpath("6-rus.toml").read_text()
    f = tmp_path / "coarse.toml"
    f.write_text(text + "\n[precision]\ndigits = 3\n")
    d = read_description(f)
    assert d.precision.digits == 3 and d.precision.stated and d.precision.length is None
