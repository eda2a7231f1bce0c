"""Shared helpers of the tests of the jam along a path (ftjam.recovery): models, paths, jams."""

from __future__ import annotations

from hypothesis import strategies as st

import ftjam
from conftest import unit_vectors
from ftjam.recovery import circle_path
from ftjam.study import failure_cases

MODELS = {name: ftjam.builtin_manipulator(name) for name in ftjam.builtin_manipulators()}
MODELS["paper-3rrrs"] = ftjam.example_manipulator()
#: A location of each model where the jam of branch 0 is restorable (B != 0).
RESTORABLE = {"paper-3rrrs": "A", "gough-stewart": "base_out", "6-rus": "A"}
#: Short paths (13 instants), one per model, for the properties.
PATHS = {name: circle_path(m, n=13) for name, m in MODELS.items()}


def _location(model, name):
    return next(loc for loc in model.backup_locations if loc.name == name)


def _jam_case(model, pose, branch, joint, location):
    """``(B, d)`` of the jam at ``pose`` by the study's batched identity (not the simulation)."""
    cases = failure_cases(model, pose[None], branch, location)
    k = list(model.active[branch]).index(joint)
    return cases.B[k], cases.d[k]


@st.composite
def jams(draw, names=tuple(MODELS)):
    """A model, a branch, an active joint, a restorable location, an axis and a jam instant."""
    name = draw(st.sampled_from(names))
    model = MODELS[name]
    branch = draw(st.integers(0, model.n_branches - 1))
    joint = draw(st.sampled_from(model.active[branch]))
    location = _location(model, RESTORABLE[name])
    axis = draw(unit_vectors())
    poses, times = PATHS[name]
    k = draw(st.integers(1, len(times) - 2))
    return name, branch, joint, location, axis, k


#: The bad-input tests' model and path.
_M = MODELS["paper-3rrrs"]
_POSES, _TIMES = circle_path(_M, n=9)
