r"""The branch chain of the example manipulator in SymPy, and the proof of eqs. (1), (5).

The forward kinematics of one branch (the chain of :mod:`ftjam.model`, written once over any
ring) with every joint angle and dimension symbolic; its Jacobian by differentiation and from
the joint screws; and the proof, modulo ``cos^2 + sin^2 = 1``, that the two agree
(:func:`prove_branch_jacobian`; see the notes of :mod:`ftjam.symbolic`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from ..model import _chain_lists, _ListAlgebra
from ._screws import revolute_column_expr

__all__ = [
    "BranchSymbols",
    "branch_symbols",
    "geometry_values",
    "BranchChainExpr",
    "branch_chain_expr",
    "branch_jacobian_by_differentiation",
    "branch_jacobian_from_screws",
    "prove_branch_jacobian",
]


@dataclass(frozen=True)
class BranchSymbols:
    """Real symbols of one branch: joint angles ``q`` and the dimensions of the chain.

    ``b, e, L0, L1, forearm, centre_offset`` are the fields of :class:`ftjam.model.Geometry`;
    ``psi`` is the branch angle about ``z`` (radians).

    Attributes
    ----------
    q : tuple of sympy.Symbol
        The six joint angles (radians).
    b, e, L0, L1, forearm, centre_offset : sympy.Symbol
        The dimensions of :class:`ftjam.model.Geometry` (metres).
    psi : sympy.Symbol
        The branch angle about ``z`` (radians).
    """

    q: tuple
    b: sp.Symbol
    e: sp.Symbol
    L0: sp.Symbol
    L1: sp.Symbol
    forearm: sp.Symbol
    centre_offset: sp.Symbol
    psi: sp.Symbol

    @property
    def lengths(self):
        """The length symbols in the order of :attr:`ftjam.model.Geometry.LENGTHS`."""
        return (self.b, self.e, self.L0, self.L1, self.forearm, self.centre_offset)


def branch_symbols():
    """The symbols of :class:`BranchSymbols` (``q_1 .. q_6`` are the paper's joints 1-6).

    Examples
    --------
    >>> s = branch_symbols()
    >>> s.q[0], s.L1, s.q[0].is_real
    (q_1, L_1, True)
    """
    q = sp.symbols("q_1:7", real=True)
    b, e, L0, L1 = sp.symbols("b e L_0 L_1", real=True)
    forearm, h, psi = sp.symbols("l_f h psi", real=True)
    return BranchSymbols(tuple(q), b, e, L0, L1, forearm, h, psi)


def geometry_values(geometry=None, branch=0, symbols=None):
    """Substitution dict: the symbols of :func:`branch_symbols` -> numbers of a geometry.

    Parameters
    ----------
    geometry : ftjam.model.Geometry, optional
        The dimensions (read from the dataclass; the example's if omitted).
    branch : int, optional
        0-based branch, for its angle ``psi`` from :data:`ftjam.model.BRANCH_ANGLES_DEG`.
    symbols : BranchSymbols, optional

    Returns
    -------
    dict of sympy.Symbol to float

    Examples
    --------
    >>> v = geometry_values()
    >>> s = branch_symbols()
    >>> v[s.L1], v[s.forearm], v[s.psi]
    (0.4, 0.25, 0.0)
    """
    from ..checks import check_index
    from ..model import BRANCH_ANGLES_DEG, Geometry

    geometry = Geometry() if geometry is None else geometry
    if not isinstance(geometry, Geometry):
        raise ValueError(f"geometry must be a Geometry, got {type(geometry).__name__}")
    branch = check_index(branch, len(BRANCH_ANGLES_DEG), "branch")
    s = branch_symbols() if symbols is None else symbols
    values = {
        sym: float(getattr(geometry, name))
        for sym, name in zip(s.lengths, Geometry.LENGTHS, strict=True)
    }
    values[s.psi] = float(np.radians(BRANCH_ANGLES_DEG[branch]))
    return values


@dataclass(frozen=True)
class BranchChainExpr:
    """Forward kinematics of one branch as SymPy expressions of its joint angles.

    Attributes
    ----------
    symbols : BranchSymbols
    axes : sympy.Matrix, shape (6, 3)
        Row ``k``: the unit axis of joint ``k`` (world frame).
    points : sympy.Matrix, shape (6, 3)
        Row ``k``: a point on that axis (``J1, J2, J2, S, S, S``).
    centre : sympy.Matrix, shape (3, 1)
        The spherical centre ``S``.
    R : sympy.Matrix, shape (3, 3)
        The platform rotation.
    P : sympy.Matrix, shape (3, 1)
        The platform point.
    """

    symbols: BranchSymbols
    axes: sp.Matrix
    points: sp.Matrix
    centre: sp.Matrix
    R: sp.Matrix
    P: sp.Matrix


def branch_chain_expr(symbols=None):
    r"""Forward kinematics of one branch (the conventions of :mod:`ftjam.model`), symbolically.

    In the branch frame, turned by ``psi`` about ``z``: joint 1 along ``y`` through
    ``J1 = (-b, 0, L0)``; joint 2 parallel through ``J2 = J1 + L1 Ry(q1) z``; joint 3 along
    ``Ry(q1 + q2) x`` through ``J2``; the spherical centre ``S = J2 + l_f Rf z`` with
    ``Rf = Ry(q1 + q2) Rx(q3)``; the platform rotation ``R = Rz(psi) Rf Rz(q4) Ry(q5) Rz(q6)`` and
    ``P = S - R Rz(psi) (-e, 0, h)``.

    Parameters
    ----------
    symbols : BranchSymbols, optional

    Returns
    -------
    BranchChainExpr

    Examples
    --------
    >>> ch = branch_chain_expr()
    >>> s = ch.symbols
    >>> sp.simplify(ch.centre.subs({s.psi: 0, s.q[0]: 0, s.q[1]: 0, s.q[2]: 0})).T
    Matrix([[-b, 0, L_0 + L_1 + l_f]])
    """
    s = branch_symbols() if symbols is None else symbols
    if not isinstance(s, BranchSymbols):
        raise ValueError(f"symbols must be a BranchSymbols, got {type(s).__name__}")
    alg = _ListAlgebra(sp.S.One, sp.S.Zero)
    cs = [(sp.cos(t), sp.sin(t)) for t in (*s.q, s.psi)]
    ch = _chain_lists(alg, cs, s.b, s.e, s.L0, s.L1, s.forearm, s.centre_offset)
    axes = sp.Matrix([[v[0] for v in a] for a in ch["axes"]])
    points = sp.Matrix([[v[0] for v in p] for p in ch["points"]])
    return BranchChainExpr(
        symbols=s,
        axes=axes,
        points=points,
        centre=sp.Matrix(ch["centre"]),
        R=sp.Matrix(ch["R"]),
        P=sp.Matrix(ch["P"]),
    )


def _vee(W):
    """The vector ``w`` of a skew-symmetric matrix ``[w]x``."""
    return sp.Matrix([W[2, 1], W[0, 2], W[1, 0]])


def branch_jacobian_by_differentiation(chain=None):
    r"""The branch Jacobian of eq. (1) derived by differentiating the forward kinematics.

    Column ``k`` is the platform twist for a unit rate of joint ``k``:

    .. math::

        \mathbf{c}_k = \begin{bmatrix}\boldsymbol{\omega}_k \\ \partial P/\partial q_k
        \end{bmatrix},\qquad
        [\boldsymbol{\omega}_k]_\times = \frac{\partial R}{\partial q_k}\,R^{T}

    Parameters
    ----------
    chain : BranchChainExpr, optional
        From :func:`branch_chain_expr` (built if omitted).

    Returns
    -------
    sympy.Matrix, shape (6, 6)
        Unsimplified expressions of the joint angles and dimensions.
    """
    ch = branch_chain_expr() if chain is None else chain
    if not isinstance(ch, BranchChainExpr):
        raise ValueError(f"chain must be a BranchChainExpr, got {type(ch).__name__}")
    cols = []
    for qk in ch.symbols.q:
        omega = _vee(ch.R.diff(qk) * ch.R.T)
        cols.append(sp.Matrix.vstack(omega, ch.P.diff(qk)))
    return sp.Matrix.hstack(*cols)


def branch_jacobian_from_screws(chain=None):
    r"""The branch Jacobian of eq. (1) assembled from the joint screws, eq. (5).

    .. math::

        \mathbf{c}_k = \begin{bmatrix}\mathbf{a}_k \\ \mathbf{a}_k\times(P - A_k)\end{bmatrix}

    Parameters
    ----------
    chain : BranchChainExpr, optional

    Returns
    -------
    sympy.Matrix, shape (6, 6)
    """
    ch = branch_chain_expr() if chain is None else chain
    if not isinstance(ch, BranchChainExpr):
        raise ValueError(f"chain must be a BranchChainExpr, got {type(ch).__name__}")
    cols = [revolute_column_expr(ch.axes[k, :].T, ch.P - ch.points[k, :].T) for k in range(6)]
    return sp.Matrix.hstack(*cols)


@dataclass(frozen=True)
class BranchJacobianProof:
    """The residuals of :func:`prove_branch_jacobian`, as normal forms (zero when proved).

    Attributes
    ----------
    angular : sympy.Matrix, shape (3, 6)
        ``vee(dR/dq_k R^T) - a_k`` reduced modulo ``c^2 + s^2 - 1``.
    linear : sympy.Matrix, shape (3, 6)
        ``dP/dq_k - a_k x (P - A_k)`` reduced likewise.
    unit_axes : sympy.Matrix, shape (1, 6)
        ``|a_k|^2 - 1`` reduced likewise.
    """

    angular: sp.Matrix
    linear: sp.Matrix
    unit_axes: sp.Matrix

    @property
    def proved(self):
        """True when every residual is the zero polynomial."""
        return all(M.is_zero_matrix is True for M in (self.angular, self.linear, self.unit_axes))


def prove_branch_jacobian():
    r"""Prove symbolically that differentiating the chain gives the screw columns, eqs. (1), (5).

    For every joint ``k`` of the chain of :func:`branch_chain_expr`, with all dimensions and the
    branch angle left symbolic,

    .. math::

        \left(\frac{\partial R}{\partial q_k}R^{T}\right)^{\vee} = \mathbf{a}_k, \qquad
        \frac{\partial P}{\partial q_k} = \mathbf{a}_k\times(P - A_k).

    The chain is built in the polynomial ring over ``ZZ`` in the dimensions and ``c_k, s_k``
    (cosine and sine of each angle); ``d/dq_k`` is the derivation ``c_k d/ds_k - s_k d/dc_k``,
    and each residual is reduced modulo ``c_k^2 + s_k^2 - 1`` (see the module notes).

    Returns
    -------
    BranchJacobianProof

    Examples
    --------
    >>> prove_branch_jacobian().proved
    True
    """
    from sympy.polys.rings import ring

    names = ["b", "e", "L0", "L1", "lf", "h"]
    names += [f"{t}{k}" for k in range(1, 7) for t in ("c", "s")] + ["cpsi", "spsi"]
    R_ring, *gens = ring(",".join(names), sp.ZZ)
    b, e, L0, L1, lf, h = gens[:6]
    cs = [(gens[6 + 2 * k], gens[7 + 2 * k]) for k in range(7)]
    alg = _ListAlgebra(R_ring.one, R_ring.zero)
    ch = _chain_lists(alg, cs, b, e, L0, L1, lf, h)
    ideal = [c * c + s * s - 1 for c, s in cs]

    def d_dq(k, x):
        c, s = cs[k]
        return c * x.diff(s) - s * x.diff(c)

    def normal(x):
        return x.rem(ideal).as_expr()

    R, P = ch["R"], ch["P"]
    angular, linear, unit = [], [], []
    for k in range(6):
        a = [row[0] for row in ch["axes"][k]]
        A = [row[0] for row in ch["points"][k]]
        dR = [[d_dq(k, R[i][j]) for j in range(3)] for i in range(3)]
        W = [[sum((dR[i][m] * R[j][m] for m in range(3)), R_ring.zero) for j in range(3)]
             for i in range(3)]  # fmt: skip
        omega = [W[2][1], W[0][2], W[1][0]]
        angular.append([normal(omega[i] - a[i]) for i in range(3)])
        r = [P[i][0] - A[i] for i in range(3)]
        moment = [a[1] * r[2] - a[2] * r[1], a[2] * r[0] - a[0] * r[2], a[0] * r[1] - a[1] * r[0]]
        linear.append([normal(d_dq(k, P[i][0]) - moment[i]) for i in range(3)])
        unit.append(normal(a[0] ** 2 + a[1] ** 2 + a[2] ** 2 - 1))
    return BranchJacobianProof(
        angular=sp.Matrix(angular).T, linear=sp.Matrix(linear).T, unit_axes=sp.Matrix([unit])
    )
