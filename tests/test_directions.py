"""Directions: one sense rule, one Lambert map, one zero rule, the same for every function.

Every public function that returns an axis, and every projection of the hemisphere maps, is
called on one tie-prone set of lines (on and next to the equator, mirror pairs, a negligible
leading component) and must give the same sense and the same point of the map.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given

import ftjam
from conftest import unit_rows, unit_vectors
from ftjam.checks import TOL, canonical_axis, canonical_sign
from ftjam.directions import (
    direction_angles,
    fold_to_upper,
    lambert_project,
    lambert_unproject,
    sphere_directions,
    unit_directions,
)
from ftjam.plotting import hemisphere_direction, hemisphere_point

#: Lines where a sense or fold rule can differ: on the equator (mirror pairs, a zero or
#: negligible first component), within 1e-12 of it on either side, and off it.
TIE_PRONE = np.array(
    [
        [-1.0, 1.0, 0.0],
        [1.0, -1.0, 0.0],
        [-1.0, -1.0, 0.0],
        [0.0, -1.0, 0.0],
        [-1.0, 0.0, 0.0],
        [1e-12, -1.0, 0.0],
        [-1e-12, 1.0, 0.0],
        [-1.0, 1.0, 1e-12],
        [-1.0, 1.0, -1e-12],
        [0.0, 0.0, -1.0],
        [-0.6, 0.0, 0.8],
        [0.6, 0.0, -0.8],
        [0.5, -0.5, -(0.5**0.5)],
    ]
)
UNIT = TIE_PRONE / np.linalg.norm(TIE_PRONE, axis=1, keepdims=True)


def test_the_issue_s_example_lands_at_one_point():
    """The axis (-1, 1, 0)/sqrt 2: the same sense and the same point of every map."""
    a = np.array([-1.0, 1.0, 0.0]) / np.sqrt(2.0)
    expected = np.array([1.0, -1.0]) / np.sqrt(2.0)
    np.testing.assert_allclose(canonical_axis(a)[:2], expected)
    np.testing.assert_allclose(lambert_project(a)[0], expected)
    np.testing.assert_allclose(hemisphere_point(a), expected)
    np.testing.assert_allclose(hemisphere_point(-a), expected)


@pytest.mark.parametrize("k", range(len(UNIT)))
def test_every_axis_function_gives_the_one_sense(k):
    v = UNIT[k]
    canon = canonical_axis(v)
    np.testing.assert_allclose(canon, canonical_sign(v), atol=1e-15)
    for w in (v, -v):
        np.testing.assert_allclose(canonical_axis(w), canon, atol=1e-15)
        # eq. (11) with p_r = 0: B = N_omega, the axis is B / |B| in the canonical sense
        np.testing.assert_allclose(
            ftjam.optimal_backup_axis(np.r_[w, 0.0, 0.0, 0.0], np.zeros(3)), canon, atol=1e-15
        )
        # one failure case: the combination returns its single-case axis
        np.testing.assert_allclose(ftjam.combine([w], [1.0]).s_opt, canon, atol=1e-15)
        # the upper representative: the canonical sense on the equator, z > 0 off it
        up = fold_to_upper(w)[0]
        if abs(v[2]) <= TOL:
            np.testing.assert_allclose(up, canon, atol=1e-15)
        else:
            np.testing.assert_allclose(up, v * np.sign(v[2]), atol=1e-15)


@pytest.mark.parametrize("k", range(len(UNIT)))
def test_every_projection_gives_the_one_point(k):
    v = UNIT[k]
    xy = lambert_project(v)[0]
    for w in (v, -v):
        np.testing.assert_array_equal(lambert_project(w)[0], xy)
        np.testing.assert_array_equal(hemisphere_point(w), xy)
    np.testing.assert_allclose(hemisphere_point(-3.0 * v), xy, atol=1e-15)
    np.testing.assert_allclose(lambert_unproject(*xy), fold_to_upper(v)[0], atol=1e-12)
    np.testing.assert_allclose(hemisphere_direction(xy), fold_to_upper(v)[0], atol=1e-12)
    assert xy @ xy <= 1.0 + 1e-12


def test_every_log_weight_applies_the_one_zero_rule():
    """A ratio within TOL |B_g| of zero is 0: log w = -inf, wherever log w is computed."""
    B = np.array([[1.0, 0.0, 0.0], [0.0, 2.0, 1.0]])
    d = np.array([1.0, 0.5])
    s = np.array([1e-12, 0.6, 0.8])
    s /= np.linalg.norm(s)
    assert ftjam.failure.log_weight(B, d, s) == -np.inf
    assert ftjam.failure.axis_ratios(B, d, s)[0] == 0.0
    assert ftjam.plotting.log_weight_field(B, d, s) == -np.inf
    assert ftjam.combination.log_weights(B, d, s[:, None])[0] == -np.inf
    assert ftjam.combination.optimal_ratios(B, d, s)[0] == 0.0
    assert ftjam.methods.log_weight_of(B, d, s) == -np.inf
    # away from the zero rule, every form gives the same number
    t = np.array([0.6, 0.0, 0.8])
    expected = np.log(0.6) + np.log(0.8 / 0.5)
    for value in (
        ftjam.failure.log_weight(B, d, t),
        ftjam.plotting.log_weight_field(B, d, t),
        ftjam.combination.log_weights(B, d, t[:, None])[0],
        ftjam.methods.log_weight_of(B, d, t),
        np.log(ftjam.combination.optimal_ratios(B, d, t)).sum(),
    ):
        assert value == pytest.approx(expected, rel=1e-14)


# Moved with the projection from tests/test_plotting_hemisphere.py.


@given(unit_rows(20))
def test_projection_is_the_same_for_both_senses_and_inverts(s):
    xy = lambert_project(s)
    assert np.allclose(xy, lambert_project(-s))
    assert np.all(np.sum(xy**2, axis=1) <= 1.0 + 1e-12)
    back = lambert_unproject(xy[:, 0], xy[:, 1])
    assert np.allclose(back, fold_to_upper(s))
    assert np.allclose(np.abs(np.sum(back * s, axis=1)), 1.0)


def test_projection_keeps_areas():
    """Equal-area: a polar cap of height h (solid angle 2 pi h) maps to a disk of area pi h."""
    for h in (0.1, 0.5, 1.0):
        edge = np.array([np.sqrt(1 - (1 - h) ** 2), 0.0, 1.0 - h])
        r = np.linalg.norm(lambert_project(edge)[0])
        assert np.pi * r**2 == pytest.approx(2 * np.pi * h / 2)


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: lambert_project([0.0, 0.0, 0.0]), "s must hold nonzero directions"),
        (lambda: lambert_project([[1.0, 2.0]]), "s must have shape"),
        (lambda: lambert_project([0.0, 0.0, 0.0], name="a"), "a must hold nonzero"),
        (lambda: unit_directions([[1.0, np.nan, 0.0]]), "s"),
        (lambda: lambert_unproject([0.9], [0.9]), "unit disk"),
        (lambda: lambert_unproject([0.1, 0.2], [0.1]), "same shape"),
    ],
)
def test_bad_input_raises_value_error_naming_the_argument(call, match):
    with pytest.raises(ValueError, match=match):
        call()


# ------------------------------------------------------------------ longitude and latitude


@given(unit_vectors())
def test_direction_angles_and_sphere_directions_are_inverse(a):
    lon, lat = direction_angles(a)
    assert -180.0 <= lon <= 180.0 and -90.0 <= lat <= 90.0
    np.testing.assert_allclose(sphere_directions(lon, lat), a, atol=1e-12)


def test_direction_angles_rejects_zero_direction():
    with pytest.raises(ValueError, match="nonzero"):
        direction_angles([0.0, 0.0, 0.0])
