"""Tests of ftjam.verify._lagrange: the Lagrange checks catch a wrong maximizer."""

from __future__ import annotations

from ftjam.verify import _lagrange as VL


def test_the_lagrange_numeric_check_catches_a_wrong_maximizer(monkeypatch):
    """The minimizer -B/|B| satisfies the Lagrange conditions too; the brute force rejects it,
    even when the library's eq. (11) is wrong the same way."""
    import dataclasses

    right = VL.sym.lagrange_single_case()
    wrong = dataclasses.replace(right, maximizer=-right.maximizer, maximum=-right.maximum)
    monkeypatch.setattr(VL.sym, "lagrange_single_case", lambda: wrong)
    library = VL.optimal_backup_axis
    monkeypatch.setattr(VL, "optimal_backup_axis", lambda N, p: -library(N, p))
    r = VL.check_lagrange_single_numeric(n=5, grid=2000)
    assert not r.passed and r.max_abs_error > 0.1
