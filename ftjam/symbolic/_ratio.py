r"""Eq. (12) in SymPy: Cramer's rule on a branch, the row operation on the stack of eq. (6).

``|det J_a'| / |det J_a| = |N^T c_r| / |N^T c_j|`` proved on a general branch
(:func:`cramer_branch_identity`) and on the stacked rows (:func:`stacked_rows_identity`), and
checked in exact rational arithmetic on random instances (:func:`exact_ratio_instance`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp
from sympy.polys.matrices import DomainMatrix

__all__ = [
    "cramer_branch_identity",
    "stacked_rows_identity",
    "exact_ratio_instance",
]


@dataclass(frozen=True)
class CramerProof:
    """Cramer's rule on a general branch: see :func:`cramer_branch_identity`.

    Attributes
    ----------
    J : sympy.Matrix, shape (n, n)
        Generic branch Jacobian (one real symbol per entry).
    c_r : sympy.Matrix, shape (n, 1)
        Generic backup column.
    j : int
    N : sympy.Matrix, shape (n, 1)
        The cofactors of column ``j``: a (non-normalized) basis of ``nsp(J_{-j}^T)``.
    reciprocity : sympy.Matrix, shape (1, n - 1)
        ``N^T c_k`` for the healthy columns ``k != j`` (zero when proved).
    jammed : sympy.Expr
        ``N^T c_j - det J`` (zero when proved).
    restored : sympy.Expr
        ``det J' - N^T c_r``, with ``J'`` = ``J`` with column ``j`` replaced by ``c_r`` and its
        determinant computed independently (Berkowitz), zero when proved.
    """

    J: sp.Matrix
    c_r: sp.Matrix
    j: int
    N: sp.Matrix
    reciprocity: sp.Matrix
    jammed: sp.Expr
    restored: sp.Expr

    @property
    def proved(self):
        """True when every residual is identically zero."""
        return self.reciprocity.is_zero_matrix is True and self.jammed == 0 and self.restored == 0


def cramer_branch_identity(j=0, n=6):
    r"""Prove Cramer's rule for the branch identity of eq. (12) on a general ``n x n`` branch.

    Let ``N`` be the column of cofactors of column ``j`` of ``J``. Then ``N^T c_k = 0`` for every
    healthy column ``k != j`` (so ``N`` spans ``nsp(J_{-j}^T)``, the constraint wrench of eq. 7,
    up to scale), ``N^T c_j = det J``, and ``det J' = N^T c_r`` when ``c_r`` replaces ``c_j``.
    Hence, by Cramer's rule, component ``j`` of ``x = J^{-1} c_r`` is

    .. math::

        x_j = \frac{\det J'}{\det J} = \frac{N^{T}\mathbf{c}_r}{N^{T}\mathbf{c}_j},

    a ratio that does not depend on the scale of ``N``.

    Parameters
    ----------
    j : int, optional
        0-based index of the jammed joint.
    n : int, optional
        Size of the branch (6 for a spatial branch; smaller sizes prove the same statement
        faster).

    Returns
    -------
    CramerProof

    Examples
    --------
    >>> cramer_branch_identity(j=1, n=3).proved
    True
    """
    from ..checks import check_index

    if isinstance(n, bool) or not isinstance(n, int) or n < 2:
        raise ValueError(f"n must be an integer >= 2, got {n!r}")
    j = check_index(j, n, "j")
    J = sp.Matrix(n, n, lambda r, c: sp.Symbol(f"J_{r + 1}{c + 1}", real=True))
    c_r = sp.Matrix(n, 1, lambda r, _: sp.Symbol(f"c_r{r + 1}", real=True))
    # exact polynomial arithmetic over ZZ[J, c_r]: the same algebra as Expr, much faster
    ring_dom = sp.ZZ[tuple(J) + tuple(c_r)]
    DJ = DomainMatrix.from_Matrix(J).convert_to(ring_dom)
    healthy = [k for k in range(n) if k != j]
    N_ring = [
        (-1) ** (m + j) * DJ.extract([r for r in range(n) if r != m], healthy).det()
        for m in range(n)
    ]
    col = lambda M, k: [ring_dom.from_sympy(x) for x in M[:, k]]  # noqa: E731

    def dot(u, v):
        return sum((x * y for x, y in zip(u, v, strict=True)), ring_dom.zero)

    reciprocity = sp.Matrix([[ring_dom.to_sympy(dot(N_ring, col(J, k))) for k in healthy]])
    det_J = DJ.charpoly()[-1] * (-1) ** n  # Berkowitz: independent of the cofactor expansion
    jammed = ring_dom.to_sympy(dot(N_ring, col(J, j)) - det_J)
    J_restored = J.copy()
    J_restored[:, j] = c_r
    det_restored = DomainMatrix.from_Matrix(J_restored).convert_to(ring_dom).det()  # Bareiss
    restored = ring_dom.to_sympy(det_restored - dot(N_ring, col(c_r, 0)))
    N = sp.Matrix([ring_dom.to_sympy(x) for x in N_ring])
    return CramerProof(J, c_r, j, N, reciprocity, jammed, restored)


@dataclass(frozen=True)
class StackProof:
    """The row operation on the stacked rows of eq. (6): see :func:`stacked_rows_identity`.

    Attributes
    ----------
    x : sympy.Matrix, shape (6, 1)
        ``x = J_i^{-1} c_r`` (generic symbols).
    inverse_residual : sympy.Matrix, shape (6, 6)
        ``J_i' (M^{-1} J_i^{-1}) - I`` with ``J_i' = J_i M`` (zero when proved).
    stack_old, stack_new : sympy.Matrix, shape (6, 6)
        ``J_a^{-1}`` before and after the failure.
    E : sympy.Matrix, shape (6, 6)
        The row operation: ``stack_new = E stack_old``.
    stack_residual : sympy.Matrix, shape (6, 6)
        ``E stack_old - stack_new`` (zero when proved).
    det_E : sympy.Expr
        ``det E``; ``1 / x_j`` when proved.
    """

    x: sp.Matrix
    j: int
    inverse_residual: sp.Matrix
    stack_old: sp.Matrix
    stack_new: sp.Matrix
    E: sp.Matrix
    stack_residual: sp.Matrix
    det_E: sp.Expr

    @property
    def proved(self):
        """True when both residuals vanish and ``det E = 1 / x_j``."""
        return (
            self.inverse_residual.is_zero_matrix is True
            and self.stack_residual.is_zero_matrix is True
            and sp.simplify(self.det_E - 1 / self.x[self.j]) == 0
        )


def stacked_rows_identity(active=((0, 2), (0, 2), (0, 2)), i=0, j=0):
    r"""Prove that the failure of joint ``j`` of branch ``i`` scales ``det J_a`` by ``x_j``.

    Write the backup column as ``c_r = J_i x`` (any column is, for a non-singular branch). The
    restored branch is ``J_i' = J_i M`` with ``M`` the identity whose column ``j`` is ``x``, so

    .. math::

        J_i'^{-1} = M^{-1} J_i^{-1},\qquad
        M^{-1} = I - \frac{(\mathbf{x} - \mathbf{e}_j)\,\mathbf{e}_j^{T}}{x_j}:

    row ``j`` of the branch inverse is divided by ``x_j`` and ``x_k / x_j`` times it is
    subtracted from every other row ``k``. In the stack ``J_a^{-1}`` of eq. (6) only the active
    rows of branch ``i`` appear, row ``j`` among them, so the change is the row operation
    ``E``, with ``det E = 1 / x_j``; the other branches do not enter. Therefore

    .. math::

        \det J_a' = x_j \det J_a,\qquad
        {}^{i}f = \left|\frac{\det J_a'}{\det J_a}\right| = |x_j| =
        \frac{|N^{T}\mathbf{c}_r|}{|N^{T}\mathbf{c}_j|}

    by :func:`cramer_branch_identity`. All entries (the rows of every branch inverse and ``x``)
    are generic symbols.

    Parameters
    ----------
    active : sequence of sequence of int, optional
        0-based active joints per branch, six in all (the example's by default).
    i : int, optional
        0-based failed branch.
    j : int, optional
        0-based jammed joint of branch ``i``; must be active.

    Returns
    -------
    StackProof

    Examples
    --------
    >>> stacked_rows_identity(active=((0, 2), (1, 4), (3, 5)), i=1, j=4).proved
    True
    """
    from ..checks import check_index, check_indices

    if len(active) == 0:
        raise ValueError("active must give the active joints of at least one branch")
    active = [check_indices(act, 6, f"active[{b}]") for b, act in enumerate(active)]
    if sum(len(act) for act in active) != 6:
        raise ValueError("active must name six actuated joints in all for a 6-DOF platform")
    i = check_index(i, len(active), "i")
    j = check_index(j, 6, "j")
    if j not in active[i]:
        raise ValueError(f"j = {j} must be an active joint of branch i = {i}")
    inv = [
        sp.Matrix(6, 6, lambda r, c, b=b: sp.Symbol(f"y^{b + 1}_{r + 1}{c + 1}", real=True))
        for b in range(len(active))
    ]
    x = sp.Matrix(6, 1, lambda r, _: sp.Symbol(f"x_{r + 1}", real=True))
    I6 = sp.eye(6)
    M = I6.copy()
    M[:, j] = x
    e_j = I6[:, j]
    M_inv = I6 - (x - e_j) * e_j.T / x[j]
    # J_i' J_i'^{-1} = J_i M M^{-1} J_i^{-1}: the identity iff M M^{-1} = I
    inverse_residual = (M * M_inv - I6).applyfunc(sp.simplify)
    new_inv_i = M_inv * inv[i]

    def stack(inv_i):
        rows = [(inv_i if b == i else inv[b])[act[m], :] for b, act in enumerate(active)
                for m in range(len(act))]  # fmt: skip
        return sp.Matrix.vstack(*rows)

    stack_old, stack_new = stack(inv[i]), stack(new_inv_i)
    offset = sum(len(act) for act in active[:i])
    pos = {k: offset + m for m, k in enumerate(active[i])}
    E = sp.eye(6)
    for k, row in pos.items():
        if k == j:
            E[row, row] = 1 / x[j]
        else:
            E[row, pos[j]] = -x[k] / x[j]
    stack_residual = (E * stack_old - stack_new).applyfunc(sp.simplify)
    return StackProof(
        x=x,
        j=j,
        inverse_residual=inverse_residual,
        stack_old=stack_old,
        stack_new=stack_new,
        E=E,
        stack_residual=stack_residual,
        det_E=sp.simplify(E.det()),
    )


@dataclass(frozen=True)
class ExactInstance:
    """One random rational manipulator and failure: see :func:`exact_ratio_instance`.

    Attributes
    ----------
    branches : list of sympy.Matrix, each (6, 6)
        Rational branch Jacobians.
    active : list of tuple of int
    i, j : int
        Failed branch and jammed joint (0-based).
    c_r : sympy.Matrix, shape (6, 1)
        Rational backup column.
    ratio_det : sympy.Rational
        ``det J_a' / det J_a`` computed from the two stacks (exactly).
    ratio_identity : sympy.Rational
        ``N^T c_r / N^T c_j`` with ``N`` the cofactors of column ``j``.
    """

    branches: list
    active: list
    i: int
    j: int
    c_r: sp.Matrix
    ratio_det: sp.Rational
    ratio_identity: sp.Rational

    def as_float_arrays(self):
        """``(branch_jacobians, active, i, j, column)`` as floats for the numeric library."""
        Js = [np.array(J.tolist(), dtype=float) for J in self.branches]
        return (
            Js,
            [list(a) for a in self.active],
            self.i,
            self.j,
            np.array(self.c_r.T.tolist()[0], dtype=float),
        )


def _random_active(rng, n_branches):
    counts = np.ones(n_branches, dtype=int)
    for _ in range(6 - n_branches):
        counts[rng.integers(n_branches)] += 1
    return [tuple(sorted(int(x) for x in rng.choice(6, size=c, replace=False))) for c in counts]


def _random_rational_matrix(rng, shape, size, den):
    num = rng.integers(-size, size + 1, size=shape)
    dens = rng.integers(1, den + 1, size=shape)
    return sp.Matrix(shape[0], shape[1], lambda r, c: sp.Rational(int(num[r, c]), int(dens[r, c])))


def exact_ratio_instance(seed, n_branches=3, size=5, den=4):
    r"""Eq. (12) in exact rational arithmetic on a random ``n_branches``-branch ``J_a``.

    Random rational twists (numerators in ``[-size, size]``, denominators in ``[1, den]``) make
    every branch; random active sets name six joints in all; a random active ``(i, j)`` jams
    and a random rational ``c_r`` replaces it. ``det J_a'/det J_a`` is computed from the two
    stacks of eq. (6) (``det J_a = 1 / det J_a^{-1}``) and compared with the identity
    ``N^T c_r / N^T c_j`` of :func:`stacked_rows_identity` -- exactly. Singular draws are
    redrawn from the same generator.

    Parameters
    ----------
    seed : int
        Seed of :func:`numpy.random.default_rng`.
    n_branches : int, optional
        Number of branches, 1..6.
    size, den : int, optional

    Returns
    -------
    ExactInstance

    Examples
    --------
    >>> inst = exact_ratio_instance(0)
    >>> inst.ratio_det == inst.ratio_identity
    True
    """
    if isinstance(n_branches, bool) or not isinstance(n_branches, int) or not 1 <= n_branches <= 6:
        raise ValueError(f"n_branches must be an integer 1..6, got {n_branches!r}")
    for name, v in (("size", size), ("den", den)):
        if isinstance(v, bool) or not isinstance(v, int) or v < 1:
            raise ValueError(f"{name} must be a positive integer, got {v!r}")
    rng = np.random.default_rng(seed)
    for _ in range(100):
        Js = [_random_rational_matrix(rng, (6, 6), size, den) for _ in range(n_branches)]
        if any(J.det() == 0 for J in Js):
            continue
        active = _random_active(rng, n_branches)
        i = int(rng.integers(n_branches))
        j = int(rng.choice(active[i]))
        c_r = _random_rational_matrix(rng, (6, 1), size, den)
        invs = [J.inv() for J in Js]
        J_new = Js[i].copy()
        J_new[:, j] = c_r
        if J_new.det() == 0:
            continue
        invs_new = list(invs)
        invs_new[i] = J_new.inv()

        def stack(inverses, active=active):
            rows = [inverses[b][k, :] for b, act in enumerate(active) for k in act]
            return sp.Matrix.vstack(*rows)

        det_old = stack(invs).det()
        if det_old == 0:
            continue
        det_new = stack(invs_new).det()
        ratio_det = det_old / det_new  # det J_a' / det J_a = det(J_a^-1) / det(J_a'^-1)
        N = sp.Matrix([Js[i].cofactor(m, j) for m in range(6)])
        ratio_identity = (N.T * c_r)[0] / (N.T * Js[i][:, j])[0]
        return ExactInstance(Js, active, i, j, c_r, ratio_det, ratio_identity)
    raise ValueError(f"seed {seed} gave no non-singular instance in 100 draws")
