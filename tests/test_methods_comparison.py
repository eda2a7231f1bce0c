import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from methods_helpers import SEARCH, methods_cases, random_directions

from conftest import arrays, fewer_examples, perturbed, tie_prone_cases
from ftjam.methods import (
    METHODS,
    best_single_method,
    compare_methods,
    global_max_method,
    max_min_method,
    paper_method,
    weighted_method,
)
from ftjam.model import EXAMPLE_POSE, example_manipulator
from ftjam.study import failure_cases as study_cases
from ftjam.study import sample_poses


@fewer_examples(3)
@given(methods_cases)
def test_global_max_and_max_min_dominate_within_their_certified_gaps(case):
    B, d = case
    rng = np.random.default_rng(0)  # the axes at which the certified bounds are checked
    res = compare_methods(B, d, lagrange_timeout=None, **SEARCH)
    assert list(res) == [m for m in METHODS if m != "lagrange"]
    assert res.skipped == {"lagrange": "not attempted"}
    top, mm = res["global_max"], res["max_min"]
    assert top.gap >= 0 and mm.gap >= 0
    for r in res.values():
        assert r.log_w <= top.upper_bound
        assert r.log_w <= top.log_w + 1e-9  # seeded with the others' axes
        assert r.min_f <= mm.upper_bound
        assert r.min_f <= mm.min_f * (1 + 1e-12)
        np.testing.assert_allclose(np.linalg.norm(r.axis), 1.0)
    # the bounds hold on the whole sphere, not only at the methods' axes
    f = np.abs(random_directions(rng, 2000) @ B.T) / d
    with np.errstate(divide="ignore"):
        assert np.all(np.log(f).sum(axis=1) <= top.upper_bound)
    assert np.all(f.min(axis=1) <= mm.upper_bound)


def test_a_single_case_is_solved_by_eq_11():
    B, d = np.array([[0.3, -0.4, 1.2]]), np.array([0.5])
    for r in (paper_method(B, d), global_max_method(B, d), max_min_method(B, d)):
        assert r.min_f == pytest.approx(np.linalg.norm(B) / 0.5, rel=1e-9)


def test_study_cases_of_the_manipulator():
    model = example_manipulator()
    cases = study_cases(model, sample_poses(40, seed=2), 0)
    res = compare_methods(cases.B, cases.d, lagrange_timeout=None)
    assert res["global_max"].log_w >= res["paper"].log_w
    assert res["max_min"].min_f >= res["paper"].min_f
    assert res["global_max"].gap <= 1e-6


def test_lagrange_agrees_with_the_global_maximum_on_the_example():
    model = example_manipulator()
    cases = study_cases(model, [EXAMPLE_POSE], 0)
    res = compare_methods(cases.B, cases.d, lagrange_timeout=60, **SEARCH)
    lag = res["lagrange"]
    assert lag.log_w <= res["global_max"].upper_bound
    # its inputs are rounded to 6 digits: it lands on the global maximum to that precision
    assert lag.log_w == pytest.approx(res["global_max"].log_w, abs=1e-5)
    # B_1 and B_2 are orthogonal here, and |B_1 s| |B_2 s| is largest half-way between their
    # directions: the paper's s_opt (or its mirror image) is the global maximum
    assert res["paper"].log_w == pytest.approx(res["global_max"].log_w, abs=1e-9)


# -- floating-point noise decides nothing ---------------------------------------------------


def _shown(x, decimals=6):
    return (np.round(np.asarray(x, dtype=float), decimals) + 0.0).tolist()


@fewer_examples(6)
@given(tie_prone_cases(max_pairs=3), st.data())
def test_noise_of_1e_12_changes_no_chosen_axis_or_tie(case, data):
    """Mirror twins and other exact ties: every method returns the same axis (to the printed
    digits) and the same alternatives after a perturbation of 1e-12 of the cases' size."""
    B, d = case
    nB, nd = data.draw(arrays(B.shape)), data.draw(arrays(d.shape))
    B2, d2 = perturbed(B, nB), d * (1.0 + 1e-12 * nd)
    for method in (best_single_method, paper_method, weighted_method):
        a, b = method(B, d), method(B2, d2)
        assert _shown(b.axis) == _shown(a.axis), method.__name__
        assert _shown(b.alternatives) == _shown(a.alternatives), method.__name__
    for method in (max_min_method, global_max_method):
        a, b = method(B, d, **SEARCH), method(B2, d2, **SEARCH)
        assert _shown(b.axis, 5) == _shown(a.axis, 5), method.__name__
        assert len(b.alternatives) == len(a.alternatives), method.__name__
