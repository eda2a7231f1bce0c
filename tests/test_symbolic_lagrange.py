"""Tests of ftjam.symbolic._lagrange: eqs. (10)-(11) and Ref. [4]'s Lagrange baseline."""

from __future__ import annotations

import multiprocessing

import numpy as np
import pytest
import sympy as sp

import ftjam
from ftjam import symbolic as S
from ftjam.symbolic import _lagrange as S_lagrange

# -- eqs. (10)-(11) ------------------------------------------------------------------------


def test_single_case_lagrange_gives_the_normalized_row():
    r = S.lagrange_single_case()
    assert r.proved
    lams = sorted(sp.simplify(sol[r.lam] ** 2) for sol in r.solutions)
    norm2 = sum(x**2 for x in r.B)
    assert len(lams) == 2 and all(sp.simplify(v - norm2) == 0 for v in lams)  # lambda = +-|B|


# -- Ref. [4]: the Lagrange baseline -------------------------------------------------------


def test_objective_is_homogeneous_of_degree_2k():
    B = [[0.1, -0.2, 0.3], [0.4, 0.0, -0.1], [0.2, 0.2, 0.2]]
    F, a = S.lagrange_objective(B, [0.5, 0.25, 1.0])
    poly = sp.Poly(F, *a)
    assert poly.is_homogeneous and poly.total_degree() == 6


def test_lagrange_conditions_fix_lambda_to_k_f():
    B, d = [[0, 2, 0], [1, 1, 0]], [1.0, 0.5]
    F, a = S.lagrange_objective(B, d)
    eqs, unknowns = S.lagrange_conditions(F, a)
    sols = S.solve_lagrange_conditions(eqs, unknowns)
    assert sols
    for sol in sols:
        values = dict(zip(unknowns, sol, strict=True))
        assert sp.simplify(values[unknowns[3]] - 2 * F.subs(values)) == 0  # lambda = K F


def test_rational_cases_round():
    B_q, d_q = S.rational_cases([[0.1234567, 0, 1]], [0.5], digits=3)
    assert B_q == [[sp.Rational(123, 1000), 0, 1]] and d_q == [sp.Rational(1, 2)]


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: S.rational_cases([[0, 1, 0]], [1.0], digits=0), "digits must be an integer"),
        (lambda: S.rational_cases([[0, 1, 0]], [1e-9], digits=3), "d rounds to zero"),
        (lambda: S.rational_cases([[0, 1]], [1.0]), "B must have shape"),
        (lambda: S.lagrange_conditions(1.0, S.vector_symbols("a")), "F must be a SymPy"),
        (lambda: S.lagrange_backup_axis([[0, 1, 0]], [1.0], timeout=0), "timeout must be"),
        (lambda: S.lagrange_backup_axis([[0, 0, 0]], [1.0]), "B\\[0\\] is zero"),
        (lambda: S.lagrange_backup_axis([[0, 1, 0]], [-1.0]), "d\\[0\\]"),
    ],
)
def test_lagrange_error_paths(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_lagrange_matches_the_algebraic_method_at_one_pose():
    # two cases: both methods give the bisector of the two optimal axes in their plane
    from ftjam.verify import baseline_cases, baseline_poses

    B, d = baseline_cases(baseline_poses(1))
    res = S.lagrange_backup_axis(B, d, timeout=120)
    axis, status, seconds = res
    assert status == "ok" and seconds >= 0 and res.n_real >= 2
    s_opt = ftjam.combine(B, d).s_opt
    assert min(np.abs(axis - s_opt).max(), np.abs(axis + s_opt).max()) <= 1e-5
    assert res.log_w >= ftjam.combine(B, d).log_w_opt - 1e-5


def test_lagrange_reports_a_timeout():
    from ftjam.verify import baseline_cases, baseline_poses

    B, d = baseline_cases(baseline_poses(3))
    res = S.lagrange_backup_axis(B, d, timeout=0.5)
    assert res.status == "timeout" and res.axis is None and res.seconds == 0.5


@pytest.mark.skipif(
    "fork" not in multiprocessing.get_all_start_methods(),
    reason="the patch reaches the worker only by fork",
)
def test_lagrange_reports_a_failed_solve(monkeypatch):
    def give_up(equations, unknowns):
        raise NotImplementedError("only zero-dimensional systems supported")

    # the worker is spawned (a fresh interpreter, which would not see the patch): forked here
    monkeypatch.setattr(S_lagrange, "_WORKER_CONTEXT", multiprocessing.get_context("fork"))
    monkeypatch.setattr(S_lagrange, "solve_lagrange_conditions", give_up)
    res = S.lagrange_backup_axis([[0, 1, 0]], [1.0], timeout=60)
    assert res.status == "failed" and res.axis is None
    assert "zero-dimensional" in res.message
