r"""``python -m ftjam verify-derivations``: every SymPy derivation checked against the numeric code.

Each check returns a :class:`CheckResult` (name, equation, largest absolute error, tolerance,
passed). Two kinds of check:

* **symbolic** checks prove an identity: the residual is simplified or reduced to a normal form
  and must be exactly zero; their error is 0 when proved, otherwise the largest value of the
  residual at a seeded random point.
* **numeric** checks substitute or ``lambdify`` a symbolic result and compare it with the
  numeric library (:mod:`ftjam.screws`, :mod:`ftjam.failure`, :mod:`ftjam.model`) at seeded
  random inputs. The tolerance is :data:`ftjam.checks.TOL` (absolute, for quantities of order 1
  computed in double precision, where rounding leaves about ``1e-15``), except where a check
  states another and why.

``--baseline`` runs Ref. [4]'s Lagrange approach (:func:`ftjam.symbolic.lagrange_backup_axis`)
on the failure cases of ``1, 2, ..., N`` poses of the example manipulator next to the paper's
algebraic method (:func:`ftjam.combine`) and prints the table of times and results.
"""

from __future__ import annotations

import functools
import json
import math
import time
from dataclasses import dataclass

import numpy as np
import sympy as sp

from . import symbolic as sym
from .checks import TOL, canonical_sign, check_index
from .combination import combine
from .failure import (
    backup_row,
    constraint_wrench,
    failure_case,
    fault_tolerance_ratio,
    fault_tolerance_ratio_det,
    optimal_backup_axis,
)
from .jacobians import branch_jacobian
from .model import EXAMPLE_POSE, LOCATION_A, Geometry, example_manipulator
from .planar import force_line_distance
from .screws import moment_matrix, planar_revolute_column, revolute_column

__all__ = [
    "CheckResult",
    "CHECKS",
    "run_checks",
    "format_table",
    "baseline_poses",
    "baseline_cases",
    "BaselineRow",
    "run_baseline",
    "format_baseline",
    "read_baseline",
]

#: Seed of every random input of the checks.
SEED = 20240


@dataclass(frozen=True)
class CheckResult:
    """The outcome of one check.

    Attributes
    ----------
    name : str
    equation : str
        The paper's equation number(s), e.g. ``"5, 8"``.
    max_abs_error : float
        Largest absolute error (0 for a proved symbolic identity).
    tolerance : float
        The stated tolerance (0 for symbolic checks: the residual must vanish exactly).
    passed : bool
    detail : str
        What was compared, and on how many inputs.
    """

    name: str
    equation: str
    max_abs_error: float
    tolerance: float
    passed: bool
    detail: str = ""

    def to_json(self):
        """The object printed by ``--json``: keys ``name, equation, max_abs_error, passed``."""
        return {
            "name": self.name,
            "equation": self.equation,
            "max_abs_error": float(self.max_abs_error)
            if math.isfinite(self.max_abs_error)
            else None,
            "passed": bool(self.passed),
        }


def _numeric(name, equation, errors, tol, detail):
    err = float(np.max(errors)) if np.size(errors) else math.inf
    return CheckResult(name, equation, err, tol, bool(np.isfinite(err) and err <= tol), detail)


def _residual_size(residual, symbols, rng):
    """Zero for an exactly zero residual; else its largest value at a random point."""
    M = sp.Matrix(residual) if not isinstance(residual, sp.Expr) else sp.Matrix([residual])
    M = M.applyfunc(sp.expand)
    if M.is_zero_matrix:
        return 0.0
    values = {s: float(rng.uniform(-1, 1)) for s in symbols}
    return float(max(abs(complex(sp.N(x.subs(values)))) for x in M))


def _symbolic(name, equation, residuals, symbols, detail, proved=None):
    rng = np.random.default_rng(SEED)
    err = max((_residual_size(r, symbols, rng) for r in residuals), default=0.0)
    ok = err == 0.0 and (proved is None or bool(proved))
    return CheckResult(name, equation, err, 0.0, ok, detail)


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


