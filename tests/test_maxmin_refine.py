import numpy as np
import pytest
from hypothesis import assume, given
from methods_helpers import methods_cases, random_directions

from conftest import unit_vectors
from ftjam.maxmin import log_weight_of, refine_log_weight, refine_worst_ratio, worst_ratio_of

#: Fixed small perturbations of an axis, for the local-optimality checks.
NUDGES = random_directions(np.random.default_rng(11), 20)


# -- local refinement ------------------------------------------------------------------------


@given(methods_cases, unit_vectors())
def test_newton_refinement_reaches_a_local_maximum_of_its_cell(case, s0):
    B, d = case
    # a local refinement starts inside a cell: at a zero of some f_g it has no gradient
    assume(np.all(np.abs(B @ s0) / d > 1e-6))
    s, v = refine_log_weight(B, d, s0)
    assert v >= log_weight_of(B, d, s0)
    assert v == pytest.approx(log_weight_of(B, d, s), rel=1e-12)
    for nudge in NUDGES:  # nearby axes are not better
        assert log_weight_of(B, d, s + 1e-4 * nudge) <= v + 1e-9


@given(methods_cases, unit_vectors())
def test_worst_ratio_refinement_never_loses_and_is_locally_optimal(case, s0):
    B, d = case
    assume(np.all(np.abs(B @ s0) / d > 1e-6))  # as above: start inside a cell
    s, v = refine_worst_ratio(B, d, s0)
    assert v >= worst_ratio_of(B, d, s0) * (1 - 1e-12)
    for nudge in NUDGES:
        assert worst_ratio_of(B, d, s + 1e-5 * nudge) <= v * (1 + 1e-7)
