"""Tests of ftjam.symbolic._jams: two jams at once, on a general branch, on the stacked rows of
eq. (6) (one branch and two branches) and in exact rational arithmetic against the library."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

import ftjam.failure as F
from ftjam import symbolic as S


@pytest.mark.parametrize("jammed", [(0, 1), (0, 3), (2, 1)])
def test_two_jam_identity_on_a_general_4x4_branch(jammed):
    proof = S.two_jam_branch_identity(jammed, n=4)
    assert proof.proved
    free = [k for k in range(4) if k not in jammed]
    assert (proof.N.T * proof.J[:, free]).applyfunc(sp.expand).is_zero_matrix


def test_two_jam_branch_basis_numerically_gives_jams_ratio(rng):
    proof = S.two_jam_branch_identity((1, 3), n=4)
    J, C = rng.normal(size=(4, 4)), rng.normal(size=(4, 2))
    values = dict(zip(proof.J, J.ravel(), strict=True)) | dict(
        zip(proof.C_r, C.ravel(), strict=True)
    )
    N = np.array(proof.N.subs(values), dtype=float)
    ratio = abs(np.linalg.det(N.T @ C) / np.linalg.det(N.T @ J[:, [1, 3]]))
    # the library's ratio for a 4 x 4 "branch" is the same algebra; compare with the literal
    # determinants, which the proof equates with it
    Jr = J.copy()
    Jr[:, [1, 3]] = C
    assert ratio == pytest.approx(abs(np.linalg.det(Jr) / np.linalg.det(J)), rel=1e-10)


def test_a_broken_identity_is_not_proved():
    proof = S.two_jam_branch_identity((0, 1), n=3)
    broken = type(proof)(
        proof.J, proof.C_r, proof.jammed, proof.N, proof.reciprocity, proof.identity + 1, proof.gram
    )
    assert not broken.proved


@pytest.mark.parametrize(
    ("active", "jams", "factors"),
    [
        (((0, 2), (0, 2), (0, 2)), ((0, 0), (0, 2)), 1),  # one branch: one 2 x 2 factor
        (((0, 2), (0, 2), (0, 2)), ((0, 0), (2, 2)), 2),  # two branches: the product
        (((1,), (0, 3, 5), (2, 4)), ((1, 5), (1, 0)), 1),
        (((0, 1, 2, 3, 4, 5),), ((0, 1), (0, 4)), 1),
    ],
)
def test_two_jam_stack_identity(active, jams, factors):
    proof = S.two_jam_stack_identity(active, jams)
    assert proof.proved
    assert len(proof.factors) == factors
    for b, f in proof.factors.items():
        rows = [j for i, j in proof.jams if i == b]
        assert sp.expand(f - proof.X[b][rows, :].det()) == 0


def test_exact_two_jam_instances_match_the_library():
    for seed, same in ((0, True), (1, False), (2, True)):
        inst = S.exact_two_jam_instance(seed, same_branch=same)
        assert inst.ratio_det == inst.ratio_identity
        assert (inst.jams[0][0] == inst.jams[1][0]) is same
        Js, active, jams, cols = inst.as_float_arrays()
        exact = float(inst.ratio_det)
        assert F.jams_ratio_det(Js, active, jams, cols) == pytest.approx(exact, rel=1e-9)
        assert F.jams_ratio_branches(Js, jams, cols) == pytest.approx(exact, rel=1e-9)


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: S.two_jam_branch_identity((0, 1), n=2), "n must be an integer >= 3"),
        (lambda: S.two_jam_branch_identity((0, 1, 2), n=4), "jammed must name two joints"),
        (lambda: S.two_jam_branch_identity((1, 1), n=4), "jammed must not repeat"),
        (lambda: S.two_jam_stack_identity(((0, 2),) * 3, ((0, 1),)), "must be active"),
        (lambda: S.two_jam_stack_identity(((0, 2),) * 3, ((0, 0), (0, 0))), "distinct"),
        (lambda: S.two_jam_stack_identity(((0, 2),) * 2, ((0, 0),)), "six actuated joints"),
        (lambda: S.exact_two_jam_instance(0, same_branch=1), "same_branch must be True"),
        (lambda: S.exact_two_jam_instance(0, size=0), "size must be a positive integer"),
    ],
)
def test_two_jam_errors(call, match):
    with pytest.raises(ValueError, match=match):
        call()
