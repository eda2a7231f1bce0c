import numpy as np
import pytest

import ftjam
from ftjam.maxmin import global_max_method, max_min_method
from ftjam.model import EXAMPLE_POSE, example_manipulator
from ftjam.study import failure_cases as study_cases


def test_orthogonal_cases_have_the_known_optima():
    B = np.diag([1.0, 2.0, 3.0])
    d = np.array([1.0, 2.0, 3.0])  # f_g(s) = |s_g|
    top = global_max_method(B, d)
    np.testing.assert_allclose(np.abs(top.axis), np.full(3, 3**-0.5), atol=1e-7)
    assert top.log_w == pytest.approx(3 * np.log(3**-0.5), abs=1e-9)
    assert top.gap <= 1e-6
    mm = max_min_method(B, d)
    assert mm.min_f == pytest.approx(3**-0.5, rel=1e-7)
    assert mm.gap <= 1e-6


def test_the_examples_mirror_twins_are_both_found_and_one_is_chosen_by_the_rule():
    """The max-min axis and the global maximum of the paper's example come as mirror twins
    (y -> -y); the result lists both and returns the lexicographically largest in the
    canonical sense, whatever the order the search found them in."""
    cases = study_cases(example_manipulator(), [EXAMPLE_POSE], 0)
    mirror = np.diag([1.0, -1.0, 1.0])
    for method in (max_min_method, global_max_method):
        r = method(cases.B, cases.d)
        assert r.tie and len(r.alternatives) == 2
        first, twin = r.alternatives
        np.testing.assert_allclose(twin, ftjam.checks.canonical_sign(mirror @ first), atol=1e-9)
        assert first[1] > 0 > twin[1]  # equal x, then the larger y wins
        np.testing.assert_array_equal(r.axis, first)
        # seeded with the twin first, the search still returns the same axis
        s = method(cases.B, cases.d, seeds=[twin])
        np.testing.assert_allclose(s.axis, r.axis, atol=1e-9)
