import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

import ftjam
from conftest import (
    arrays,
    failure_cases,
    fewer_examples,
    perturbed,
    tie_prone_cases,
    unit_rows,
    unit_vectors,
)
from ftjam.methods import (
    METHODS,
    best_single_method,
    compare_methods,
    global_max_method,
    hemisphere_triangles,
    log_weight_bounds,
    log_weight_of,
    max_min_method,
    paper_method,
    refine_log_weight,
    refine_worst_ratio,
    robust_method,
    subdivide_triangles,
    triangle_caps,
    weighted_method,
    worst_ratio_bounds,
    worst_ratio_of,
)
from ftjam.model import EXAMPLE_POSE, example_manipulator
from ftjam.study import failure_cases as study_cases
from ftjam.study import sample_poses

#: A small search budget: the bounds stay certified, the gaps may stay wider.
SEARCH = {"level": 3, "max_entries": 10**6}


def seeded_cases(seed, K=None):
    rng = np.random.default_rng(seed)
    K = int(rng.integers(1, 25)) if K is None else K
    B = rng.normal(size=(K, 3)) * rng.uniform(0.2, 2.0, size=(K, 1))
    d = rng.uniform(0.2, 2.0, size=K)
    return B, d, rng


def random_directions(rng, n):
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def angle(u, v):
    return 2.0 * np.arcsin(np.minimum(np.linalg.norm(u - v, axis=-1) / 2.0, 1.0))


# -- the triangulation and its caps ----------------------------------------------------------


def test_hemisphere_triangles_cover_every_axis_up_to_sense():
    rng = np.random.default_rng(0)
    T = hemisphere_triangles(3)
    C, rho = triangle_caps(T)
    s = random_directions(rng, 4000)
    ang = np.minimum(angle(s[:, None], C[None]), angle(-s[:, None], C[None]))
    assert np.all((ang <= rho[None]).any(axis=1))
    assert T.shape[0] < 20 * 4**3  # only the triangles that meet z >= 0


def test_children_tile_their_parent():
    rng = np.random.default_rng(1)
    T = hemisphere_triangles(0)[:3]
    kids = subdivide_triangles(T)
    assert kids.shape == (12, 3, 3)
    np.testing.assert_allclose(np.linalg.norm(kids, axis=2), 1.0)
    Ck, rk = triangle_caps(kids)
    for t, tri in enumerate(T):
        w = rng.dirichlet(np.ones(3), size=500)  # points of the spherical triangle
        pts = w @ tri
        pts /= np.linalg.norm(pts, axis=1, keepdims=True)
        ang = angle(pts[:, None], Ck[None, 4 * t : 4 * t + 4])
        assert np.all((ang <= rk[None, 4 * t : 4 * t + 4]).any(axis=1))


#: Fixed small perturbations of an axis, for the local-optimality checks.
NUDGES = random_directions(np.random.default_rng(11), 20)

methods_cases = failure_cases(min_K=1, max_K=24)


@given(methods_cases, unit_rows(6), arrays(6, 1e-4, 0.5))
def test_cap_bounds_hold_at_every_point_of_the_cap(case, C, rho):
    B, d = case
    rng = np.random.default_rng(0)  # the points of each cap at which the bound is checked
    value, upper = log_weight_bounds(B, d, C, rho)
    mvalue, mupper = worst_ratio_bounds(B, d, C, rho)
    for m in range(6):
        assert value[m] == pytest.approx(log_weight_of(B, d, C[m]), rel=1e-9, abs=1e-9)
        assert mvalue[m] == pytest.approx(worst_ratio_of(B, d, C[m]), rel=1e-12)
        # points of the cap, the boundary included
        t = random_directions(rng, 300)
        t -= (t @ C[m])[:, None] * C[m]
        t /= np.linalg.norm(t, axis=1, keepdims=True)
        th = rho[m] * np.sqrt(rng.uniform(0, 1, 300))
        th[:20] = rho[m]
        S = np.cos(th)[:, None] * C[m] + np.sin(th)[:, None] * t
        f = np.abs(S @ B.T) / d
        with np.errstate(divide="ignore"):
            assert np.all(np.log(f).sum(axis=1) <= upper[m])
        assert np.all(f.min(axis=1) <= mupper[m])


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


# -- the methods -----------------------------------------------------------------------------


def _paper_axis(B, d, weighted=False):
    """Eqs. (13)-(18) written out once more in plain NumPy, from the paper's text."""
    S = B / np.linalg.norm(B, axis=1, keepdims=True)  # eq. (11): s_k = B_k / |B_k|
    G = np.abs(B @ S.T) / d[:, None]  # eq. (15): G[g, k] = f_g(s_k)
    with np.errstate(divide="ignore"):  # a zero ratio: log -inf
        log_w = np.log(G).sum(axis=0)  # eq. (16), in log space
    Sw = S.T * np.exp(log_w - log_w.max())  # eq. (17), scaled by the largest weight
    U, sigma, _ = np.linalg.svd(Sw)
    u1 = U[:, 0]  # eq. (17): first left singular vector
    aligned = S * np.sign(S @ u1)[:, None]  # eq. (18): every s_k on the side of u1
    total = aligned.T @ (np.exp(log_w - log_w.max()) if weighted else np.ones(len(d)))
    # how well the answer is determined: the gap after sigma_1, the sides of u1, the sum
    sigma = np.append(sigma, 0.0)
    margin = min((sigma[0] - sigma[1]) / sigma[0], np.abs(S @ u1).min(), np.linalg.norm(total))
    return total / np.linalg.norm(total), log_w, margin


