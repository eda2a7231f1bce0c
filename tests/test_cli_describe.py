"""``python -m ftjam describe``: a model's branches, joints, links and backups, as the commands
take them."""

from __future__ import annotations

import json

import numpy as np
import pytest

import ftjam
from ftjam.cli import describe, main
from ftjam.cli._args import manipulator

# a 3-RPRS written by hand: its base motors and leg actuators active, two backups per leg
OWN = """
name = "own-3rprs"
description = "three legs: a base motor (R), a leg actuator (P), a revolute and a spherical joint"
home_pose = [0, 0, 0, 0, 0, 0.4]
workspace = { low = [-5, -5, -5, -0.02, -0.02, -0.02], high = [5, 5, 5, 0.02, 0.02, 0.02] }
"""
for _angle in (0.0, 120.0, 240.0):
    _c, _s = np.cos(np.radians(_angle)), np.sin(np.radians(_angle))
    _leg = np.array([-0.15 * _c, -0.15 * _s, 0.4])
    _leg /= np.linalg.norm(_leg)

    def _v(x, y, z):
        return "[" + ", ".join(f"{v:.6f}" for v in (x, y, z)) + "]"

    _a = _v(0.3 * _c, 0.3 * _s, 0)
    OWN += f"""
[[branches]]
joints = [{{ type = "R", axis = {_v(-_s, _c, 0)}, point = {_a}, active = true }},
          {{ type = "P", axis = {_v(*_leg)}, active = true }},
          {{ type = "R", axis = {_v(_c, _s, 0)}, point = {_v(0.225 * _c, 0.225 * _s, 0.2)} }},
          {{ type = "S", point = {_v(0.15 * _c, 0.15 * _s, 0.4)} }}]
backups = [{{ name = "A", link = 0, point = {_a} }},
           {{ name = "rod", link = 3, point = {_v(0.19 * _c, 0.19 * _s, 0.3)}, type = "P" }}]
"""  # fmt: skip


@pytest.fixture
def own_file(tmp_path):
    path = tmp_path / "own.toml"
    path.write_text(OWN)
    return path


