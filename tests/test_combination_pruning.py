"""The exact pruned path against the full one (ftjam.combination._pruning)."""

import tracemalloc

import numpy as np
import pytest
from combination_helpers import (
    _around_x,
    _both,
    assert_same_combination,
    chunkings,
    grids,
    seeded_cases,
)
from hypothesis import assume, given
from hypothesis import strategies as st

import ftjam
import ftjam.combination
from conftest import (
    clustered_cases,
    failure_cases,
    prune_tie_cases,
    tie_prone_cases,
    unit_vectors,
)
from ftjam.combination import (
    PRUNE_FROM_K,
    PRUNE_GRID_MAX,
    _fragile_order,
    _weight_order,
    default_grid,
    pruned_log_weights,
)
from ftjam.study import failure_cases as study_cases
from ftjam.study import sample_poses


@given(st.one_of(failure_cases(), clustered_cases()), st.booleans(), grids, chunkings)
def test_pruned_path_equals_full_path_on_random_cases(case, weighted, grid, chunk):
    B, d = case
    assert_same_combination(*_both(B, d, weighted, grid, chunk))


@given(
    clustered_cases(min_clusters=2, min_size=50, max_size=150),
    st.booleans(),
    st.sampled_from([2, 3, 4, 8]),
    st.sampled_from([1, 4]),
)
def test_pruned_path_equals_full_path_where_it_prunes(case, weighted, grid, chunk):
    # several clusters of 50 to 150 cases, coarse cells, one or four columns per chunk: most
    # of these sets are pruned, many through bounds of single candidates
    B, d = case
    assert_same_combination(*_both(B, d, weighted, grid, chunk))


@given(st.one_of(tie_prone_cases(), prune_tie_cases()), st.booleans(), grids, chunkings)
def test_pruned_path_equals_full_path_on_tie_prone_cases(case, weighted, grid, chunk):
    B, d = case
    full, pruned = _both(B, d, weighted, grid, chunk)
    assert_same_combination(full, pruned)
    if np.all(full.log_w == -np.inf):  # nothing to prune against: everything was evaluated
        assert pruned.log_w_exact.all() and pruned.degenerate


@pytest.mark.parametrize("x", [0.0, 1e-7, -3e-7])
@pytest.mark.parametrize("weighted", [False, True])
def test_pruned_fragile_candidates_get_their_exact_weights(x, weighted):
    # a heavy cluster about e_x and a few rows (nearly) perpendicular to it: their senses are
    # fragile (|u1 . s_k| <= REALIGN_TOL; tied as well for x = 0), their weights far below the
    # largest, so the pruning drops them and the robust realignment needs them back
    signs = np.array([[1, 1, 1], [1, -1, 1], [1, 1, -1], [1, -1, -1]])
    rows = np.vstack([[x, 1.0, 0.2] * signs, [x, 0.3, 1.0] * signs])  # symmetric, as the cluster
    B = np.vstack([_around_x(250, spread=0.6), rows])
    full, pruned = _both(B, np.ones(len(B)), weighted, 4, 4)
    assert full.fragile and pruned.pruning["kept_by_pruning"] < len(B) / 2
    assert full.degenerate == (x == 0.0)
    assert pruned.log_w_exact[-8:].all()  # the fragile ones, evaluated for their order
    # and they cost their own columns of G, not every candidate's: the weights of the
    # cluster lie far above theirs (lower bounds) and cannot change their order
    stats = pruned.pruning
    assert stats["kept"] <= stats["kept_by_pruning"] + 8 < len(B) / 2
    assert stats["order_candidates"] == 0
    assert_same_combination(full, pruned)


@pytest.mark.parametrize("weighted", [False, True])
def test_candidates_beside_near_tied_fragile_weights_are_evaluated(weighted):
    # mirror twins perpendicular to a heavy cluster (fragile, tied in pairs) and rows a
    # little off that plane (not fragile, |u1 . s| = 2e-6), whose weights lie within a run of
    # REALIGN_TOL steps of the twins': the twins' order may depend on them, so the pruned
    # path evaluates them too, and only them beyond the pruning and the fragile ones
    signs = np.array([[1, 1, 1], [1, -1, 1], [1, 1, -1], [1, -1, -1]])
    twins = np.vstack([[0.0, 1.0, 0.2] * signs, [0.0, 0.3, 1.0] * signs])
    beside = np.vstack([[2e-6, 1.0, 0.2] * signs, [2e-6, 0.3, 1.0] * signs])
    B = np.vstack([_around_x(250, spread=0.6), twins, beside])
    full, pruned = _both(B, np.ones(len(B)), weighted, 4, 4)
    fragile = np.abs(full.u1 @ full.S) <= 1e-6
    assert full.fragile and fragile[-16:-8].all() and not fragile[-8:].any()
    assert pruned.log_w_exact[-16:].all()
    stats = pruned.pruning
    assert 0 < stats["order_candidates"] <= 8
    assert stats["kept"] <= stats["kept_by_pruning"] + 8 + stats["order_candidates"]
    assert_same_combination(full, pruned)