def _sample_poses(model, n, rng, spread_deg=10.0, spread_m=0.03):
    """``n`` reachable poses near the example pose (seeded), in batches, with a cap.

    Raises
    ------
    ValueError
        If fewer than one drawn pose in :data:`MAX_DRAWS_PER_POSE` is reachable (a geometry
        whose workspace misses the example pose), instead of drawing for ever.
    """
    spread = np.array([spread_deg] * 3 + [spread_m] * 3)
    kept, drawn = [], 0
    while sum(len(k) for k in kept) < n:
        if drawn >= MAX_DRAWS_PER_POSE * n:
            raise ValueError(
                f"only {sum(len(k) for k in kept)} of {drawn} poses drawn near the example pose "
                f"are reachable by {model.name}; the checks need {n}"
            )
        batch = np.array(EXAMPLE_POSE) + rng.uniform(-spread, spread, size=(2 * n, 6))
        drawn += batch.shape[0]
        kept.append(batch[model.reachable(batch)])
    return np.concatenate(kept)[:n]


#: Poses drawn per pose wanted before :func:`_sample_poses` gives up.
MAX_DRAWS_PER_POSE = 100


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
    rng = np.random.default_rng(SEED)
    poses = _sample_poses(model, n, rng)
    errors = []
    for pose in poses:
        q = model.joint_angles(pose)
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
    from .catalogue import builtin_manipulator, builtin_manipulators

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


# ------------------------------------------------------------------------------------------
# Eq. (12)
# ------------------------------------------------------------------------------------------


def check_cramer(j=0, n=6):
    """Symbolic: Cramer's rule on a general ``n x n`` branch (cofactors are the wrench)."""
    proof = sym.cramer_branch_identity(j=j, n=n)
    return _symbolic(
        "Cramer's rule on a general branch (symbolic)",
        "7, 12",
        [proof.reciprocity, proof.jammed, proof.restored],
        [*proof.J, *proof.c_r],
        f"generic {n}x{n} branch, jammed column j = {j}: N^T c_k = 0 (k != j), "
        "N^T c_j = det J, det J' = N^T c_r",
        proof.proved,
    )


def check_stacked_rows():
    """Symbolic: the row operation on the stack of eq. (6), for the example and other layouts."""
    layouts = [
        (((0, 2), (0, 2), (0, 2)), 0, 0),
        (((0, 2), (0, 2), (0, 2)), 0, 2),
        (((0, 2), (0, 2), (0, 2)), 2, 2),
        (((1,), (0, 3, 5), (2, 4)), 1, 3),
    ]
    residuals, ok, syms = [], True, []
    for active, i, j in layouts:
        p = sym.stacked_rows_identity(active, i, j)
        residuals += [p.inverse_residual, p.stack_residual, sp.Matrix([p.det_E - 1 / p.x[j]])]
        syms += list(p.x) + list(p.stack_old.free_symbols)
        ok = ok and p.proved
    return _symbolic(
        "row operation on the stacked rows (symbolic)",
        "6, 12",
        residuals,
        sorted(set(syms), key=str),
        f"{len(layouts)} layouts: J' = J M, M M^-1 = I, stack' = E stack, det E = 1/x_j",
        ok,
    )


def check_exact_instances(n=20):
    """Exact: ``det J_a'/det J_a = N^T c_r / N^T c_j`` on random rational three-branch ``J_a``."""
    errors, equal = [], []
    for seed in range(SEED, SEED + n):
        inst = sym.exact_ratio_instance(seed)
        errors.append(abs(float(inst.ratio_det - inst.ratio_identity)))
        equal.append(inst.ratio_det == inst.ratio_identity)
    return CheckResult(
        "eq. (12) identity, exact, random rational J_a",
        "6, 12",
        float(max(errors)),
        0.0,
        all(equal),
        f"{n} seeded instances, 3 branches, random active sets (six joints), exact rationals",
    )


def check_ratio_numeric(n=20):
    """Numeric: the exact ratio against ``fault_tolerance_ratio_det`` and ``fault_tolerance_ratio``.

    The error is relative, ``|f_float - f_exact| / max(1, f_exact)``. Floating-point
    determinants of 6x6 matrices lose about ``cond * 1e-16``; instances whose branch or ``J_a``
    has a condition number above ``1e4`` are skipped (and counted), so that ``TOL`` bounds the
    error with a wide margin.
    """
    errors, skipped = [], 0
    for seed in range(SEED, SEED + n):
        inst = sym.exact_ratio_instance(seed)
        Js, active, i, j, c_r = inst.as_float_arrays()
        stack = np.vstack([np.linalg.inv(J)[list(a)] for J, a in zip(Js, active, strict=True)])
        if max(np.linalg.cond(J) for J in Js) > 1e4 or np.linalg.cond(stack) > 1e4:
            skipped += 1
            continue
        exact = abs(float(inst.ratio_det))
        scale = max(1.0, exact)
        errors.append(abs(fault_tolerance_ratio_det(Js, active, i, j, c_r) - exact) / scale)
        errors.append(abs(fault_tolerance_ratio(Js[i], j, c_r) - exact) / scale)
    return _numeric(
        "eq. (12) exact vs fault_tolerance_ratio(_det)",
        "12",
        errors,
        TOL,
        f"{n - skipped} of {n} seeded rational instances (condition <= 1e4); relative error",
    )


