"""Checks of eqs. (5), (8) and (1), (5): the screw column, ``C`` and the branch Jacobian.

The symbolic column and ``C`` against :mod:`ftjam.screws`; the proof that differentiating the
branch chain gives the screw columns; the symbolic chain and its Jacobian against
:mod:`ftjam.model`; the PoE chain of every catalogue description against its model.
"""

from __future__ import annotations

import functools

import numpy as np
import sympy as sp

from .. import symbolic as sym
from ..checks import TOL
from ..model import Geometry, example_manipulator
from ..screws import moment_matrix, revolute_column
from ._cases import _sample_poses
from ._results import SEED, _numeric, _symbolic

# the checks are listed in ftjam.verify._suite.CHECKS and reached from there (none in the API)
__all__ = []


def _unit_vectors(rng, n):
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


# ------------------------------------------------------------------------------------------
# Eqs. (5), (8)
# ------------------------------------------------------------------------------------------


def check_column_identity():
    """Symbolic: ``C`` is the Jacobian of ``[a; a x p]``, equals eq. (8), and ``C a`` the column."""
    d = sym.derive_moment_matrix()
    return _symbolic(
        "C a = [a; a x p] (symbolic)",
        "5, 8",
        [d.residual, d.C_derived - d.C_paper],
        [*d.a, *d.p],
        "C a - [a; a x p] and dc/da - C(paper) expand to zero",
        d.proved,
    )


def check_column_numeric(n=200):
    """Numeric: the lambdified column and ``C`` against ``revolute_column`` / ``moment_matrix``."""
    d = sym.derive_moment_matrix()
    col = sp.lambdify([*d.a, *d.p], d.column, modules="numpy")
    C = sp.lambdify([*d.p], d.C_derived, modules="numpy")
    rng = np.random.default_rng(SEED)
    errors = []
    for a, p in zip(_unit_vectors(rng, n), rng.uniform(-1, 1, size=(n, 3)), strict=True):
        errors.append(np.abs(np.ravel(col(*a, *p)) - revolute_column(a, p)).max())
        errors.append(np.abs(np.array(C(*p), dtype=float) - moment_matrix(p)).max())
    return _numeric(
        "column and C vs revolute_column, moment_matrix",
        "5, 8",
        errors,
        TOL,
        f"{n} seeded random unit axes a and points p in [-1, 1]^3",
    )


# ------------------------------------------------------------------------------------------
# Eqs. (1), (5): the branch Jacobian by differentiation
# ------------------------------------------------------------------------------------------


def check_branch_jacobian_symbolic():
    """Symbolic: differentiating the chain gives the screw columns (all dimensions symbolic)."""
    proof = sym.prove_branch_jacobian()
    return _symbolic(
        "branch Jacobian by differentiation (symbolic)",
        "1, 5",
        [proof.angular, proof.linear, proof.unit_axes],
        [],
        "vee(dR/dq_k R^T) - a_k, dP/dq_k - a_k x (P - A_k), |a_k|^2 - 1 reduce to zero "
        "modulo cos^2 + sin^2 = 1, for all six joints",
        proof.proved,
    )


@functools.lru_cache(maxsize=1)
def _branch_functions():
    # derived and lambdified once per process: two checks evaluate the same functions
    ch = sym.branch_chain_expr()
    s = ch.symbols
    args = [*s.q, *s.lengths, s.psi]
    funcs = {
        "J_diff": sym.branch_jacobian_by_differentiation(ch),
        "J_screw": sym.branch_jacobian_from_screws(ch),
        "centre": ch.centre,
        "P": ch.P,
        "R": ch.R,
        "axes": ch.axes,
        "points": ch.points,
    }
    return s, {k: sp.lambdify(args, v, modules="numpy", cse=True) for k, v in funcs.items()}


def _geometry_args(s, geometry, branch):
    v = sym.geometry_values(geometry, branch, s)
    return [v[x] for x in s.lengths] + [v[s.psi]]


