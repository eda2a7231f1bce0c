"""Tests of ftjam.symbolic._chain: the branch chain, differentiated, matches model and screws."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

import ftjam
from ftjam import symbolic as S
from ftjam.model import EXAMPLE_POSE, Geometry, example_manipulator
from ftjam.symbolic import _chain as S_chain


def test_branch_jacobian_proof_holds():
    proof = S.prove_branch_jacobian()
    assert proof.proved
    assert proof.angular.shape == (3, 6) and proof.linear.shape == (3, 6)


@pytest.fixture(scope="module")
def branch_functions():
    ch = S.branch_chain_expr()
    s = ch.symbols
    args = [*s.q, *s.lengths, s.psi]
    J_diff = sp.lambdify(args, S.branch_jacobian_by_differentiation(ch), "numpy", cse=True)
    J_screw = sp.lambdify(args, S.branch_jacobian_from_screws(ch), "numpy", cse=True)
    return s, J_diff, J_screw


def _geometry(s, geometry, branch):
    v = S.geometry_values(geometry, branch, s)
    return [v[x] for x in s.lengths] + [v[s.psi]]


@pytest.mark.parametrize("branch", [0, 1, 2])
def test_differentiated_jacobian_matches_the_model(branch_functions, branch):
    s, J_diff, _ = branch_functions
    m = example_manipulator()
    q = m.inverse_kinematics(EXAMPLE_POSE)[branch]
    J = np.array(J_diff(*q, *_geometry(s, m.geometry, branch)), dtype=float)
    assert np.abs(J - m.branch_jacobians(EXAMPLE_POSE)[branch]).max() <= ftjam.TOL


def test_differentiated_jacobian_holds_for_another_geometry(branch_functions, rng):
    # the symbolic chain keeps every dimension symbolic: any geometry, any q
    s, J_diff, J_screw = branch_functions
    g = Geometry(b=0.5, e=0.1, L0=0.2, L1=0.3, forearm=0.35, centre_offset=-0.02)
    for q in rng.uniform(-np.pi, np.pi, size=(5, 6)):
        args = (*q, *_geometry(s, g, 1))
        assert np.abs(np.array(J_diff(*args)) - np.array(J_screw(*args))).max() <= ftjam.TOL


def test_screw_jacobian_detects_a_wrong_joint_point(branch_functions, rng):
    # a negative control: the comparison can fail
    s, J_diff, J_screw = branch_functions
    q = rng.uniform(-np.pi, np.pi, size=6)
    args = (*q, *_geometry(s, Geometry(), 0))
    J = np.array(J_screw(*args), dtype=float)
    J_wrong = J.copy()
    J_wrong[:, [0, 1]] = J_wrong[:, [1, 0]]  # joints 1 and 2 swapped
    assert np.abs(np.array(J_diff(*args)) - J_wrong).max() > 1e-3


def test_chain_centre_at_zero_angles():
    ch = S.branch_chain_expr()
    s = ch.symbols
    zero = {x: 0 for x in (*s.q, s.psi)}
    assert sp.simplify(ch.centre.subs(zero) - sp.Matrix([-s.b, 0, s.L0 + s.L1 + s.forearm])) == (
        sp.zeros(3, 1)
    )


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: S.branch_chain_expr(symbols="q"), "symbols must be a BranchSymbols"),
        (lambda: S.branch_jacobian_by_differentiation(chain=1), "chain must be a BranchChainExpr"),
        (lambda: S.branch_jacobian_from_screws(chain=1), "chain must be a BranchChainExpr"),
        (lambda: S.geometry_values(geometry={"b": 1}), "geometry must be a Geometry"),
        (lambda: S.geometry_values(branch=3), "branch = 3 is out of range"),
    ],
)
def test_branch_error_paths(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_branch_jacobian_proof_detects_a_wrong_chain(monkeypatch):
    # negative control: with joint 2's point moved to joint 1's, the proof must fail
    original = S_chain._chain_lists

    def wrong(*args):
        ch = original(*args)
        ch["points"][1] = ch["points"][0]
        return ch

    monkeypatch.setattr(S_chain, "_chain_lists", wrong)
    proof = S.prove_branch_jacobian()
    assert not proof.proved
    assert proof.angular.is_zero_matrix and not proof.linear[:, 1].is_zero_matrix