# ------------------------------------------------------------------------------------------
# Eqs. (10)-(11)
# ------------------------------------------------------------------------------------------


def check_lagrange_single():
    """Symbolic: the Lagrange conditions of ``max B a, a . a = 1`` give ``a = B/|B|``."""
    r = sym.lagrange_single_case()
    norm = sp.sqrt(sum(x**2 for x in r.B))
    residual = (r.maximizer - r.B.T / norm).applyfunc(sp.simplify)
    return _symbolic(
        "Lagrange maximizer of B a is B/|B| (symbolic)",
        "10, 11",
        [residual, sp.Matrix([sp.simplify(r.maximum - norm)])],
        list(r.B),
        f"{len(r.solutions)} solutions a = +-B/|B|, lambda = +-|B|; maximum |B|",
        r.proved,
    )


def check_lagrange_single_numeric(n=200, grid=20_000):
    """Numeric: the Lagrange maximizer at random ``(N, p)``, against a brute-force maximum.

    For each of ``n`` seeded random unit wrenches ``N`` and points ``p``, with ``B`` of
    eq. (10), the symbolic maximizer ``a*`` and maximum ``m*`` (lambdified) must

    - satisfy the Lagrange conditions numerically: ``B = lambda a*`` with ``lambda = B . a*``
      and ``|a*| = 1``;
    - be the largest ``B . s`` over ``grid`` axes spread over the sphere (a Fibonacci lattice):
      no grid axis does better than ``m*``, and the best grid axis comes within the grid's
      spacing of it (``m* cos(h)``, ``h`` the largest angle between an axis and the grid);
    - equal :func:`~ftjam.failure.optimal_backup_axis`, the library's eq. (11).

    Parameters
    ----------
    n : int, optional
        Number of random failure cases.
    grid : int, optional
        Number of axes of the brute-force search.

    Returns
    -------
    CheckResult
    """
    r = sym.lagrange_single_case()
    f_axis = sp.lambdify(list(r.B), r.maximizer, modules="numpy")
    f_max = sp.lambdify(list(r.B), r.maximum, modules="numpy")
    rng = np.random.default_rng(SEED)
    S = _fibonacci_sphere(grid)
    # the largest angle between an axis and the lattice is about 2.5 / sqrt(grid) radians
    # (by sampling): 4 / sqrt(grid) bounds it with a margin
    cos_h = np.cos(4.0 / np.sqrt(grid))
    errors = []
    for _ in range(n):
        N = rng.normal(size=6)
        N /= np.linalg.norm(N)
        p = rng.uniform(-1, 1, 3)
        B = backup_row(N, p)
        a_star = np.ravel(f_axis(*B)).astype(float)
        m_star = float(f_max(*B))
        errors.append(np.abs(B - (B @ a_star) * a_star).max())  # grad(B.a) = lambda grad(a.a)
        errors.append(abs(a_star @ a_star - 1.0))
        errors.append(abs(m_star - float(B @ a_star)))
        best = float((S @ B).max())
        errors.append(max(0.0, best - m_star))  # nothing on the sphere beats the maximum
        errors.append(max(0.0, m_star * cos_h - best))  # and the grid reaches it
        # the library returns the line in its canonical sense; a* is the maximizer +B/|B|
        errors.append(np.abs(canonical_sign(a_star) - optimal_backup_axis(N, p)).max())
    return _numeric(
        "B/|B| vs optimal_backup_axis",  # the name the symbolic notebook prints
        "10, 11",
        errors,
        TOL,
        f"{n} seeded random unit wrenches N and points p; {grid} grid axes",
    )


# ------------------------------------------------------------------------------------------
# Ref. [4]: one pose, in the default run
# ------------------------------------------------------------------------------------------


def baseline_poses(n, seed=SEED, model=None):
    """``n`` seeded reachable poses within 10 deg and 0.03 m of the example pose, (n, 6).

    The first ``c`` poses of ``baseline_poses(n)`` are ``baseline_poses(c)``, so the baseline's
    case sets are nested.

    Parameters
    ----------
    n : int
        Number of poses (at least 1).
    seed : int, optional
        Seed of the sampling.
    model : ParallelManipulator, optional
        The example manipulator if omitted.
    """
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ValueError(f"n must be a positive integer number of poses, got {n!r}")
    model = example_manipulator() if model is None else model
    return _sample_poses(model, n, np.random.default_rng(seed))