def test_a_fragile_gap_needs_every_weight():
    # three clusters about e_x, e_y and e_z, each the others turned by a third of a turn about
    # (1, 1, 1): sigma_1 = sigma_2 up to rounding, every sense is fragile, and the robust
    # realignment orders every candidate by its weight
    X = _around_x(60, spread=0.6)
    B = np.vstack([X, X[:, [2, 0, 1]], X[:, [1, 2, 0]]])
    full, pruned = _both(B, np.ones(len(B)), False, 4, 4)
    gap = full.singular_values[0] - full.singular_values[1]
    assert full.fragile and gap <= 1e-6 * full.singular_values[0]
    assert pruned.pruning["kept_by_pruning"] < 0.6 * len(B) and pruned.log_w_exact.all()
    assert_same_combination(full, pruned)


@given(clustered_cases(min_clusters=1, min_size=20), unit_vectors(), st.booleans(), grids)
def test_pruned_path_equals_full_path_with_fragile_rows(case, axis, weighted, grid):
    # clustered cases and rows perpendicular to the first one's direction (often fragile)
    B, d = case
    perp = np.cross(B[0], axis)
    assume(np.linalg.norm(perp) >= 0.1 * np.linalg.norm(B[0]))
    B = np.vstack([B, perp, np.cross(B[0], perp)])
    assert_same_combination(*_both(B, np.concatenate([d, [1.0, 0.7]]), weighted, grid, 4))


def test_fragile_order_is_the_weight_order_of_the_fragile_candidates():
    rng = np.random.default_rng(8)
    for _ in range(200):
        K = int(rng.integers(1, 30))
        log_w = np.round(rng.normal(size=K), 5) + rng.choice([0.0, 4e-7, 9e-7], size=K)
        log_w[rng.random(K) < 0.2] = -np.inf
        fragile = rng.random(K) < 0.4
        want = [k for k in _weight_order(log_w, 1e-6) if fragile[k]]
        assert _fragile_order(log_w, fragile, 1e-6).tolist() == want


def test_equal_weights_cannot_be_pruned():
    # the ten axes through opposite vertices of a dodecahedron (one scale, one d): every
    # candidate meets the others at the same angles, so every weight is the same
    phi = (1 + 5**0.5) / 2
    axes = [[1, 1, 1], [1, 1, -1], [1, -1, 1], [-1, 1, 1]]
    axes += [[0, 1 / phi, phi], [0, 1 / phi, -phi], [1 / phi, phi, 0], [1 / phi, -phi, 0]]
    axes += [[phi, 0, 1 / phi], [phi, 0, -1 / phi]]
    B = np.tile(np.array(axes) / np.linalg.norm(axes, axis=1, keepdims=True), (40, 1))
    full, pruned = _both(B, np.ones(len(B)), False, 8, 4)
    assert np.ptp(full.log_w) < 1e-9 * abs(full.log_w.max())
    assert pruned.log_w_exact.all() and pruned.pruning["pruned"] == 0
    assert_same_combination(full, pruned)


def test_the_pruned_path_prunes_the_example():
    model = ftjam.example_manipulator()
    cases = study_cases(model, sample_poses(2000, seed=3, model=model), 0)
    B, d = cases.B, cases.d
    full, pruned = _both(B, d, False, None, 4)
    assert_same_combination(full, pruned)
    stats = pruned.pruning
    assert stats["kept"] < 0.02 * cases.K and stats["terms"] < 0.02 * cases.K**2
    # the grid changes the work, never the result
    again = ftjam.combine(B, d, method="pruned", grid=PRUNE_GRID_MAX, chunk_entries=4 * len(d))
    np.testing.assert_array_equal(again.s_opt, pruned.s_opt)
    assert again.log_w_opt == pruned.log_w_opt and again.best_single == pruned.best_single


@given(failure_cases(), grids)
def test_pruned_log_weights_bound_every_log_weight(case, grid):
    B, d = case
    lw, exact, stats = pruned_log_weights(B, d, grid=grid)
    full = ftjam.log_weights(B, d)
    np.testing.assert_allclose(lw[exact], full[exact], rtol=1e-12, atol=1e-14)
    assert np.all(lw[~exact] >= full[~exact] - 1e-9 * np.maximum(1.0, np.abs(full[~exact])))
    assert lw.max() == pytest.approx(full.max(), rel=1e-12, abs=1e-14) and stats["grid"] == (
        default_grid(len(d)) if grid is None else grid
    )