def _json(capsys, *argv):
    assert main(["describe", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def _models():
    return list(ftjam.builtin_manipulators())


@pytest.mark.parametrize("name", _models())
def test_describe_gives_every_index_the_commands_take(name, capsys):
    model = manipulator(name)
    doc = _json(capsys, name)
    assert doc["name"] == name and doc["n_branches"] == model.n_branches
    assert [b["branch"] for b in doc["branches"]] == list(range(model.n_branches))
    low, high = model.workspace
    assert np.allclose(doc["workspace"]["low"], low) and np.allclose(doc["workspace"]["high"], high)
    assert np.allclose(doc["home_pose"], model.home_pose)
    for br in doc["branches"]:
        b = br["branch"]
        joints = br["joints"]
        assert [j["joint"] for j in joints] == list(range(6))  # one-DOF joints, 0-5
        assert tuple(j["type"] for j in joints) == model.joint_types[b]
        assert tuple(j["joint"] for j in joints if j["active"]) == model.active[b]
        # the active joints are those that --jam BRANCH JOINT accepts
        home = model.description.branches[b].home_joint_values
        assert np.allclose([j["home_value"] for j in joints], home, atol=1e-6)
        # a U joint expands to two one-DOF joints, an S to three
        parts = [j["part"].split(",")[0] for j in joints]
        for kind, first in model.description.branches[b].groups:
            n = {"R": 1, "P": 1, "U": 2, "S": 3}[kind]
            assert parts[first : first + n] == [kind] * n
        assert [k["link"] for k in br["links"]] == list(range(7))
        assert br["links"][0]["label"].startswith("0 (base") and br["links"][0]["search_region"]
        assert br["links"][6]["label"] == "6 (platform)"
        for k in br["links"]:  # the links it offers are the ones --search-location takes
            searchable = True
            try:
                ftjam.default_region(model, k["link"], b)
            except ValueError:
                searchable = False
            assert k["search_region"] is searchable
    names = [loc.name for loc in model.backup_locations]
    assert [loc["name"] for loc in doc["backup_locations"]] == names
    for loc, want in zip(doc["backup_locations"], model.backup_locations, strict=True):
        assert loc["link"] == model.link_index(want.link) and loc["type"] == want.type


@pytest.mark.parametrize("name", _models())
def test_the_text_names_every_branch_joint_link_and_location(name, capsys):
    model = manipulator(name)
    assert main(["describe", name]) == 0
    out = capsys.readouterr().out
    assert "-0.0000" not in out and "-0 " not in out  # no negative zero
    for b in range(model.n_branches):
        assert f"\nbranch {b} (" in out and f"links of branch {b}" in out
    for loc in model.backup_locations:
        assert f"  {loc.name} " in out
    assert "--jam BRANCH JOINT (JOINT counts one-DOF joints: a U joint is two, an S three)" in out


def test_the_paper_example_also_gives_the_papers_numbers(capsys):
    assert main(["describe", "paper-3rrrs", "--branches", "0"]) == 0
    out = capsys.readouterr().out
    assert "branch 0 (the paper's branch 1) (RRRS; the paper's joint j is joint j - 1 here)" in out
    assert "3 (forearm)" in out and "1 (link1)" in out
    assert "\nbranch 1" not in out  # --branches shows only those asked for


def test_describe_a_description_file(own_file, capsys):
    doc = _json(capsys, str(own_file))
    assert doc["name"] == "own-3rprs" and doc["n_branches"] == 3
    br = doc["branches"][0]
    assert br["kind"] == "RPRS"
    assert [(j["type"], j["active"]) for j in br["joints"]] == [
        ("R", True), ("P", True), ("R", False), ("R", False), ("R", False), ("R", False)
    ]  # fmt: skip
    assert br["joints"][1]["point"] is None and br["joints"][1]["unit"] == "m"
    between = [k["between"] for k in br["links"]]
    assert between[1] == "between joint 0 (R) and joint 1 (P)"
    assert between[4] == "inside the S joint, between its axes 0 and 1"
    assert [(b["name"], b["link"], b["type"]) for b in br["backups"]] == [
        ("A", 0, "R"), ("rod", 3, "P")
    ]  # fmt: skip
    locations = doc["backup_locations"]
    assert [(loc["name"], loc["link_label"], loc["branches"]) for loc in locations] == [
        ("A", "0 (base)", [0, 1, 2]), ("rod", "3", [0, 1, 2])
    ]  # fmt: skip
    assert main(["describe", str(own_file)]) == 0
    out = capsys.readouterr().out
    assert "rod              link 3              P (prismatic), on every branch" in out


def test_describe_refuses_a_bad_model_or_branch(own_file, capsys):
    for argv, message in [
        (["nothing.toml"], "argument MODEL_OR_FILE: 'nothing.toml' is neither a manipulator"),
        ([str(own_file), "--branches", "3"], "argument --branches: 3 is not a branch of own-3rprs"),
        ([str(own_file), "--branches", "1", "1"], "argument --branches: 1 is given more than once"),
    ]:
        with pytest.raises(SystemExit) as exc:
            main(["describe", *argv])
        assert exc.value.code == 2
        err = capsys.readouterr().err
        assert message in err and err.count("usage:") == 1


def test_the_description_of_a_model_is_the_json_of_the_command(own_file, capsys):
    model = manipulator(str(own_file))
    assert describe.description_of(model, [2]) == _json(capsys, str(own_file), "--branches", "2")


def test_a_description_without_its_optional_text_starts_with_its_name(own_file, capsys):
    lines = own_file.read_text().splitlines()
    own_file.write_text("\n".join(line for line in lines if not line.startswith("description")))
    assert main(["describe", str(own_file)]) == 0
    assert capsys.readouterr().out.splitlines()[0] == "own-3rprs"
