"""Shared helpers of the tests of unit invariance: a catalogue manipulator in another unit."""

from __future__ import annotations

import copy
from importlib import resources

import numpy as np

import ftjam
from ftjam.description import JOINT_TYPES, tomllib
from ftjam.study import COND_MAX, pose_conditions

#: Factors of the unit of length tested: millimetres to metres, kilometres, inches.
FACTORS = (1e-3, 1e3, 0.0254)


def catalogue_data(name):
    """The parsed TOML description of a catalogue manipulator."""
    text = resources.files("ftjam.manipulators").joinpath(f"{name}.toml").read_text()
    return tomllib.loads(text)


def scaled_data(data, factor):
    """A description with every length multiplied by ``factor`` (angles and axes unchanged).

    The home pose's and the workspace box's platform point, every joint and backup point, the
    base and platform points, and the home readings of the prismatic joints (lengths).
    """
    out = copy.deepcopy(data)
    out["name"] = f"{data['name']} x {factor:g}"

    def pose(p):
        return [*p[:3], *(factor * x for x in p[3:])]

    def point(p):
        return [factor * x for x in p]

    out["home_pose"] = pose(data["home_pose"])
    out["workspace"]["low"] = pose(data["workspace"]["low"])
    out["workspace"]["high"] = pose(data["workspace"]["high"])
    for branch in out["branches"]:
        prismatic = []
        for joint in branch["joints"]:
            if "point" in joint:
                joint["point"] = point(joint["point"])
            prismatic += [joint["type"] == "P"] * JOINT_TYPES[joint["type"]]
        if "home_joint_values" in branch:
            branch["home_joint_values"] = [
                factor * q if p else q
                for q, p in zip(branch["home_joint_values"], prismatic, strict=True)
            ]
        for key in ("base_point", "platform_point"):
            if key in branch:
                branch[key] = point(branch[key])
        for backup in branch.get("backups", []):
            backup["point"] = point(backup["point"])
    return out


def scaled_model(name, factor):
    """The catalogue manipulator ``name`` with every length multiplied by ``factor``."""
    return ftjam.manipulator_from_dict(scaled_data(catalogue_data(name), factor))


def scaled_poses(poses, factor):
    """Poses with the platform point multiplied by ``factor``, (M, 6)."""
    poses = np.array(poses, dtype=float)
    poses[..., 3:] *= factor
    return poses


def box_poses(model, n, seed=0):
    """``n`` poses drawn uniformly from the model's workspace box (reachable or not), (n, 6)."""
    low, high = model.workspace
    return np.random.default_rng(seed).uniform(low, high, size=(n, 6))


def nearly_singular_pose(model, target):
    """A reachable pose of the paper's example, raised along its axis, with ``kappa > target``.

    The three arms stretch as the platform rises: the condition number grows without bound at
    the edge of the reachable heights. Bisection on the (unit-free) condition number.
    """

    def pose(z):
        return model.home_pose + [0, 0, 0, 0, 0, z]

    def above(z):
        return bool(model.reachable(pose(z))) and pose_conditions(model, [pose(z)])[0] > target

    lo, hi = 0.0, 0.0
    while model.reachable(pose(hi + 0.01)):
        hi += 0.01
    hi += 0.01
    for _ in range(60):
        z = 0.5 * (lo + hi)
        if model.reachable(pose(z)) and not above(z):
            lo = z
        else:
            hi = z
    z = hi
    while not above(z):
        z = 0.5 * (lo + z)
    return pose(z)


def study_poses(model):
    """30 sampled poses; for the paper's example also a nearly singular one and one near it."""
    name = model.name
    poses = model.sample_poses(30, seed=7)
    if name == "paper-3rrrs":  # one pose left out as nearly singular, one kept (kappa > 100)
        poses = np.vstack(
            [poses, nearly_singular_pose(model, 3 * COND_MAX), nearly_singular_pose(model, 100)]
        )
    return poses
