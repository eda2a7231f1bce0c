"""The check_* validators of ftjam.checks._validators."""

import numpy as np
import pytest

from ftjam.checks import (
    check_array,
    check_axis,
    check_index,
    check_indices,
    check_rotation,
)


@pytest.mark.parametrize(
    "value, match",
    [
        ([1.0, np.nan, 0.0], "finite"),
        ([1.0, np.inf, 0.0], "finite"),
        ([1.0, 2.0], r"shape \(3,\)"),
        ("abc", "numeric"),
    ],
)
def test_check_array_rejects(value, match):
    with pytest.raises(ValueError, match=match):
        check_array(value, "x", shape=(3,))


def test_check_array_names_the_argument():
    with pytest.raises(ValueError, match="^p_r must"):
        check_array([[1.0]], "p_r", shape=(3,))


def test_check_axis_normalizes_and_rejects_zero():
    np.testing.assert_allclose(check_axis([3.0, 0.0, 4.0]), [0.6, 0.0, 0.8])
    with pytest.raises(ValueError, match="nonzero axis"):
        check_axis([0.0, 1e-15, 0.0], "a")


def test_check_rotation():
    np.testing.assert_array_equal(check_rotation(None), np.eye(3))
    with pytest.raises(ValueError, match="rotation"):
        check_rotation(np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(ValueError, match="rotation"):
        check_rotation(2 * np.eye(3))


@pytest.mark.parametrize("j", [-1, 6, 1.5, True, "0"])
def test_check_index_rejects(j):
    with pytest.raises(ValueError, match="j"):
        check_index(j, 6, "j")


def test_check_indices():
    assert check_indices(np.array([0, 2]), 6) == (0, 2)
    with pytest.raises(ValueError, match="repeat"):
        check_indices([1, 1], 6)
    with pytest.raises(ValueError, match="at least one"):
        check_indices([], 6)


def test_dimension_errors_read_as_sentences():
    with pytest.raises(ValueError, match=r"^S must have 2 dimensions, got shape \(3,\)$"):
        check_array([1.0, 2.0, 3.0], "S", ndim=2)
    with pytest.raises(ValueError, match=r"^p must have shape \(3,\), got \(2, 3\)$"):
        check_array(np.zeros((2, 3)), "p", shape=(3,))


def test_index_errors_say_what_is_indexed():
    with pytest.raises(
        ValueError, match=r"branch = 7 is out of range for 3 branches \(valid: 0..2\)"
    ):
        check_index(7, 3, "branch", of="branches")
    with pytest.raises(ValueError, match="for 6 joints"):
        check_index(6, 6, "j")
