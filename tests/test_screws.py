import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import ftjam
from conftest import arrays, rotations, unit_vectors
from ftjam.screws import skew, twist_axis


@given(unit_vectors(), arrays(3, -2.0, 2.0))
def test_moment_matrix_maps_axis_to_column(a, p):
    np.testing.assert_allclose(ftjam.moment_matrix(p) @ a, ftjam.revolute_column(a, p), atol=1e-12)


def test_moment_matrix_matches_eq_8_layout():
    px, py, pz = 0.3, -0.2, 0.416
    C = ftjam.moment_matrix([px, py, pz])
    expected = np.array(
        [[1, 0, 0], [0, 1, 0], [0, 0, 1], [0, pz, -py], [-pz, 0, px], [py, -px, 0]], dtype=float
    )
    np.testing.assert_array_equal(C, expected)


def test_revolute_column_normalizes_axis():
    c = ftjam.revolute_column([0, 0, 5], [1, 2, 3])
    np.testing.assert_allclose(c, [0, 0, 1, -2, 1, 0])


@given(unit_vectors(), arrays(3, -2.0, 2.0), arrays(3, -2.0, 2.0))
def test_revolute_column_is_independent_of_the_point_on_the_axis(a, A, P):
    c1 = ftjam.revolute_column(a, P - A)
    c2 = ftjam.revolute_column(a, P - (A + 2.5 * a))
    np.testing.assert_allclose(c1, c2, atol=1e-12)


def test_column_errors():
    with pytest.raises(ValueError, match="axis must be a nonzero axis"):
        ftjam.revolute_column([0, 0, 0], [1, 0, 0])
    with pytest.raises(ValueError, match="p must have shape"):
        ftjam.revolute_column([0, 0, 1], [1, 0])
    with pytest.raises(ValueError, match="finite"):
        ftjam.moment_matrix([np.nan, 0, 0])
    with pytest.raises(ValueError, match="nonzero"):
        ftjam.prismatic_column([0, 0, 0])


@given(rotations, arrays(3, -2.0, 2.0), arrays(6, -2.0, 2.0), arrays(6, -2.0, 2.0))
def test_frame_change_preserves_reciprocal_product(R, t, c, N):
    T, W = ftjam.twist_transform(R, t), ftjam.wrench_transform(R, t)
    assert np.isclose((W @ N) @ (T @ c), N @ c, rtol=1e-10, atol=1e-12)


@given(unit_vectors(), arrays((3, 3), -2.0, 2.0), rotations)
def test_twist_transform_moves_column_to_new_frame(a, points, R):
    """A revolute column transformed by T equals the column built in the new frame."""
    A, P, Q = points
    # new frame: x' = R x; new reference point Q (given in the new frame)
    c_old = ftjam.revolute_column(a, P - A)
    T = ftjam.twist_transform(R, R @ P - Q)
    c_new = ftjam.revolute_column(R @ a, Q - R @ A)
    np.testing.assert_allclose(T @ c_old, c_new, atol=1e-10)


def test_skew():
    v, w = np.array([1.0, -2.0, 0.5]), np.array([0.3, 0.1, -4.0])
    np.testing.assert_allclose(skew(v) @ w, np.cross(v, w))
    np.testing.assert_allclose(skew(v), -skew(v).T)


@given(
    arrays((2,), -2.0, 2.0),
    st.sampled_from([1.0, -3.0]),
)
def test_planar_revolute_column_is_the_spatial_column_in_the_plane(p, sense):
    """[omega_z; v_x; v_y] of revolute_column(+-e_z, (p_x, p_y, 0)); the other rows vanish."""
    spatial = ftjam.revolute_column([0.0, 0.0, sense], [p[0], p[1], 0.0])
    np.testing.assert_allclose(spatial[[0, 1, 5]], 0.0, atol=1e-15)
    np.testing.assert_allclose(ftjam.planar_revolute_column(p, sense), spatial[[2, 3, 4]])


def test_planar_prismatic_column_is_the_spatial_column_in_the_plane():
    spatial = ftjam.prismatic_column([3.0, 4.0, 0.0])
    np.testing.assert_allclose(ftjam.planar_prismatic_column([3.0, 4.0]), spatial[[2, 3, 4]])


@given(unit_vectors(), arrays(3, -2.0, 2.0), arrays(3, -2.0, 2.0))
def test_twist_axis_recovers_the_joint_axis_line(a, A, P):
    direction, A0 = twist_axis(ftjam.revolute_column(3.0 * a, P - A), P)
    np.testing.assert_allclose(direction, a, atol=1e-12)
    np.testing.assert_allclose(np.cross(A0 - A, a), 0.0, atol=1e-9)  # A0 is on the axis
    assert abs((A0 - P) @ a) <= 1e-9  # ... and it is the point nearest to P


def test_point_in_frame_rounds_a_batch_as_each_pose_alone():
    """``t + R p`` of a batch is, row by row and bit for bit, the same as of each row alone
    (a matrix product may round a batch differently), and equals the matrix product to
    rounding."""
    rng = np.random.default_rng(4)
    for n in (1, 2, 3, 7, 50):
        R, t, p = rng.normal(size=(n, 3, 3)), rng.normal(size=(n, 3)), rng.normal(size=3)
        batch = ftjam.screws.point_in_frame(R, t, p)
        for k in range(n):
            np.testing.assert_array_equal(batch[k], ftjam.screws.point_in_frame(R[k], t[k], p))
        np.testing.assert_allclose(batch, t + R @ p, rtol=1e-14, atol=1e-14)
