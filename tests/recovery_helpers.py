"""Shared helpers of the tests of the jam along a path (ftjam.recovery): models, paths, jams.

The models are the catalogue's, the paper's example and a description with prismatic backups
(``tests/data/hexaglide-6pus.toml``: a 6-PUS platform with revolute and prismatic candidates on
the base and on moving links). The independent checks here use the model's own forward
kinematics, its link frames and SciPy rotations, never the simulation's new chain.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from hypothesis import assume
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import ftjam
from conftest import unit_vectors
from ftjam.recovery import circle_path
from ftjam.screws import prismatic_column, revolute_column
from ftjam.study import failure_cases

#: A 6-PUS description with revolute and prismatic backups, on the base and on moving links.
HEXAGLIDE = Path(__file__).parent / "data" / "hexaglide-6pus.toml"

MODELS = {name: ftjam.builtin_manipulator(name) for name in ftjam.builtin_manipulators()}
MODELS["paper-3rrrs"] = ftjam.example_manipulator()
MODELS["hexaglide-6pus"] = ftjam.load_manipulator(HEXAGLIDE)
#: A location of each model where the jam of branch 0 is restorable (B != 0).
RESTORABLE = {
    "paper-3rrrs": "A",
    "gough-stewart": "base_out",
    "6-rus": "A",
    "hexaglide-6pus": "base_out",
}
#: Short paths (13 instants), one per model, for the properties.
PATHS = {name: circle_path(m, n=13) for name, m in MODELS.items()}


def _location(model, name):
    return next(loc for loc in model.backup_locations if loc.name == name)


def _jam_case(model, pose, branch, joint, location):
    """``(B, d)`` of the jam at ``pose`` by the study's batched identity (not the simulation)."""
    cases = failure_cases(model, pose[None], branch, location)
    k = list(model.active[branch]).index(joint)
    return cases.B[k], cases.d[k]


def unit_free(f, unit, model):
    """A ratio of eq. (12) in ``unit`` made a pure number by the model's length ``L``."""
    return f / model.length_scale ** {"1": 0, "m": 1, "1/m": -1}[unit]


def backup_column(model, pose, branch, location, axis):
    """The backup's column ``c_r`` at ``pose``, from the location's link frame and the design
    axis (:mod:`ftjam.backups`, :mod:`ftjam.screws`), not from the simulation's outputs."""
    A = location.position(model, pose, branch)
    a = location.R_r(model, pose, None, branch) @ np.asarray(axis, dtype=float)
    if location.type == "P":
        return prismatic_column(a)
    return revolute_column(a, model.platform_origin(pose) - A)


def _moved_chain(model, sim, k):
    """The jammed branch's chain at instant ``k`` by the model's forward kinematics at the
    readings, and the backup's rigid motion (SciPy) applied to what lies after it."""
    b, loc = sim.branch, sim.location
    q = sim.joint_values[k, b]
    ch = model.branch_forward_kinematics(b, q)
    link = model.link_index(loc.link)
    home = model.branch_forward_kinematics(b, model.inverse_kinematics(model.home_pose)[b])
    # the backup's line at the home pose (the design pose), moved by the links before it
    a0, A0 = sim.axis, loc.position(model, model.home_pose, b)
    R_l = ch.link_rotations[link] @ home.link_rotations[link].T
    t_l = ch.link_origins[link] - R_l @ home.link_origins[link]
    a, A = R_l @ a0, R_l @ A0 + t_l
    v = sim.backup_value[k]
    if sim.backup_type == "P":
        R, shift = np.eye(3), v * a
    else:
        R = Rotation.from_rotvec(v * a).as_matrix()
        shift = A - R @ A
    return ch, link, a, A, R, shift


def independent_pose(model, sim, k):
    """The new chain's platform pose by the model's chain and a SciPy rotation (not ftjam's PoE).

    With the backup at value ``v`` (an angle, or a slider's displacement), the new chain is the
    healthy chain at the same readings followed by the rotation by ``v`` about the backup's line,
    or the translation by ``v`` along its axis, carried by the links before it.
    """
    ch, _, _, _, R, shift = _moved_chain(model, sim, k)
    return ftjam.pose_from_platform(R @ ch.R, R @ ch.P + shift)


def independent_columns(model, sim, k):
    """The twist columns of the jammed branch's joints and of the backup at instant ``k``, in
    the configuration reached (:func:`_moved_chain`), shapes (6, 6) and (6,)."""
    ch, link, a, A, R, shift = _moved_chain(model, sim, k)
    axes, points = ch.axes.copy(), ch.points.copy()
    axes[link:] = axes[link:] @ R.T  # the joints after the backup move with it
    points[link:] = points[link:] @ R.T + shift
    P = R @ ch.P + shift
    prismatic = np.array([t == "P" for t in model.joint_types[sim.branch]])
    cols = ftjam.screws.joint_twists(axes, points, P, prismatic)
    c_r = prismatic_column(a) if sim.backup_type == "P" else revolute_column(a, P - A)
    return cols, c_r


def _restorable_locations(model, branch):
    """The locations of ``branch`` where some case of the path is restorable (B != 0)."""
    poses, _ = PATHS[model.name]
    out = []
    for loc in model.backup_locations:
        try:
            cases = failure_cases(model, poses, branch, loc)
        except ValueError:
            continue
        if np.abs(cases.B).max() > 1e-6:
            out.append(loc)
    return out


_RESTORABLE_ANY = {
    name: {b: _restorable_locations(m, b) for b in range(m.n_branches)}
    for name, m in MODELS.items()
}


@st.composite
def jams(draw, names=tuple(MODELS), moving=None):
    """A model, a branch, an active joint, a restorable location, an axis and a jam instant.

    The location is any of the branch's restorable ones (on the base or on a moving link,
    revolute or prismatic); ``moving=True`` draws only locations on moving links.
    """
    name = draw(st.sampled_from(names))
    model = MODELS[name]
    branch = draw(st.integers(0, model.n_branches - 1))
    joint = draw(st.sampled_from(model.active[branch]))
    choices = _RESTORABLE_ANY[name][branch]
    if moving:
        choices = [loc for loc in choices if not loc.on_base(model)]
    assume(choices)
    location = draw(st.sampled_from(choices))
    axis = draw(unit_vectors())
    poses, times = PATHS[name]
    k = draw(st.integers(1, len(times) - 2))
    return name, branch, joint, location, axis, k


#: The bad-input tests' model and path.
_M = MODELS["paper-3rrrs"]
_POSES, _TIMES = circle_path(_M, n=9)
