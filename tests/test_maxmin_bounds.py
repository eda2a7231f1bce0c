import numpy as np
import pytest
from hypothesis import given
from methods_helpers import methods_cases, random_directions

from conftest import arrays, unit_rows
from ftjam.maxmin import (
    hemisphere_triangles,
    log_weight_bounds,
    log_weight_of,
    subdivide_triangles,
    triangle_caps,
    worst_ratio_bounds,
    worst_ratio_of,
)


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
