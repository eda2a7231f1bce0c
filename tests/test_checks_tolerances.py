"""The tolerances of ftjam.checks._tolerances."""

from ftjam.checks import TOL


def test_tol_is_one_small_positive_number():
    assert 0 < TOL < 1e-6
