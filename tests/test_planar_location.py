"""The planar location search (ftjam.planar._location): regions, cells, the certified optimum."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from test_planar_lines import points2

import ftjam
from ftjam.planar import _location as pl


def test_region_checks():
    with pytest.raises(ValueError, match="at least 3 vertices"):
        pl.check_polygon([[0, 0], [1, 0]])
    with pytest.raises(ValueError, match="convex polygon"):
        pl.check_polygon([[0, 0], [2, 0], [2, 2], [1, 0.5], [0, 2]])
    with pytest.raises(ValueError, match="nonzero area"):
        pl.check_polygon([[0, 0], [1, 1], [2, 2]])
    with pytest.raises(ValueError, match="x_min < x_max"):
        ftjam.box_region(1, 0, 0, 1)
    with pytest.raises(ValueError, match="no backup location restores it"):
        ftjam.best_location([[0, 0]], [0], [1], ftjam.box_region(0, 1, 0, 1))
    with pytest.raises(ValueError, match=r"d\[0\]"):
        ftjam.best_location([[1, 0]], [0], [0], ftjam.box_region(0, 1, 0, 1))
    with pytest.raises(ValueError, match=r"b must have shape \(1,\)"):
        ftjam.best_location([[1, 0]], [0, 1], [1], ftjam.box_region(0, 1, 0, 1))


def _random_cases(seed, K):
    rng = np.random.default_rng(seed)
    W = rng.normal(size=(K, 2))
    b = rng.normal(size=K)
    d = rng.uniform(0.2, 2.0, size=K)
    return W, b, d


@pytest.mark.parametrize("seed", range(6))
def test_cells_tile_the_region_with_constant_signs(seed):
    W, b, _ = _random_cases(seed, 4)
    region = ftjam.box_region(-1.5, 1.0, -1.0, 2.0)
    cells = ftjam.arrangement_cells(W, b, region)
    area = sum(pl._area(V) for V, _ in cells)
    assert abs(area - pl._area(region)) <= 1e-9
    for V, signs in cells:
        assert np.all(signs[None, :] * (V @ W.T + b) >= -1e-9)
        assert np.all(signs * (V.mean(axis=0) @ W.T + b) > 0)
    assert len({tuple(s) for _, s in cells}) == len(cells)


@pytest.mark.parametrize("seed", range(8))
def test_location_search_against_a_dense_grid(seed):
    K = 1 + seed % 5
    W, b, d = _random_cases(100 + seed, K)
    region = np.array([[-1.0, -1.0], [1.5, -0.5], [1.2, 1.4], [-0.8, 1.0]])
    res = ftjam.best_location(W, b, d, region)
    # a dense grid of the region's bounding box, restricted to the region
    xs = np.linspace(-1.0, 1.5, 501)
    ys = np.linspace(-1.0, 1.4, 481)
    G = np.stack(np.meshgrid(xs, ys), axis=-1).reshape(-1, 2)
    edges = np.roll(region, -1, axis=0) - region
    inside = np.all(ftjam.cross2(edges[None], G[:, None] - region[None]) >= 0, axis=1)
    values = ftjam.log_ratio_product(W, b, d, G[inside])
    grid_best = float(np.max(values))
    assert res.log_product >= grid_best - 1e-9
    assert res.upper_bound >= grid_best
    assert res.gap <= 1e-6
    # the optimum is in the region and the reported ratios are the ratios there
    assert np.all(ftjam.cross2(edges, res.A_opt - region) >= -1e-9)
    np.testing.assert_allclose(res.f_opt, np.abs(W @ res.A_opt + b) / d)
    # the grid's best is close: the grid spacing is 5e-3, the objective Lipschitz near it
    assert grid_best >= res.log_product - 0.5


@given(points2, st.floats(-1, 1), st.floats(0.1, 2))
def test_single_case_search_is_the_farthest_vertex(w, b, d):
    assume(np.linalg.norm(w) > 1e-3)
    region = ftjam.box_region(-1, 2, -0.5, 1)
    A, f = ftjam.best_location_single(w, b, d, region)
    assert f == pytest.approx(float(np.max(np.abs(region @ w + b) / d)))
    res = ftjam.best_location([w], [b], [d], region)
    assert res.log_product == pytest.approx(np.log(f), abs=1e-9)