def test_auto_picks_the_path_by_K():
    rng = np.random.default_rng(5)
    small = ftjam.combine(rng.normal(size=(PRUNE_FROM_K, 3)), np.ones(PRUNE_FROM_K))
    assert small.method == "full" and small.log_w_exact.all()
    assert small.pruning == {
        "method": "full",
        "K": PRUNE_FROM_K,
        "kept": PRUNE_FROM_K,
        "pruned": 0,
        "terms": PRUNE_FROM_K**2,
    }
    K = PRUNE_FROM_K + 1
    B = np.repeat([[1.0, 0.1, 0.2], [0.2, 1.0, -0.3]], [K // 2, K - K // 2], axis=0)
    B += 0.05 * rng.normal(size=(K, 3))
    big = ftjam.combine(B, np.ones(K))
    assert big.method == "pruned" and big.pruning["K"] == K
    assert_same_combination(ftjam.combine(B, np.ones(K), method="full"), big)


def test_the_pruned_path_keeps_G_on_demand():
    B, d, _ = seeded_cases(11, K=30)
    r = ftjam.combine(B, d, method="pruned")
    np.testing.assert_array_equal(r.G, ftjam.ratio_matrix(B, d))


def test_the_pruned_path_holds_no_K_by_K_array():
    # K = 60000 clustered cases: G would take 28.8 GB; the pruned path holds a few arrays of K
    rng = np.random.default_rng(2)
    K = 60_000
    B = np.repeat([[1.0, 0.1, 0.2], [0.2, 1.0, -0.3]], K // 2, axis=0)
    B += 0.05 * rng.normal(size=(K, 3))
    d = rng.uniform(0.5, 1.5, size=K)
    tracemalloc.start()
    r = ftjam.combine(B, d, method="pruned", chunk_entries=4 * K)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert r.pruning["kept"] < 100
    assert peak < 400 * K  # bytes: about 50 float64 values per case, nothing of size K**2


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"method": "fast"}, "method must be one of"),
        ({"method": None}, "method must be one of"),
        ({"grid": 1}, "grid must be an integer from 2 to 32, got 1"),
        ({"grid": 33}, "grid must be an integer from 2 to 32"),
        ({"grid": 4.0}, "grid must be an integer"),
        ({"grid": True}, "grid must be an integer"),
    ],
)
def test_combine_rejects_a_bad_method_or_grid(kwargs, match):
    with pytest.raises(ValueError, match=match):
        ftjam.combine([[1.0, 0.0, 0.0], [0.0, 1.0, 1.0]], [1.0, 1.0], **kwargs)
    if "grid" in kwargs:
        with pytest.raises(ValueError, match=match):
            pruned_log_weights([[1.0, 0.0, 0.0]], [1.0], grid=kwargs["grid"])


def test_default_grid():
    assert [default_grid(K) for K in (1, 255, 256, 20_000, 10**6)] == [2, 2, 2, 17, 32]
    with pytest.raises(ValueError, match="K must be a positive integer"):
        default_grid(0)


@st.composite
def line_cases(draw, max_K=120):
    """Cases whose rows lie on one line (either sense, any length, any ``d``), up to ``1e-13``
    (relative) off it: every weight is tied with the largest."""
    axis = draw(unit_vectors())
    K = draw(st.integers(1, max_K))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    scale = rng.uniform(0.1, 10.0, K) * rng.choice([-1.0, 1.0], K)
    off = draw(st.sampled_from([0.0, 1e-16, 1e-13]))
    B = scale[:, None] * (axis + off * rng.normal(size=(K, 3)))
    return B, rng.uniform(0.05, 2.0, K)


@given(line_cases(), st.booleans(), grids, chunkings)
def test_a_set_on_one_line_is_solved_directly(case, weighted, grid, chunk):
    # every weight ties: no bound can prune, and the pruned path evaluates one candidate, with
    # the same axis, ratios, objective, senses and flags as the full path
    B, d = case
    full, pruned = _both(B, d, weighted, grid, chunk)
    assert pruned.pruning["line"] and pruned.pruning["kept"] == 1
    assert pruned.pruning["terms"] == len(d)
    assert_same_combination(full, pruned)


def test_the_example_forearm_cases_lie_on_one_line():
    # at the middle of the example's forearm the restorable cases of a branch are the jams of
    # one joint, every row B on one line: the pruned path evaluates one column of G, not K
    model = ftjam.example_manipulator()
    location = {loc.name: loc for loc in model.backup_locations}["forearm_mid"]
    cases = study_cases(model, sample_poses(1500, seed=2, model=model), 1, location)
    rule = ftjam.failure.RestorationRule.for_model(model)
    restorable = ~rule.zero_rows(cases.B, rule.floors(cases.force, location.type))
    B, d = cases.B[restorable], cases.d[restorable]
    assert 0 < len(d) < cases.K
    full, pruned = _both(B, d, False, None, None)
    assert pruned.pruning["line"] and pruned.pruning["kept"] == 1
    assert_same_combination(full, pruned)


@pytest.mark.parametrize("spread", [1e-3, 0.2])
def test_rows_off_one_line_take_the_bounds(spread):
    # rows spread about a line by more than the rounding: the weights do not all tie, and the
    # pruned path takes its bounds (the same result as the full path)
    rng = np.random.default_rng(5)
    B = np.array([0.3, -0.8, 0.5]) + spread * rng.normal(size=(400, 3))
    full, pruned = _both(B, rng.uniform(0.5, 1.5, 400), False, None, 4)
    assert "line" not in pruned.pruning
    assert_same_combination(full, pruned)
