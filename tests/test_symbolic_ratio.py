"""Tests of ftjam.symbolic._ratio: eq. (12) by Cramer's rule, on the stack, and exactly."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

import ftjam
from ftjam import symbolic as S


@pytest.mark.parametrize("j", [0, 1, 2, 3])
def test_cramer_identity_on_a_general_4x4_branch(j):
    proof = S.cramer_branch_identity(j=j, n=4)
    assert proof.proved
    # N spans the null space of the healthy columns' transpose
    healthy = [k for k in range(4) if k != j]
    assert (proof.N.T * proof.J[:, healthy]).applyfunc(sp.expand).is_zero_matrix


def test_cramer_identity_numerically_equals_the_wrench_ratio(rng):
    proof = S.cramer_branch_identity(j=2, n=6)
    J = ftjam.branch_jacobian(rng.normal(size=(6, 3)), rng.uniform(-1, 1, (6, 3)), np.zeros(3))
    c_r = rng.normal(size=6)
    values = dict(zip(proof.J, J.ravel(), strict=True)) | dict(zip(proof.c_r, c_r, strict=True))
    N = np.array(proof.N.subs(values), dtype=float).ravel()
    ratio = abs(N @ c_r) / abs(N @ J[:, 2])
    assert abs(ratio - ftjam.fault_tolerance_ratio(J, 2, c_r)) <= 1e3 * ftjam.TOL * max(1, ratio)


@pytest.mark.parametrize(
    ("active", "i", "j"),
    [
        (((0, 2), (0, 2), (0, 2)), 1, 2),
        (((0, 1, 2, 3, 4, 5),), 0, 5),
        (((3,), (1, 2, 4, 5, 0)), 0, 3),
    ],
)
def test_stacked_rows_identity(active, i, j):
    assert S.stacked_rows_identity(active, i, j).proved


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"n": 1}, "n must be an integer >= 2"),
        ({"j": 6}, "j = 6 is out of range"),
    ],
)
def test_cramer_error_paths(kwargs, message):
    with pytest.raises(ValueError, match=message):
        S.cramer_branch_identity(**kwargs)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ((((0, 2), (0, 2), (0, 2)), 0, 1), "j = 1 must be an active joint of branch i = 0"),
        ((((0, 2), (0, 2)), 0, 0), "six actuated joints"),
        ((((0, 2), (0, 2), (0, 2)), 3, 0), "i = 3 is out of range"),
        (((), 0, 0), "at least one branch"),
        ((((0, 0, 1), (0, 2), (0,)), 0, 0), "must not repeat"),
    ],
)
def test_stacked_rows_error_paths(args, message):
    with pytest.raises(ValueError, match=message):
        S.stacked_rows_identity(*args)


@pytest.mark.parametrize("n_branches", [1, 2, 3, 6])
def test_exact_instances_agree_with_the_library(n_branches):
    for seed in range(3):
        inst = S.exact_ratio_instance(seed, n_branches=n_branches)
        assert inst.ratio_det == inst.ratio_identity
        Js, active, i, j, c_r = inst.as_float_arrays()
        exact = abs(float(inst.ratio_det))
        cond = max(np.linalg.cond(J) for J in Js)
        got = ftjam.fault_tolerance_ratio_det(Js, active, i, j, c_r)
        # float determinants lose about cond * eps; allow 1e3 * TOL relative for cond < 1e4
        if cond < 1e4:
            assert abs(got - exact) <= 1e3 * ftjam.TOL * max(1.0, exact)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"n_branches": 0}, "n_branches must be an integer 1..6"),
        ({"n_branches": 7}, "n_branches must be an integer 1..6"),
        ({"size": 0}, "size must be a positive integer"),
        ({"den": 1.5}, "den must be a positive integer"),
    ],
)
def test_exact_instance_error_paths(kwargs, message):
    with pytest.raises(ValueError, match=message):
        S.exact_ratio_instance(0, **kwargs)
