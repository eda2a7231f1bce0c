"""Shared cases of the tests of ftjam.failure (tests/test_failure_*.py)."""

from hypothesis import strategies as st

from conftest import arrays, branch_counts, branch_kinds, manipulators


@st.composite
def cases(draw, n_branches=None, kind=None):
    """A manipulator, a failed branch i, an active jammed joint j and a backup point p."""
    n_branches = draw(branch_counts) if n_branches is None else n_branches
    kind = draw(branch_kinds) if kind is None else kind
    Js, active = draw(manipulators(n_branches, kind))
    i = draw(st.integers(0, n_branches - 1))
    j = draw(st.sampled_from(active[i]))
    p = draw(arrays(3))
    return Js, active, i, j, p
