r"""Two jams at once in SymPy: the ratio of 2 x 2 determinants, on one branch and on the stack.

The two-jam form of eq. (12), ``|det J_a'| / |det J_a| = |det(N^T C_r)| / |det(N^T C_j)|``,
proved twice:

* on a general ``n x n`` branch with an explicit basis ``N`` of the wrenches of the two jammed
  joints (:func:`two_jam_branch_identity`): ``det(N^T C_r) det J = det J' det(N^T C_j)`` as a
  polynomial identity in the entries of ``J`` and ``C_r``;
* on the stacked rows of eq. (6) (:func:`two_jam_stack_identity`), for two jams in one branch
  (the ratio is ``det X_S``, the 2 x 2 minor of ``X = J^{-1} C_r``, which is the ratio of the
  2 x 2 determinants) and for jams in two branches (the product of the two branches' factors);

and checked in exact rational arithmetic on random manipulators (:func:`exact_two_jam_instance`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp
from sympy.polys.matrices import DomainMatrix

from ._ratio import _random_active, _random_rational_matrix

__all__ = ["two_jam_branch_identity", "two_jam_stack_identity", "exact_two_jam_instance"]


@dataclass(frozen=True)
class TwoJamBranchProof:
    """The two-jam identity on a general branch: see :func:`two_jam_branch_identity`.

    Attributes
    ----------
    J : sympy.Matrix, shape (n, n)
        Generic branch Jacobian (one real symbol per entry).
    C_r : sympy.Matrix, shape (n, 2)
        Generic backup columns.
    jammed : tuple of int
    N : sympy.Matrix, shape (n, 2)
        A basis of the wrenches that do no work on the free joints (polynomial entries).
    reciprocity : sympy.Matrix, shape (2, n - 2)
        ``N^T`` times the free columns (zero when proved).
    identity : sympy.Expr
        ``det(N^T C_r) det J - det J' det(N^T C_j)`` (zero when proved).
    gram : sympy.Expr
        ``det(N^T C_j)``, not identically zero (so that ``N`` is a basis for a generic branch).
    """

    J: sp.Matrix
    C_r: sp.Matrix
    jammed: tuple
    N: sp.Matrix
    reciprocity: sp.Matrix
    identity: sp.Expr
    gram: sp.Expr

    @property
    def proved(self):
        """True when the residuals vanish and ``det(N^T C_j)`` is not the zero polynomial."""
        return self.reciprocity.is_zero_matrix is True and self.identity == 0 and self.gram != 0


def two_jam_branch_identity(jammed=(0, 1), n=4):
    r"""Prove ``det(N^T C_r) / det(N^T C_j) = det J' / det J`` for two jams of a general branch.

    With ``F`` the ``n - 2`` free columns, the column ``w(u)`` of entries
    ``w_m(u) = det[F, u, e_m]`` satisfies ``w(u)^T c = det[F, u, c]``, which is zero for every
    free column ``c`` (a repeated column): ``N = [w(e_a), w(e_b)]`` spans the wrenches that do no
    work on the free joints (for a generic branch, ``det(N^T C_j) != 0``). Then

    .. math::

        \det\left(N^{T} C_r\right)\det J = \det J'\,\det\left(N^{T} C_j\right)

    with ``J'`` the branch with the jammed columns replaced by ``C_r``, as polynomials in the
    entries of ``J`` and ``C_r``: the ratio of the 2 x 2 determinants is the ratio of the
    branch determinants, and by :func:`two_jam_stack_identity` the ratio of ``|det J_a|``.
    ``(a, b)`` are the first two rows.

    Parameters
    ----------
    jammed : pair of int, optional
        The two jammed joints (0-based, distinct).
    n : int, optional
        Size of the branch (``n >= 3``; 4 proves in a fraction of a second, 5 in seconds, 6
        takes more than five minutes: the proof is the same for every size).

    Returns
    -------
    TwoJamBranchProof

    Examples
    --------
    >>> two_jam_branch_identity((0, 2), n=3).proved
    True
    """
    from ..checks import check_indices

    if isinstance(n, bool) or not isinstance(n, int) or n < 3:
        raise ValueError(f"n must be an integer >= 3, got {n!r}")
    jammed = check_indices(jammed, n, "jammed")
    if len(jammed) != 2:
        raise ValueError(f"jammed must name two joints, got {list(jammed)}")
    J = sp.Matrix(n, n, lambda r, c: sp.Symbol(f"J_{r + 1}{c + 1}", real=True))
    C_r = sp.Matrix(n, 2, lambda r, c: sp.Symbol(f"c^{c + 1}_{r + 1}", real=True))
    ring = sp.ZZ[tuple(J) + tuple(C_r)]
    free = [k for k in range(n) if k not in jammed]
    I = sp.eye(n)

    def det(M):
        return DomainMatrix.from_Matrix(M).convert_to(ring).det()

    def w(u):
        return [det(sp.Matrix.hstack(J[:, free], u, I[:, m])) for m in range(n)]

    N_ring = [w(I[:, 0]), w(I[:, 1])]
    to_ring = lambda x: ring.from_sympy(x)  # noqa: E731

    def dot(u, c):
        return sum((x * to_ring(y) for x, y in zip(u, c, strict=True)), ring.zero)

    reciprocity = sp.Matrix([[ring.to_sympy(dot(u, J[:, k])) for k in free] for u in N_ring])

    def gram(C):
        a, b = N_ring
        return dot(a, C[:, 0]) * dot(b, C[:, 1]) - dot(a, C[:, 1]) * dot(b, C[:, 0])

    C_j = J[:, list(jammed)]
    J_restored = J.copy()
    for col, k in enumerate(jammed):
        J_restored[:, k] = C_r[:, col]
    identity = gram(C_r) * det(J) - det(J_restored) * gram(C_j)
    N = sp.Matrix([[ring.to_sympy(N_ring[a][m]) for a in (0, 1)] for m in range(n)])
    return TwoJamBranchProof(
        J, C_r, jammed, N, reciprocity, ring.to_sympy(identity), ring.to_sympy(gram(C_j))
    )


@dataclass(frozen=True)
class TwoJamStackProof:
    """Two jams on the stacked rows of eq. (6): see :func:`two_jam_stack_identity`.

    Attributes
    ----------
    X : dict
        ``{branch: X_b}``, ``X_b = J_b^{-1} C_{r,b}`` (generic symbols, 6 x k_b).
    jams : tuple of (int, int)
    inverse_residual : sympy.Matrix
        ``M_b M_b^{-1} - I`` stacked over the failed branches (zero when proved).
    stack_residual : sympy.Matrix, shape (6, 6)
        ``E stack_old - stack_new`` (zero when proved).
    det_E : sympy.Expr
        ``det E``.
    factors : dict
        ``{branch: det X_{b,S}}``: each failed branch's factor of ``det J_a`` (the ratio of its
        ``k x k`` determinants).
    """

    X: dict
    jams: tuple
    inverse_residual: sp.Matrix
    stack_residual: sp.Matrix
    det_E: sp.Expr
    factors: dict

    @property
    def proved(self):
        """True when the residuals vanish and ``det E`` is ``1 / prod_b det X_{b,S}``."""
        product = sp.Mul(*self.factors.values())
        return (
            self.inverse_residual.is_zero_matrix is True
            and self.stack_residual.is_zero_matrix is True
            and sp.simplify(self.det_E * product - 1) == 0
        )


def two_jam_stack_identity(active=((0, 2), (0, 2), (0, 2)), jams=((0, 0), (0, 2))):
    r"""Prove that jams in one or several branches scale ``det J_a`` by ``prod_b det X_{b,S}``.

    Write the backups of branch ``b`` as ``C_{r,b} = J_b X_b``. The restored branch is
    ``J_b' = J_b M_b`` with ``M_b`` the identity whose columns ``S_b`` (the jammed joints) are
    ``X_b``, and by the Woodbury identity

    .. math::

        M_b^{-1} = I - (X_b - E_S)\,X_{b,S}^{-1} E_S^{T},

    where ``X_{b,S}`` holds the rows ``S_b`` of ``X_b``: the rows ``S_b`` of the branch inverse
    are mixed by ``X_{b,S}^{-1}`` and multiples of them are subtracted from every other row. In
    the stack ``J_a^{-1}`` of eq. (6) the rows ``S_b`` are all present (the jammed joints are
    active), so the change is a row operation ``E``, block by branch, with
    ``det E = prod_b 1 / det X_{b,S}``. Hence

    .. math::

        \frac{\det J_a'}{\det J_a} = \prod_b \det X_{b,S}
        = \prod_b \frac{\det\left(N_b^{T} C_{r,b}\right)}{\det\left(N_b^{T} C_{j,b}\right)},

    the last step because ``N_b^T J_b`` is zero on the free columns, so
    ``N_b^T C_{r,b} = (N_b^T C_{j,b}) X_{b,S}``. Two jams in one branch give one 2 x 2
    factor; jams in two branches the product of the two single ratios.

    Parameters
    ----------
    active : sequence of sequence of int, optional
        0-based active joints per branch, six in all (the paper's example by default).
    jams : sequence of (int, int), optional
        ``(branch, joint)`` pairs, distinct, each joint active.

    Returns
    -------
    TwoJamStackProof

    Examples
    --------
    >>> two_jam_stack_identity(((0, 2), (0, 2), (0, 2)), ((0, 0), (1, 2))).proved
    True
    """
    from ..checks import check_index, check_indices

    if len(active) == 0:
        raise ValueError("active must give the active joints of at least one branch")
    active = [check_indices(act, 6, f"active[{b}]") for b, act in enumerate(active)]
    if sum(len(act) for act in active) != 6:
        raise ValueError("active must name six actuated joints in all for a 6-DOF platform")
    pairs = []
    for n, (i, j) in enumerate(jams):
        i = check_index(i, len(active), f"jams[{n}] branch", of="branches")
        j = check_index(j, 6, f"jams[{n}] joint")
        if j not in active[i]:
            raise ValueError(f"jams[{n}] = ({i}, {j}): joint {j} must be active in branch {i}")
        pairs.append((i, j))
    if not pairs or len(set(pairs)) != len(pairs):
        raise ValueError(f"jams must name distinct (branch, joint) pairs, got {pairs}")
    inv = [
        sp.Matrix(6, 6, lambda r, c, b=b: sp.Symbol(f"y^{b + 1}_{r + 1}{c + 1}", real=True))
        for b in range(len(active))
    ]
    I6 = sp.eye(6)
    S = {}
    for i, j in pairs:
        S.setdefault(i, []).append(j)
    X, new_inv, residuals, factors = {}, list(inv), [], {}
    for b, jammed in S.items():
        k = len(jammed)
        X[b] = sp.Matrix(6, k, lambda r, c, b=b: sp.Symbol(f"x^{b + 1}_{r + 1}{c + 1}", real=True))
        E_S = I6[:, jammed]
        M = I6.copy()
        for col, j in enumerate(jammed):
            M[:, j] = X[b][:, col]
        X_S = X[b][jammed, :]
        M_inv = I6 - (X[b] - E_S) * X_S.inv() * E_S.T
        residuals.append((M * M_inv - I6).applyfunc(sp.simplify))
        new_inv[b] = M_inv * inv[b]
        factors[b] = sp.factor(X_S.det())

    def stack(inverses):
        return sp.Matrix.vstack(*[inverses[b][list(act), :] for b, act in enumerate(active)])

    stack_old, stack_new = stack(inv), stack(new_inv)
    E = sp.eye(6)
    offset = 0
    for b, act in enumerate(active):
        if b in S:
            # rows act of M_b^{-1}: nonzero only in the columns S_b, which are active
            block = (I6 - (X[b] - I6[:, S[b]]) * X[b][S[b], :].inv() * I6[:, S[b]].T)[
                list(act), list(act)
            ]
            E[offset : offset + len(act), offset : offset + len(act)] = block
        offset += len(act)
    stack_residual = (E * stack_old - stack_new).applyfunc(sp.simplify)
    return TwoJamStackProof(
        X=X,
        jams=tuple(pairs),
        inverse_residual=sp.Matrix.vstack(*residuals),
        stack_residual=stack_residual,
        det_E=sp.simplify(E.det()),
        factors=factors,
    )


@dataclass(frozen=True)
class ExactTwoJams:
    """One random rational manipulator with two jams: see :func:`exact_two_jam_instance`.

    Attributes
    ----------
    branches : list of sympy.Matrix, each (6, 6)
    active : list of tuple of int
    jams : list of (int, int)
        The two jammed ``(branch, joint)`` pairs.
    columns : list of sympy.Matrix, each (6, 1)
        The backups' rational columns, in the order of ``jams``.
    ratio_det : sympy.Rational
        ``|det J_a' / det J_a|`` from the two stacks of eq. (6), exactly.
    ratio_identity : sympy.Rational
        The product over the failed branches of ``|det(N^T C_r)| / |det(N^T C_j)|`` with ``N``
        an exact basis of the null space of the free columns' transposes, exactly.
    """

    branches: list
    active: list
    jams: list
    columns: list
    ratio_det: sp.Rational
    ratio_identity: sp.Rational

    def as_float_arrays(self):
        """``(branch_jacobians, active, jams, columns (k, 6))`` as floats for the library."""
        Js = [np.array(J.tolist(), dtype=float) for J in self.branches]
        cols = np.array([[float(x) for x in c] for c in self.columns])
        return Js, [list(a) for a in self.active], list(self.jams), cols


def _exact_wrench_ratio(J, jammed, C_r):
    """``|det(N^T C_r) / det(N^T C_j)|`` exactly, ``N`` an exact basis of ``nsp(J_free^T)``."""
    free = [k for k in range(J.shape[0]) if k not in jammed]
    N = sp.Matrix.hstack(*J[:, free].T.nullspace())
    return abs((N.T * C_r).det() / (N.T * J[:, list(jammed)]).det())


def exact_two_jam_instance(seed, same_branch=None, size=5, den=4):
    r"""Two jams in exact rational arithmetic on a random three-branch ``J_a``.

    Random rational branches and active sets (six joints in all), two distinct active joints
    jammed (in one branch or in two) and two random rational backup columns; ``|det J_a' /
    det J_a|`` from the two stacks of eq. (6) against the product over the failed branches of
    the ratio of the ``k x k`` determinants, both exactly. Singular draws are redrawn from the
    same generator.

    Parameters
    ----------
    seed : int
        Seed of :func:`numpy.random.default_rng`.
    same_branch : bool, optional
        ``True``: both jams in one branch (one with two active joints or more); ``False``: in
        two branches; ``None`` (default): any two active joints.
    size, den : int, optional
        Numerators in ``[-size, size]``, denominators in ``[1, den]``.

    Returns
    -------
    ExactTwoJams

    Examples
    --------
    >>> inst = exact_two_jam_instance(0)
    >>> inst.ratio_det == inst.ratio_identity
    True
    """
    for name, v in (("size", size), ("den", den)):
        if isinstance(v, bool) or not isinstance(v, int) or v < 1:
            raise ValueError(f"{name} must be a positive integer, got {v!r}")
    rng = np.random.default_rng(seed)
    if same_branch is not None and not isinstance(same_branch, bool):
        raise ValueError(f"same_branch must be True, False or None, got {same_branch!r}")
    for _ in range(100):
        Js = [_random_rational_matrix(rng, (6, 6), size, den) for _ in range(3)]
        if any(J.det() == 0 for J in Js):
            continue
        active = _random_active(rng, 3)
        pairs = [(i, j) for i, a in enumerate(active) for j in a]
        jams = [pairs[int(k)] for k in rng.choice(len(pairs), size=2, replace=False)]
        if same_branch is not None and (jams[0][0] == jams[1][0]) != bool(same_branch):
            continue
        columns = [_random_rational_matrix(rng, (6, 1), size, den) for _ in jams]
        new = list(Js)
        for (i, j), c in zip(jams, columns, strict=True):
            new[i] = new[i].copy()
            new[i][:, j] = c
        if any(J.det() == 0 for J in new):
            continue

        def stack(branches, active=active):
            return sp.Matrix.vstack(*[branches[b].inv()[list(a), :] for b, a in enumerate(active)])

        det_old = stack(Js).det()
        if det_old == 0:
            continue
        ratio_det = abs(det_old / stack(new).det())  # det J_a' / det J_a = det J_a^-1 / det J_a'^-1
        ratio_identity = sp.Integer(1)
        for b in sorted({i for i, _ in jams}):
            mine = [n for n, (i, _) in enumerate(jams) if i == b]
            jammed = [jams[n][1] for n in mine]
            C_r = sp.Matrix.hstack(*[columns[n] for n in mine])
            ratio_identity *= _exact_wrench_ratio(Js[b], jammed, C_r)
        return ExactTwoJams(Js, active, jams, columns, ratio_det, ratio_identity)
    raise ValueError(f"seed {seed} gave no non-singular instance in 100 draws")
