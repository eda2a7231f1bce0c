"""Tests of ftjam.verify._results: a numeric or symbolic check fails when it should."""

from __future__ import annotations

from ftjam.verify import _results as VR


def test_numeric_check_fails_above_its_tolerance():
    r = VR._numeric("x", "5", [0.0, 2e-9], 1e-9, "")
    assert not r.passed and r.max_abs_error == 2e-9
    assert not VR._numeric("x", "5", [], 1e-9, "").passed


def test_symbolic_check_fails_on_a_nonzero_residual():
    import sympy as sp

    x = sp.Symbol("x", real=True)
    r = VR._symbolic("x", "5", [sp.Matrix([(x + 1) ** 2 - x**2 - 1 - 1e-3 * x])], [x], "")
    assert not r.passed and r.max_abs_error > 0
    assert VR._symbolic("x", "5", [sp.Matrix([(x + 1) ** 2 - x**2 - 2 * x - 1])], [x], "").passed
    assert not VR._symbolic("x", "5", [sp.zeros(1, 1)], [x], "", proved=False).passed
