"""Shared model, locations, poses and a nearly singular pose of the tests of ftjam.study
(tests/test_study_*.py and tests/test_cli_study.py)."""

import numpy as np
import pytest

from ftjam.model import default_backup_locations, example_manipulator
from ftjam.study import sample_poses

MODEL = example_manipulator()
LOCATIONS = default_backup_locations()


@pytest.fixture(scope="module", name="poses")
def poses_fixture():
    """Six poses of the example's workspace box (a test module imports ``poses_fixture`` and
    asks for ``poses``)."""
    return sample_poses(6, seed=3)


def _nearly_singular_pose(model, target):
    """A reachable pose of the example whose branch condition number exceeds ``target``.

    Raising the platform along the central axis stretches the three arms: the branches become
    singular at the edge of the reachable height. Bisection on the condition number finds a
    reachable pose just past ``target``.
    """
    from ftjam.study import pose_conditions

    def kappa(z):
        return float(pose_conditions(model, [[0, 0, 0, 0, 0, z]])[0])

    lo, hi = 0.70, 0.70
    while model.reachable([0, 0, 0, 0, 0, hi + 0.01]):
        hi += 0.01
    hi += 0.01  # unreachable; lo is reachable with a modest condition number
    assert kappa(lo) < 100
    for _ in range(60):
        z = 0.5 * (lo + hi)
        if model.reachable([0, 0, 0, 0, 0, z]) and kappa(z) <= target:
            lo = z
        else:
            hi = z
    z = hi
    while not (model.reachable([0, 0, 0, 0, 0, z]) and kappa(z) > target):
        z = 0.5 * (lo + z)  # step back into the reachable side past the target
    return np.array([0, 0, 0, 0, 0, z]), kappa(z)


def _round(x, digits):
    """``x`` written with ``digits`` significant digits, as a description written by hand."""
    return [float(f"{v:.{digits}g}") + 0.0 for v in np.ravel(x)]


def hexaglide_description(digits=6):
    """A 6-PUS platform of the Hexaglide kind, its numbers written with ``digits`` digits.

    Six active sliders on three pairs of radial rails in the base plane (a pair 24 degrees
    apart, the pairs 120 degrees apart), a universal joint on each slider and a spherical joint
    on the platform; the two legs of a pair are mirror images. Five candidate backups per leg:
    ``rail_end`` and ``base_in`` (revolute, on the base, on the rail's line), ``slider_P`` (a
    prismatic backup on the base), ``slider_side`` (revolute, on the slider, beside the
    universal joint) and ``leg_mid`` (revolute, on the leg, half-way between the universal and
    the spherical joints: on the leg's line of force by construction). Every point is computed
    exactly and then rounded, so ``leg_mid`` lies off the line by rounding only.
    """
    branches = []
    for k in range(3):
        psi = np.radians(90.0 + 120.0 * k)
        for m in (1, -1):
            phi, theta = psi + m * np.radians(12.0), psi + m * np.radians(30.0)
            radial = np.array([np.cos(phi), np.sin(phi), 0.0])
            tangent = np.array([-np.sin(phi), np.cos(phi), 0.0])
            U = 0.6 * radial
            S = np.array([0.2 * np.cos(theta), 0.2 * np.sin(theta), 0.5])
            leg = (S - U) / np.linalg.norm(S - U)
            second = np.cross(tangent, leg)
            r = lambda x: _round(x, digits)  # noqa: E731
            branches.append({
                "joints": [
                    {"type": "P", "axis": r(radial), "active": True},
                    {"type": "U", "point": r(U), "axes": [r(tangent), r(second)]},
                    {"type": "S", "point": r(S)},
                ],
                "base_point": r(U),
                "backups": [
                    {"name": "rail_end", "link": 0, "point": r(0.8 * radial)},
                    {"name": "base_in", "link": 0, "point": r(0.4 * radial)},
                    {"name": "slider_P", "link": 0, "point": r(U), "type": "P"},
                    {"name": "slider_side", "link": 1, "point": r(U + 0.05 * tangent)},
                    {"name": "leg_mid", "link": 3, "point": r(0.5 * (U + S))},
                ],
            })  # fmt: skip
    return {
        "name": "hexaglide-6pus",
        "description": "6-PUS platform: six sliders on three pairs of radial rails",
        "home_pose": [0.0, 0.0, 0.0, 0.0, 0.0, 0.5],
        "workspace": {
            "low": [-5, -5, -5, -0.03, -0.03, -0.03],
            "high": [5, 5, 5, 0.03, 0.03, 0.03],
        },  # fmt: skip
        "branches": branches,
    }


def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v + '"'
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items()) + " }"
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    return repr(v)


def description_toml(data):
    """The TOML text of a description dict (its tables, branches and backups as TOML writes
    them), for the command-line tests."""
    lines = []
    for key, value in data.items():
        if not isinstance(value, (dict, list)) or key == "home_pose":
            lines.append(f"{key} = {_toml_value(value)}")
    for key in ("workspace", "precision"):
        if key in data:
            lines.append(f"[{key}]")
            lines += [f"{k} = {_toml_value(v)}" for k, v in data[key].items()]
    for branch in data["branches"]:
        lines.append("[[branches]]")
        for key, value in branch.items():
            if key != "backups":
                lines.append(f"{key} = {_toml_value(value)}")
        for backup in branch.get("backups", []):
            lines.append("[[branches.backups]]")
            lines += [f"{k} = {_toml_value(v)}" for k, v in backup.items()]
    return "\n".join(lines) + "\n"
