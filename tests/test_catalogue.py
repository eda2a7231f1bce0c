"""The catalogue and the loaders: a file, a dict or a name of the catalogue -> the same model."""

from __future__ import annotations

import copy
from importlib import resources

import numpy as np
import pytest

import ftjam
from ftjam.catalogue import (
    builtin_manipulator,
    builtin_manipulators,
    catalogue_table,
    load_manipulator,
    manipulator_from_dict,
)
from ftjam.description import tomllib

GOUGH = tomllib.loads(
    resources.files("ftjam.manipulators").joinpath("gough-stewart.toml").read_text()
)


def test_a_file_and_its_dict_give_the_same_model(tmp_path):
    path = resources.files("ftjam.manipulators").joinpath("gough-stewart.toml")
    a, b = load_manipulator(path), manipulator_from_dict(copy.deepcopy(GOUGH))
    c = load_manipulator(copy.deepcopy(GOUGH))
    pose = a.home_pose + [3, -2, 1, 0.01, -0.02, 0.03]
    np.testing.assert_array_equal(a.branch_jacobians(pose), b.branch_jacobians(pose))
    np.testing.assert_array_equal(a.branch_jacobians(pose), c.branch_jacobians(pose))


def test_catalogue():
    assert builtin_manipulators() == ("6-rus", "gough-stewart", "paper-3rrrs")
    rows = {r["name"]: r for r in catalogue_table()}
    assert set(rows) == set(builtin_manipulators())
    for name in builtin_manipulators():
        m = builtin_manipulator(name)
        assert isinstance(m, ftjam.ParallelManipulator) and m.name == name
        assert sum(len(a) for a in m.active) == 6
        assert len(m.backup_locations) >= 4 and rows[name]["backups"]
        assert m.description.source and m.description.workspace_description
        low, high = m.workspace
        assert (low <= m.home_pose).all() and (m.home_pose <= high).all()
        assert m.reachable(m.home_pose)
    assert rows["gough-stewart"]["active"] == "P" and rows["6-rus"]["active"] == "R"


def test_models_command(capsys):
    from ftjam.cli import main

    assert main(["models"]) == 0
    out = capsys.readouterr().out
    for name in builtin_manipulators():
        assert name in out
    assert main(["models", "--json"]) == 0
    assert "gough-stewart" in capsys.readouterr().out


def test_unknown_builtin_name():
    with pytest.raises(ValueError, match="name must be one of"):
        builtin_manipulator("stewart")