def baseline_cases(poses, branch=0, location=LOCATION_A, model=None):
    """The failure cases ``(B, d)`` of the active joints of ``branch`` at ``poses``.

    Two cases per pose (the paper's joints 1 and 3) for the example manipulator, backup at
    ``location`` (location A by default).

    Parameters
    ----------
    poses : array_like, shape (c_t, 6)
        Task poses of the example manipulator (degrees, metres).
    branch : int, optional
        0-based branch whose active joints fail.
    location : BackupLocation, optional
        Where the backup joint sits.
    model : ParallelManipulator, optional
        The example manipulator if omitted.

    Returns
    -------
    B : numpy.ndarray, shape (2 c_t, 3)
    d : numpy.ndarray, shape (2 c_t,)
    """
    model = example_manipulator() if model is None else model
    branch = check_index(branch, model.n_branches, "branch")
    poses = np.atleast_2d(np.asarray(poses, dtype=float))
    B, d = [], []
    for pose in poses:
        J = model.branch_jacobians(pose)[branch]
        p = location.p_r(model, pose, branch)
        R = location.R_r(model, pose, branch=branch)
        for j in model.active[branch]:
            b, dj = failure_case(J, j, p, R)
            B.append(b)
            d.append(dj)
    return np.array(B), np.array(d)


def _fibonacci_sphere(n):
    k = np.arange(n) + 0.5
    z = 1 - 2 * k / n
    phi = np.pi * (1 + 5**0.5) * k
    r = np.sqrt(1 - z**2)
    return np.column_stack([r * np.cos(phi), r * np.sin(phi), z])


def check_lagrange_one_pose(timeout=120.0):
    """Ref. [4] on one pose: the Lagrange axis is the global maximum of ``w`` on the sphere.

    Compared with the best of 20000 near-uniform sphere points; the Lagrange solution uses the
    cases rounded to 6 decimals, which moves ``log w`` by less than ``1e-5``: that is the stated
    tolerance (``1e4 * TOL``).
    """
    B, d = baseline_cases(baseline_poses(1))
    res = sym.lagrange_backup_axis(B, d, timeout=timeout)
    if res.status != "ok":
        return CheckResult(
            "Ref. [4] Lagrange axis, one pose, is the maximum",
            "12, 16",
            math.inf,
            1e4 * TOL,
            False,
            f"status {res.status}: {res.message}",
        )
    grid = _fibonacci_sphere(20000)
    with np.errstate(divide="ignore"):
        grid_best = float(np.max(np.sum(np.log(np.abs(grid @ B.T) / d), axis=1)))
    err = max(0.0, grid_best - res.log_w)
    return CheckResult(
        "Ref. [4] Lagrange axis, one pose, is the maximum",
        "12, 16",
        err,
        1e4 * TOL,
        err <= 1e4 * TOL,
        f"{res.n_real} real stationary points; log w = {res.log_w:.6f} vs best of 20000 "
        f"sphere points {grid_best:.6f}",
    )


# ------------------------------------------------------------------------------------------
# The plane (m = 3): eq. (12) for 3x3 branches, and the ratio of distances
# ------------------------------------------------------------------------------------------


@functools.lru_cache(maxsize=1)
def _planar_proof():
    return sym.planar_identity(j=0, active=(0, 0, 0))


def check_planar_identity():
    """Symbolic: the planar identity of eq. (12), the moment form and the distance form."""
    proof = _planar_proof()
    return _symbolic(
        "planar identity and distance form (symbolic)",
        "7, 12",
        list(proof.residuals.values()),
        proof.symbols,
        "three 3x3 planar branches, joint 1 of branch 1 jammed: det J_a'/det J_a = "
        "N^T c_r / N^T c_j = moment about A_r / moment about A_j = dist ratio to the force line",
        proof.proved,
    )


