r"""Local refinement inside one cell of the arrangement of the great circles ``B_g . s = 0``.

:func:`refine_log_weight` climbs ``log w`` by Riemannian Newton steps (its maximum in a cell is
unique); :func:`refine_worst_ratio` finds the best worst-case ratio of a cell exactly, by a small
quadratic programme.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import minimize

from ..checks import TOL, check_cases
from ._objectives import _unit, log_weight_of

__all__ = ["refine_log_weight", "refine_worst_ratio"]

# ------------------------------------------------------------------------------------------
# Local refinement
# ------------------------------------------------------------------------------------------


def _tangent_basis(s):
    e = np.eye(3)[int(np.argmin(np.abs(s)))]
    e1 = np.cross(s, e)
    e1 /= np.linalg.norm(e1)
    return np.column_stack([e1, np.cross(s, e1)])


def refine_log_weight(B, d, s0, max_iter=60):
    r"""Newton ascent of ``log w(s)`` on the sphere from ``s0``, inside ``s0``'s cell.

    On a cell of the arrangement of the great circles ``B_g . s = 0`` the function is the
    restriction of a concave function on a cone, so its maximum there is unique; the
    Riemannian Newton step (gradient ``P sum_g B_g^T / (B_g s)``, Hessian
    ``-P (sum_g B_g^T B_g / (B_g s)^2 + K I) P``) with backtracking converges to it.

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10), one per case.
    d : array_like, shape (K,)
        The positive ``d_g = |N^T c_j|`` of the cases (the denominators of eq. 12).
    s0 : array_like, shape (3,)
        The starting unit axis, inside a cell (no ``B_g . s0 = 0``).
    max_iter : int, optional
        Largest number of Newton steps.

    Returns
    -------
    s : numpy.ndarray, shape (3,)
        Never worse than ``s0`` (to rounding: the final polish may trade 1e-12 of ``log w``
        for an axis accurate to rounding).
    value : float
        ``log w(s)``.

    Notes
    -----
    Why not :func:`scipy.optimize.minimize`, measured on the 25 starts that
    :func:`~ftjam.methods.global_max_method` gives this function on cases of ``K`` = 2 to 200
    (one machine, best of five): ``method="Newton-CG"`` on ``-log w(x / |x|)``, with the exact
    gradient and Hessian and ``xtol=1e-16``, stops with the axis up to ``2.6e-9`` from the
    maximum, more than :data:`~ftjam.checks.TOL`, while the tie rule needs it to rounding; the
    polish below is needed after it anyway. With that polish its axes agree with this ascent's
    to ``7e-16`` (``log w`` to ``3e-14``) but are not the same bits (22 of 25), and it is slower
    for the small ``K`` of the paper's example: 2.6 ms a call against 2.3 ms at ``K = 2``,
    3.2 ms against 2.0 ms at ``K = 6`` (faster from ``K = 20``: 3 to 5 ms against 6 to 12 ms).
    ``method="trust-exact"`` took 50 to 80 ms a call and, like ``"BFGS"``, left the start's
    cell (a larger ``log w`` of another cell: this function refines within one).
    """
    B, d = check_cases(B, d)
    s = _unit(s0, "s0")
    F = log_weight_of(B, d, s)
    if not np.isfinite(F):
        return s, F
    K = B.shape[0]

    def newton(s):
        """The Riemannian gradient (tangent coordinates), its size scale and the Newton step."""
        b = B @ s
        w = 1.0 / b
        E = _tangent_basis(s)
        g2 = E.T @ (w @ B)
        H = -(B * (w * w)[:, None]).T @ B
        Hr = E.T @ H @ E - K * np.eye(2)
        return g2, np.abs(w) @ np.linalg.norm(B, axis=1) + K, E @ np.linalg.solve(Hr, -g2)

    for _ in range(max_iter):
        g2, scale, step = newton(s)
        if np.linalg.norm(g2) <= 1e-13 * scale:
            break
        alpha, improved = 1.0, False
        while alpha > 1e-12:
            cand = s + alpha * step
            cand /= np.linalg.norm(cand)
            Fc = log_weight_of(B, d, cand)
            if Fc > F:
                s, F, improved = cand, Fc, True
                break
            alpha /= 2.0
        if not improved:
            break
    # Polish: near the maximum log w changes by the square of a step, below its rounding, so the
    # ascent above stops with the axis accurate to about 1e-8 only. Full Newton steps that shrink
    # the gradient (quadratic convergence) bring it to rounding: the tie rule compares axes of
    # mirror twins component by component, and they must agree to far better than TOL.
    for _ in range(8):
        g2, scale, step = newton(s)
        if np.linalg.norm(g2) <= 1e-15 * scale:
            break
        cand = (s + step) / np.linalg.norm(s + step)
        Fc = log_weight_of(B, d, cand)
        if not (np.isfinite(Fc) and Fc >= F - 1e-12 * max(1.0, abs(F))):
            break
        if np.linalg.norm(newton(cand)[0]) >= np.linalg.norm(g2):
            break
        s, F = cand, Fc
    return s, F


def refine_worst_ratio(B, d, s0, max_rounds=60):
    r"""The best worst-case ratio in ``s0``'s cell, by a cutting-plane quadratic programme.

    With the signs ``sigma_g`` of ``B_g . s0`` fixed and ``a_g = sigma_g B_g / d_g``, the
    largest ``min_g a_g . s`` over unit ``s`` of the cell is ``1 / |x*|`` for

    .. math::

        x^* = \arg\min \|x\|^2 \quad\text{s.t.}\quad a_g\,x \ge 1\ (\text{all } g),

    solved on a growing working set of constraints (the most violated are added) until no
    constraint is violated.

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10), one per case.
    d : array_like, shape (K,)
        The positive ``d_g = |N^T c_j|`` of the cases (the denominators of eq. 12).
    s0 : array_like, shape (3,)
        The starting unit axis; its signs ``sigma_g`` fix the cell.
    max_rounds : int, optional
        Largest number of working-set rounds of the quadratic programme.

    Returns
    -------
    s : numpy.ndarray, shape (3,)
        Never worse than ``s0``.
    value : float
        ``min_g f_g(s)``.
    """
    B, d = check_cases(B, d)
    s0 = _unit(s0, "s0")
    A = B / d[:, None]
    m0 = float(np.min(np.abs(A @ s0)))
    if m0 <= TOL * float(np.linalg.norm(A, axis=1).min()):
        return s0, m0
    A = A * np.sign(A @ s0)[:, None]
    x = s0 / m0
    work = list(np.argsort(A @ s0)[:8])
    for _ in range(max_rounds):
        Aw = A[work]
        res = minimize(
            lambda y: y @ y,
            x,
            jac=lambda y: 2.0 * y,
            constraints=[
                {"type": "ineq", "fun": lambda y, Aw=Aw: Aw @ y - 1.0, "jac": lambda y, Aw=Aw: Aw}
            ],
            method="SLSQP",
            options={"ftol": 1e-15, "maxiter": 200},
        )
        x_new = res.x
        margin = A @ x_new - 1.0
        viol = np.flatnonzero(margin < -1e-12)
        x = x_new
        if viol.size == 0:
            break
        worst = viol[np.argsort(margin[viol])[:8]]
        work.extend(int(g) for g in worst if g not in work)
    x = _polish_min_norm(A, x)
    s = x / np.linalg.norm(x)
    m = float(np.min(np.abs(B @ s) / d))
    return (s, m) if m > m0 else (s0, m0)


def _polish_min_norm(A, x):
    """The exact minimum-norm point of the active constraints ``A_act x = 1`` near ``x``.

    The quadratic programme's solver stops within its tolerance; at the optimum the active
    constraints hold with equality, and the minimum-norm solution of those equations, ``x* =
    A_act^T (A_act A_act^T)^+ 1``, is the exact answer when it is feasible and its multipliers
    are non-negative. Polishing matters for the sense rule: an axis that is exactly ``y`` by
    symmetry must come out with zero ``x`` and ``z`` components to rounding, not with the
    solver's ``1e-9``, which the sense rule would read.
    """
    margin = A @ x - 1.0
    active = np.flatnonzero(margin <= 1e-7 * max(1.0, float(np.abs(A @ x).max())))
    if active.size == 0:
        return x
    Aa = A[active]
    lam = np.linalg.pinv(Aa @ Aa.T) @ np.ones(active.size)
    x_star = Aa.T @ lam
    feasible = np.all(A @ x_star >= 1.0 - 1e-12) and np.all(lam >= -1e-12)
    if feasible and float(x_star @ x_star) <= float(x @ x) * (1.0 + 1e-9):
        return x_star
    return x