def check_forward_kinematics(n=20, geometry=None):
    """Numeric: the symbolic chain against ``model.branch_forward_kinematics`` at random ``q``."""
    model = example_manipulator() if geometry is None else _model(geometry)
    s, f = _branch_functions()
    rng = np.random.default_rng(SEED)
    errors = []
    for i in range(model.n_branches):
        g = _geometry_args(s, model.geometry, i)
        for q in rng.uniform(-np.pi, np.pi, size=(n, 6)):
            ch = model.branch_forward_kinematics(i, q)
            for key, ref in (("centre", ch.centre), ("P", ch.P), ("R", ch.R)):
                errors.append(
                    np.abs(np.array(f[key](*q, *g), dtype=float).reshape(ref.shape) - ref).max()
                )
            for key, ref in (("axes", ch.axes), ("points", ch.points)):
                errors.append(np.abs(np.array(f[key](*q, *g), dtype=float) - ref).max())
    return _numeric(
        "branch forward kinematics vs model",
        "1",
        errors,
        TOL,
        f"S, P, R, joint axes and points; 3 branches x {n} seeded random q in [-pi, pi]^6",
    )


def _model(geometry):
    if not isinstance(geometry, Geometry):
        raise ValueError(f"geometry must be a Geometry, got {type(geometry).__name__}")
    return example_manipulator(geometry)


def check_branch_jacobian_numeric(n=20, geometry=None):
    """Numeric: the differentiated Jacobian against ``model.branch_jacobians`` at random poses."""
    model = example_manipulator() if geometry is None else _model(geometry)
    s, f = _branch_functions()
    poses = _sample_poses(model, n, SEED)
    errors = []
    for pose in poses:
        q = model.inverse_kinematics(pose)
        Js = model.branch_jacobians(pose)
        for i in range(model.n_branches):
            g = _geometry_args(s, model.geometry, i)
            J_diff = np.array(f["J_diff"](*q[i], *g), dtype=float)
            J_screw = np.array(f["J_screw"](*q[i], *g), dtype=float)
            errors.append(np.abs(J_diff - Js[i]).max())
            errors.append(np.abs(J_screw - Js[i]).max())
    return _numeric(
        "branch Jacobian by differentiation vs model",
        "1, 5",
        errors,
        TOL,
        f"d(R, P)/dq and the screw columns vs branch_jacobians; {n} seeded reachable poses "
        "within 10 deg and 0.03 m of the example pose, 3 branches",
    )


def check_poe_jacobian_numeric(n=2):
    """Numeric: the PoE chain of every catalogue entry, differentiated in SymPy, vs the model.

    For branch 0 of every manipulator of :func:`ftjam.builtin_manipulators`, the symbolic
    chain of :func:`ftjam.symbolic.poe_chain_expr` (read from the description) is
    differentiated with respect to its joint values and compared with ``model.branch_jacobians``
    at ``n`` seeded poses of the documented workspace (column ``k`` with the other joints'
    values substituted first, so that the products stay small).
    """
    from ..catalogue import builtin_manipulator, builtin_manipulators

    errors, count = [], 0
    for name in builtin_manipulators():
        model = builtin_manipulator(name)
        poses = model.sample_poses(n, seed=SEED)
        q = model.inverse_kinematics(poses)
        for i in (0,):
            J = model.branch_jacobians(poses)[:, i]
            for m in range(n):
                theta = q[m, i] - model.description.branches[i].home_joint_values
                cols = []
                for k in range(6):  # d/dtheta_k with the other joints at their values
                    others = {j: theta[j] for j in range(6) if j != k}
                    ch = sym.poe_chain_expr(model, i, values=others)
                    col = sym.poe_branch_jacobian_by_differentiation(ch, [k])
                    cols.append([float(x) for x in col.subs(ch.theta[k], float(theta[k]))])
                errors.append(np.abs(np.array(cols).T - J[m]).max())
                count += 1
    return _numeric(
        "PoE chain of every description, differentiated",
        "1, 5",
        errors,
        TOL,
        f"d(R, P)/dtheta of the description's chain vs branch_jacobians; {count} branch "
        "poses of the catalogue's workspaces",
    )