def check_planar_numeric(n=20):
    """Numeric: the exact planar ratio against the library's determinants, identity and distances.

    Random rational joint centres, platform point and backup centre; the error is relative,
    ``|f_float - f_exact| / max(1, f_exact)``, over :func:`fault_tolerance_ratio_det`,
    :func:`fault_tolerance_ratio` and the ratio of :func:`ftjam.planar.force_line_distance`.
    Instances whose branch or ``J_a`` has a condition number above ``1e4`` are skipped.
    """
    proof = _planar_proof()
    rng = np.random.default_rng(SEED)
    errors, skipped = [], 0
    for _ in range(n):
        values = rng.integers(-8, 9, size=len(proof.symbols)) / 8
        P, A_r = values[:2], values[-2:]
        joints = values[2:-2].reshape(3, 3, 2)
        Js = [branch_jacobian([1, 1, 1], pts, P) for pts in joints]
        # the condition numbers come from singular values, before anything is inverted: an
        # exactly singular rational branch may round to a tiny pivot or to an exact zero
        if max(np.linalg.cond(J) for J in Js) > 1e4:
            skipped += 1
            continue
        stack = np.vstack([np.linalg.inv(J)[[0]] for J in Js])
        if np.linalg.cond(stack) > 1e4:
            skipped += 1
            continue
        exact = abs(float(proof.ratio_det_at(values)))
        scale = max(1.0, exact)
        c_r = planar_revolute_column(P - A_r)
        N = constraint_wrench(Js[0], 0)
        by_distance = force_line_distance(N, P, A_r) / force_line_distance(N, P, joints[0, 0])
        for f in (
            fault_tolerance_ratio_det(Js, [[0], [0], [0]], 0, 0, c_r),
            fault_tolerance_ratio(Js[0], 0, c_r),
            by_distance,
        ):
            errors.append(abs(f - exact) / scale)
    return _numeric(
        "planar ratio: exact vs det, identity, distances",
        "12",
        errors,
        TOL,
        f"{n - skipped} of {n} seeded rational planar instances (condition <= 1e4); relative",
    )


#: The checks of the default run, in order.
CHECKS = (
    check_column_identity,
    check_column_numeric,
    check_branch_jacobian_symbolic,
    check_forward_kinematics,
    check_branch_jacobian_numeric,
    check_cramer,
    check_stacked_rows,
    check_exact_instances,
    check_ratio_numeric,
    check_lagrange_single,
    check_lagrange_single_numeric,
    check_lagrange_one_pose,
    check_planar_identity,
    check_planar_numeric,
)


#: Checks over the catalogue of descriptions, run by ``verify-derivations`` after
#: :data:`CHECKS` (kept apart so that :func:`run_checks` keeps its default list).
CATALOGUE_CHECKS = (check_poe_jacobian_numeric,)


def run_checks(checks=None):
    """Run the checks (default :data:`CHECKS`); return their :class:`CheckResult` list.

    A check that raises counts as failed, with the exception in its ``detail``.

    Parameters
    ----------
    checks : sequence of callable, optional
        Functions without arguments returning a :class:`CheckResult` (:data:`CHECKS` by
        default).
    """
    out = []
    for check in CHECKS if checks is None else checks:
        try:
            out.append(check())
        except Exception as exc:  # noqa: BLE001 - a crashing check is a failed check
            name = getattr(check, "__name__", str(check))
            out.append(CheckResult(name, "?", math.inf, 0.0, False, f"{type(exc).__name__}: {exc}"))
    return out


def format_table(results):
    """One line per check: name, equation, max abs error, tolerance, pass/fail.

    Parameters
    ----------
    results : list of CheckResult
        The results of :func:`run_checks`.
    """
    lines = [f"{'check':<50} {'eq.':<7} {'max abs error':>13} {'tolerance':>9}  result"]
    for r in results:
        lines.append(
            f"{r.name:<50} {r.equation:<7} {r.max_abs_error:13.2e} {r.tolerance:9.0e}  "
            f"{'pass' if r.passed else 'FAIL'}"
        )
    n_fail = sum(not r.passed for r in results)
    lines.append(f"{len(results) - n_fail} of {len(results)} checks passed")
    return "\n".join(lines)


# ------------------------------------------------------------------------------------------
# The Ref. [4] baseline table
# ------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class BaselineRow:
    """One line of the baseline: ``c_t`` poses, ``K = 2 c_t`` cases, both methods.

    Attributes
    ----------
    poses : int
        Number of poses ``c_t``.
    cases : int
        Number of failure cases ``K = 2 c_t``.
    status : str
        ``"ok"``, ``"timeout"`` or ``"failed"`` for the Lagrange approach.
    lagrange_seconds : float
        Time of the symbolic solution (seconds).
    n_candidates, n_real : int or None
        Stationary points found, and how many are real.
    lagrange_axis : list of float or None
        The Lagrange approach's axis, when it finished.
    lagrange_log_w : float or None
        Its log weight of eq. (20).
    algebraic_seconds : float
        Time of the paper's algebraic method (seconds).
    algebraic_axis : list of float
        The paper's ``s_opt`` of eq. (18).
    algebraic_log_w : float
        Its log weight of eq. (20).
    message : str
        Why the Lagrange approach did not finish, if it did not.
    """

    poses: int
    cases: int
    status: str
    lagrange_seconds: float
    n_candidates: int | None
    n_real: int | None
    lagrange_axis: list | None
    lagrange_log_w: float | None
    algebraic_seconds: float
    algebraic_axis: list
    algebraic_log_w: float
    message: str = ""


