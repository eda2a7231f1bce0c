"""Tests of ftjam.symbolic._screws: eqs. (5), (8) derived, wrong inputs detected."""

from __future__ import annotations

import pytest
import sympy as sp

from ftjam import symbolic as S


def test_moment_matrix_is_derived_and_matches_the_paper():
    d = S.derive_moment_matrix()
    assert d.proved
    assert d.C_derived == d.C_paper
    assert d.column.free_symbols and all(s.is_real for s in d.column.free_symbols)


def test_column_derivation_detects_a_wrong_c():
    d = S.derive_moment_matrix()
    wrong = d.C_paper.copy()
    wrong[3, 1] = -wrong[3, 1]
    assert not (wrong * d.a - d.column).applyfunc(sp.expand).is_zero_matrix


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: S.vector_symbols(""), "name must be a non-empty string"),
        (lambda: S.vector_symbols("a", n=0), "n must be a positive integer"),
        (lambda: S.revolute_column_expr([1, 0], [0, 0, 1]), "a must be a 3-vector"),
        (lambda: S.moment_matrix_expr([1, 2, 3, 4]), "p must be a 3-vector"),
        (lambda: S.derive_moment_matrix(a=[1, 0, 0]), "a must hold three symbols"),
    ],
)
def test_column_error_paths(call, message):
    with pytest.raises(ValueError, match=message):
        call()
