import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

import ftjam
from conftest import arrays
from ftjam.regions import (
    box_region_3d,
    characteristic_length,
    default_region,
    polygon_region,
    segment_region,
    unit_free_log_w,
)

MODEL = ftjam.example_manipulator()


@given(arrays(3), arrays(3), st.integers(2, 9))
def test_segment_samples_lie_on_the_segment_and_hold_both_ends(a, b, n):
    assume(np.linalg.norm(b - a) >= 1e-3)
    r = segment_region(a, b)
    X = r.point(r.sample(n))
    np.testing.assert_allclose(X[0], a, atol=1e-15)
    np.testing.assert_allclose(X[-1], b, atol=1e-15)
    # every sample point is on the segment: distances to the ends add up to its length
    d = np.linalg.norm(X - a, axis=1) + np.linalg.norm(X - b, axis=1)
    np.testing.assert_allclose(d, np.linalg.norm(b - a))


def test_box_samples_hold_the_corners_and_stay_inside():
    r = box_region_3d([-0.05, -0.05, 0.0], [0.05, 0.05, 0.25])
    X = r.point(r.sample(6))
    for corner in r.vertices:
        assert np.min(np.linalg.norm(X - corner, axis=1)) < 1e-12
    assert np.all(X >= [-0.05, -0.05, 0.0]) and np.all(X <= [0.05, 0.05, 0.25])
    flat = box_region_3d([0, 0, 0], [0.1, 0.2, 0.0])  # a side of zero length: a rectangle
    assert np.all(flat.point(flat.sample(5))[:, 2] == 0.0)


@given(st.floats(0.1, 1.0), st.integers(3, 8), arrays(3))
def test_polygon_samples_are_inside_and_the_edges_bound_the_domain(radius, n, c):
    angles = np.linspace(0, 2 * np.pi, n, endpoint=False)
    V = c + radius * np.column_stack([np.cos(angles), np.sin(angles), 0 * angles])
    r = polygon_region(V[::-1])  # either sense
    T = r.sample(7)
    assert r.contains(T).all()
    X = r.point(T)
    np.testing.assert_allclose(X[:, 2], c[2], atol=1e-12)
    assert np.all(np.linalg.norm(X[:, :2] - c[:2], axis=1) <= radius + 1e-9)
    outside = r._polygon_params().mean(axis=0) + 2.5 * radius * np.array([1.0, 0.0])
    assert not r.contains(outside)


def test_regions_refuse_bad_input():
    with pytest.raises(ValueError, match="b must differ from a"):
        segment_region([0, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match="low must not exceed high"):
        box_region_3d([0, 0, 1], [1, 1, 0])
    with pytest.raises(ValueError, match="coplanar"):
        polygon_region([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0.5]])
    with pytest.raises(ValueError, match="convex"):
        polygon_region([[0, 0, 0], [2, 0, 0], [2, 2, 0], [1, 0.5, 0], [0, 2, 0]])
    with pytest.raises(ValueError, match="samples"):
        segment_region([0, 0, 0], [1, 0, 0]).sample(1)


def test_default_regions_follow_the_description():
    base = default_region(MODEL, "base", 0)  # the base triangle in branch 1's base frame
    assert base.kind == "polygon" and base.vertices.shape == (3, 3)
    corners_world = MODEL.base_points
    o, R = MODEL.link_frame(MODEL.home_pose, "base", 0)
    np.testing.assert_allclose(
        np.sort(np.linalg.norm(o + base.vertices @ R.T, axis=1)),
        np.sort(np.linalg.norm(corners_world, axis=1)),
    )
    forearm = default_region(MODEL, "forearm", 0)  # from joint 2 to the spherical centre
    np.testing.assert_allclose(forearm.size, MODEL.geometry.forearm)
    gs = ftjam.builtin_manipulator("gough-stewart")
    plate = default_region(gs, 0, 0)
    assert plate.vertices.shape == (6, 3)  # the hexagon of the six base joints
    leg = default_region(gs, 2, 0)  # the cylinder: from the universal joint to the sphere
    assert leg.kind == "segment"
    with pytest.raises(ValueError, match="no extent"):
        default_region(gs, 1, 0)  # between the two axes of the universal joint


def test_characteristic_lengths_are_the_documented_ones():
    assert np.isclose(characteristic_length(MODEL), MODEL.geometry.e)
    gs = ftjam.builtin_manipulator("gough-stewart")
    assert np.isclose(characteristic_length(gs), 0.3)  # the platform joints' circle
    low, high = gs.workspace
    assert np.isclose(
        characteristic_length(gs, "workspace"), np.linalg.norm(high[3:] - low[3:]) / 2
    )
    assert characteristic_length(gs, "size") == gs.size
    assert characteristic_length(gs, 0.25) == 0.25
    for bad in (0.0, -1.0, "diameter"):
        with pytest.raises(ValueError, match="length"):
            characteristic_length(gs, bad)


@given(st.floats(-50, 50), st.lists(st.sampled_from(["1", "m", "1/m"]), min_size=1, max_size=8),
       st.floats(0.01, 10.0), st.floats(0.1, 10.0))  # fmt: skip
def test_unit_free_scores_do_not_depend_on_the_length_unit(log_w, units, length, factor):
    # ratios in a length unit `factor` times smaller: each "m" ratio grows by factor, each
    # "1/m" one shrinks by it, and L is `factor` times larger: the unit-free score is the same
    e = sum({"1": 0, "m": 1, "1/m": -1}[u] for u in units)
    rescaled = log_w + e * np.log(factor)
    np.testing.assert_allclose(
        unit_free_log_w(rescaled, units, length * factor), unit_free_log_w(log_w, units, length),
        atol=1e-9,
    )  # fmt: skip
    with pytest.raises(ValueError, match="units"):
        unit_free_log_w(log_w, ["kg"], length)