def _rounded(x, n=6):
    return None if x is None else [round(float(v), n) + 0.0 for v in x]


def run_baseline(max_poses=5, timeout=60.0, seed=SEED, pose_counts=None, progress=None):
    """Ref. [4]'s Lagrange approach and the algebraic method on ``1 .. max_poses`` poses.

    Parameters
    ----------
    max_poses : int, optional
    timeout : float, optional
        Seconds allowed for each Lagrange solve.
    seed : int, optional
        Seed of :func:`baseline_poses`.
    pose_counts : sequence of int, optional
        Pose counts to run (default ``1 .. max_poses``).
    progress : callable, optional
        Called with each finished :class:`BaselineRow`.

    Returns
    -------
    list of BaselineRow
    """
    if isinstance(max_poses, bool) or not isinstance(max_poses, int) or max_poses < 1:
        raise ValueError(f"max_poses must be a positive integer, got {max_poses!r}")
    counts = list(range(1, max_poses + 1)) if pose_counts is None else list(pose_counts)
    model = example_manipulator()
    poses = baseline_poses(max(counts), seed, model)
    rows = []
    for c in counts:
        B, d = baseline_cases(poses[:c], model=model)
        t0 = time.perf_counter()
        res = combine(B, d)
        alg_seconds = time.perf_counter() - t0
        lag = sym.lagrange_backup_axis(B, d, timeout=timeout)
        row = BaselineRow(
            poses=c,
            cases=int(B.shape[0]),
            status=lag.status,
            lagrange_seconds=round(lag.seconds, 3),
            n_candidates=lag.n_candidates,
            n_real=lag.n_real,
            lagrange_axis=_rounded(lag.axis),
            lagrange_log_w=None if lag.log_w is None else round(lag.log_w, 6),
            algebraic_seconds=round(alg_seconds, 6),
            algebraic_axis=_rounded(res.s_opt),
            algebraic_log_w=round(float(res.log_w_opt), 6),
            message=lag.message,
        )
        rows.append(row)
        if progress is not None:
            progress(row)
    return rows


def format_baseline(rows):
    """The baseline table as text.

    Parameters
    ----------
    rows : list of BaselineRow
        The rows of :func:`run_baseline`; an empty list gives the header alone.
    """
    head = (
        f"{'poses':>5} {'K':>3} {'status':>8} {'Lagrange s':>11} {'solutions':>9} {'real':>5} "
        f"{'log w (Lagrange)':>16} {'algebraic s':>11} {'log w (alg.)':>12}"
    )
    lines = [head]
    for r in rows:
        lw = "-" if r.lagrange_log_w is None else f"{r.lagrange_log_w:.4f}"
        nc = "-" if r.n_candidates is None else str(r.n_candidates)
        nr = "-" if r.n_real is None else str(r.n_real)
        lines.append(
            f"{r.poses:>5} {r.cases:>3} {r.status:>8} {r.lagrange_seconds:>11.2f} {nc:>9} "
            f"{nr:>5} {lw:>16} {r.algebraic_seconds:>11.5f} {r.algebraic_log_w:>12.4f}"
        )
    return "\n".join(lines)


def read_baseline(path):
    """Read a stored baseline run (the JSON written by ``--baseline --output``).

    Parameters
    ----------
    path : str or path-like
        A JSON file written by ``verify-derivations --baseline --output``.

    Returns
    -------
    dict
        With ``command``, ``method``, ``timeout_seconds`` and ``rows`` (a list of dicts with the
        fields of :class:`BaselineRow`).

    Raises
    ------
    ValueError
        If the file does not hold a baseline run.
    """
    with open(path, encoding="utf-8") as fh:
        doc = json.load(fh)
    if not isinstance(doc, dict) or "rows" not in doc or "command" not in doc:
        raise ValueError(f"{path} does not hold a baseline run (keys 'command' and 'rows')")
    return doc