def _log_w_at(B, d, s):
    return float(np.sum(np.log(np.abs(B @ s) / d)))


@given(failure_cases(min_K=2, max_K=30))
def test_the_paper_variants_follow_eqs_13_to_18(case):
    B, d = case
    assume(not ftjam.combine(B, d).degenerate)  # a tie: the paper's rule leaves the sense open
    _, log_w, margin = _paper_axis(B, d)
    # away from a tie, so that rounding cannot choose between two answers
    assume(margin > 1e-3 and _paper_axis(B, d, True)[2] > 1e-3)
    # and away from the library's zero rule (a ratio with |cos| <= TOL counts as zero), which
    # test_combination.py checks on its own
    cos = np.abs(B @ B.T) / np.outer(np.linalg.norm(B, axis=1), np.linalg.norm(B, axis=1))
    assume(np.all((cos == 0) | (cos > 1e-6)))
    for method, weighted in ((paper_method, False), (weighted_method, True)):
        r = method(B, d)
        want, _, _ = _paper_axis(B, d, weighted)
        assert min(np.abs(r.axis - want).max(), np.abs(r.axis + want).max()) < 1e-9
        assert r.log_w == pytest.approx(_log_w_at(B, d, want), rel=1e-9)
        assert r.min_f == pytest.approx(np.min(np.abs(B @ want) / d), rel=1e-9)
    # the best single axis: an s_k of largest weight (ties allowed), by brute force over k
    best = best_single_method(B, d)
    S = B / np.linalg.norm(B, axis=1, keepdims=True)
    top = [k for k in range(len(d)) if log_w[k] >= log_w.max() - 1e-9 * max(1.0, abs(log_w.max()))]
    assert any(
        min(np.abs(best.axis - S[k]).max(), np.abs(best.axis + S[k]).max()) < 1e-12 for k in top
    )
    assert best.log_w == pytest.approx(log_w.max(), rel=1e-9)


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


def test_objectives_and_errors():
    B = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])
    assert log_weight_of(B, [1, 1], [0, 1, 0]) == -np.inf
    assert log_weight_of(B, [1, 1], [1e-12, 1, 0]) == -np.inf  # |cos| <= TOL counts as zero
    s = np.array([1.0, 1.0, 0.0]) / 2**0.5
    assert log_weight_of(B, [1, 1], s) == pytest.approx(np.log(0.5))
    assert worst_ratio_of(B, [1, 2], s) == pytest.approx(0.5**0.5 / 2)
    with pytest.raises(ValueError, match="nonzero axis"):
        log_weight_of(B, [1, 1], [0, 0, 0])
    with pytest.raises(ValueError, match="unknown method"):
        compare_methods(B, [1, 1], methods=["paper", "newton"])
    with pytest.raises(ValueError, match="level must be"):
        hemisphere_triangles(12)
    with pytest.raises(ValueError, match="rho must lie"):
        log_weight_bounds(B, [1, 1], [[0, 0, 1.0]], [2.0])
    with pytest.raises(ValueError, match="B\\[0\\] is zero"):
        global_max_method([[0, 0, 0], [1.0, 0, 0]], [1, 1])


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


def test_the_simple_methods_take_the_exact_pruned_path():
    model = ftjam.example_manipulator()
    cases = study_cases(model, sample_poses(1500, seed=4, model=model), 0)
    B, d = cases.B, cases.d
    chunk = {"chunk_entries": 4 * cases.K}
    for method, weighted in ((paper_method, False), (weighted_method, True)):
        r = method(B, d)
        full = ftjam.combine(B, d, weighted=weighted, guarantee=False, method="full", **chunk)
        np.testing.assert_allclose(r.axis, full.paper_s_opt, rtol=0, atol=1e-12)
        assert r.details["kept"] < cases.K / 10
    r = robust_method(B, d)
    np.testing.assert_allclose(
        r.axis, ftjam.combine(B, d, method="full", **chunk).s_opt, atol=1e-12
    )
    assert r.details["kept"] < cases.K / 10
    best = best_single_method(B, d)
    full_log_w = ftjam.log_weights(B, d, **chunk)
    k = best.details["k"]
    assert k == int(np.argmax(full_log_w)) and best.details["kept"] < cases.K / 10
    np.testing.assert_allclose(abs(best.axis @ B[k]), np.linalg.norm(B[k]), rtol=1e-15)
