"""Tests of ftjam.verify._jams: the two-jam checks pass, and the numeric one fails when the
library's ratio is broken."""

from __future__ import annotations

from unittest import mock

import ftjam.verify._jams as VJ
from ftjam import verify as V


def test_two_jam_checks_pass_and_are_in_the_suite():
    for check in (V.check_two_jams, V.check_two_jams_numeric):
        r = check()
        assert r.passed and r.max_abs_error <= r.tolerance, r
        assert check in V.CHECKS
    assert V.check_two_jams().tolerance == 0.0  # symbolic: exactly zero residuals


def test_the_numeric_check_fails_on_a_wrong_ratio():
    def product_of_singles(Js, jams, cols, active=None):  # the wrong rule for one branch
        from ftjam.failure import fault_tolerance_ratio

        out = 1.0
        for (i, j), c in zip(jams, cols, strict=True):
            out *= fault_tolerance_ratio(Js[i], j, c)
        return out

    with mock.patch.object(VJ, "jams_ratio_branches", product_of_singles):
        r = V.check_two_jams_numeric(n=6)
    assert not r.passed
