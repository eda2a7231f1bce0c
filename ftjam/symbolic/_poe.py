r"""The chain of any description in SymPy, by products of exponentials, and its Jacobian.

The same chain as :class:`ftjam.kinematics.ParallelManipulator`, read from a model's
description with symbolic joint values (:func:`poe_chain_expr`), differentiated into the
columns of eq. (1) (:func:`poe_branch_jacobian_by_differentiation`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

__all__ = [
    "PoeChainExpr",
    "poe_chain_expr",
    "poe_branch_jacobian_by_differentiation",
]


@dataclass(frozen=True)
class PoeChainExpr:
    """Forward kinematics of one branch of a description as SymPy expressions of its joints.

    Attributes
    ----------
    theta : tuple of sympy.Symbol
        The joint values from home ``theta_1 .. theta_6`` (the reading minus its home value).
    R : sympy.Matrix, shape (3, 3)
    P : sympy.Matrix, shape (3, 1)
    """

    theta: tuple
    R: sp.Matrix
    P: sp.Matrix


def poe_chain_expr(model, branch=0, values=None):
    r"""The chain of one branch read from a model's description, by products of exponentials.

    The same chain as :class:`ftjam.kinematics.ParallelManipulator` (written once: from the
    description's home screws), with symbolic joint values ``theta_k``:

    .. math::

        T(\theta) = \prod_{k=1}^{6} e^{[\mathcal{S}_k]\theta_k}\,M,\qquad
        e^{[\mathcal{S}_k]\theta_k} = \left(R_k,\;(I - R_k)A_k\right)\;\text{(R)},\quad
        \left(I,\;\theta_k\mathbf{a}_k\right)\;\text{(P)},

    with Rodrigues' ``R_k = I + sin(theta_k) [a_k]x + (1 - cos(theta_k)) [a_k]x^2``. The
    description's numbers enter as SymPy floats.

    Parameters
    ----------
    model : ParallelManipulator
    branch : int, optional
    values : dict of int to float, optional
        Joint values (from home) to put in place of some symbols: the products then stay small
        (a derivative with respect to one joint at a configuration needs only that one).

    Returns
    -------
    PoeChainExpr

    Examples
    --------
    >>> import ftjam
    >>> ch = poe_chain_expr(ftjam.builtin_manipulator("gough-stewart"), 0)
    >>> [float(x) for x in ch.P.subs({t: 0 for t in ch.theta})]
    [0.0, 0.0, 0.5]
    """
    from ..checks import check_index
    from ..kinematics import ParallelManipulator

    if not isinstance(model, ParallelManipulator):
        raise ValueError(f"model must be a ParallelManipulator, got {type(model).__name__}")
    branch = check_index(branch, model.n_branches, "branch")
    b = model.description.branches[branch]
    theta = sp.symbols("theta_1:7", real=True)
    values = {} if values is None else {int(k): float(v) for k, v in values.items()}
    # the factors (R_k, t_k) of the product; runs of numeric factors are multiplied in floats
    factors = []
    for k in range(6):
        a_num, A_num = np.asarray(b.axes[k], float), np.asarray(b.points[k], float)
        prismatic = b.joint_types[k] == "P"
        if k in values:
            th = values[k]
            if prismatic:
                Rk, tk = np.eye(3), th * a_num
            else:
                K = np.array([[0, -a_num[2], a_num[1]], [a_num[2], 0, -a_num[0]],
                              [-a_num[1], a_num[0], 0]])  # fmt: skip
                Rk = np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * K @ K
                tk = A_num - Rk @ A_num
            if factors and isinstance(factors[-1][0], np.ndarray):
                R0, t0 = factors.pop()
                Rk, tk = R0 @ Rk, R0 @ tk + t0
            factors.append((Rk, tk))
            continue
        a = sp.Matrix([sp.Float(float(x)) for x in a_num])
        if prismatic:
            factors.append((sp.eye(3), theta[k] * a))
        else:
            A = sp.Matrix([sp.Float(float(x)) for x in A_num])
            K = sp.Matrix([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
            Rk = sp.eye(3) + sp.sin(theta[k]) * K + (1 - sp.cos(theta[k])) * K * K
            factors.append((Rk, (sp.eye(3) - Rk) * A))
    M = (np.asarray(model._M_R, float), np.asarray(model.home_pose[3:], float))
    if factors and isinstance(factors[-1][0], np.ndarray):
        R0, t0 = factors.pop()
        M = (R0 @ M[0], R0 @ M[1] + t0)
    factors.append(M)
    R, t = None, None
    for Rk, tk in factors:
        if isinstance(Rk, np.ndarray):
            Rk = sp.Matrix(Rk.tolist()).applyfunc(sp.Float)
            tk = sp.Matrix([sp.Float(float(x)) for x in tk])
        R, t = (Rk, tk) if R is None else (R * Rk, R * tk + t)
    return PoeChainExpr(theta=theta, R=R, P=t)


def poe_branch_jacobian_by_differentiation(chain, joints=None):
    r"""The branch Jacobian of eq. (1) by differentiating a :class:`PoeChainExpr`.

    .. math::

        \mathbf{c}_k = \begin{bmatrix}\left(\frac{\partial R}{\partial\theta_k}R^{T}
        \right)^{\vee} \\ \partial P/\partial\theta_k\end{bmatrix}

    Parameters
    ----------
    chain : PoeChainExpr
    joints : sequence of int, optional
        The columns to derive (all six if omitted).

    Returns
    -------
    sympy.Matrix, shape (6, 6) or (6, len(joints))
    """
    if not isinstance(chain, PoeChainExpr):
        raise ValueError(f"chain must be a PoeChainExpr, got {type(chain).__name__}")
    R = chain.R
    cols = []
    for th in chain.theta if joints is None else [chain.theta[k] for k in joints]:
        dR = R.diff(th)
        # the three entries of dR R^T that make its vee: (2, 1), (0, 2), (1, 0)
        omega = sp.Matrix([dR.row(i).dot(R.row(j)) for i, j in ((2, 1), (0, 2), (1, 0))])
        cols.append(sp.Matrix.vstack(omega, chain.P.diff(th)))
    return sp.Matrix.hstack(*cols)
