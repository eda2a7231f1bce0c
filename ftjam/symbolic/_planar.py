r"""The plane (``m = 3``) in SymPy: eq. (12) for three 3x3 branches, and the ratio of distances.

``|det J_a'| / |det J_a| = |N^T c_r| / |N^T c_j|``, ``N^T c_r`` as the moment of the constraint
force about the backup point, and the ratio of the distances to the force line
(:func:`planar_identity`).
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

__all__ = [
    "planar_column_expr",
    "PlanarProof",
    "planar_identity",
]


def planar_column_expr(P, A):
    r"""The planar revolute column ``[1; -p_y; p_x]``, ``p = P - A``, as a SymPy column.

    .. math::

        \mathbf{c} = \begin{bmatrix} 1 \\ -(P_y - A_y) \\ P_x - A_x \end{bmatrix}

    Parameters
    ----------
    P : sympy.Matrix, shape (2, 1)
        The platform point, symbolic or numeric.
    A : sympy.Matrix, shape (2, 1)
        The joint's centre in the plane.
    """
    P, A = sp.Matrix(P), sp.Matrix(A)
    p = P - A
    return sp.Matrix([1, -p[1], p[0]])


@dataclass(frozen=True)
class PlanarProof:
    r"""The planar identity of eq. (12) and its distance form, derived with SymPy.

    Attributes
    ----------
    P : sympy.Matrix, shape (2, 1)
        The platform point.
    joints : tuple of tuple of sympy.Matrix
        ``joints[i][k]``: centre of joint ``k`` of branch ``i`` (three branches, three joints).
    A_r : sympy.Matrix, shape (2, 1)
        The backup's centre.
    active, i, j
        The active joint of each branch, the failed branch and its jammed joint.
    branches : tuple of sympy.Matrix, each shape (3, 3)
        The branch Jacobians, columns ``[1; -(P - A)_y; (P - A)_x]``.
    c_r : sympy.Matrix, shape (3, 1)
        The backup column.
    N : sympy.Matrix, shape (3, 1)
        ``c_k x c_l`` of the two healthy columns: spans ``nsp(-jJ^T)``.
    ratio_num, ratio_den : sympy.Poly
        ``det J_a' / det J_a = ratio_num / ratio_den`` computed literally: each row of
        ``J_a^-1`` is a row of an adjugate over the branch's determinant, and the determinant
        of the stack is taken with these denominators factored out of its rows.
    ratio_identity : sympy.Expr
        ``N^T c_r / N^T c_j``.
    X0 : sympy.Matrix, shape (2, 1)
        A point of the force line of ``N``.
    residuals : dict of str to sympy.Expr
        ``reciprocity`` (``N^T c_k`` for the healthy joints), ``identity`` (the numerator of
        ``ratio_det - ratio_identity``, expanded), ``moment`` (``N^T c_r - (X0 - A_r) x F``),
        ``affine`` (``N^T c_r - (w . A_r + b)``), ``distance`` (signed distances' ratio minus
        the identity's), each reduced to the expanded numerator of its cancelled form: the
        identity is proved when every one is 0.
    proved : bool
    """

    P: sp.Matrix
    joints: tuple
    A_r: sp.Matrix
    active: tuple
    i: int
    j: int
    branches: tuple
    c_r: sp.Matrix
    N: sp.Matrix
    ratio_num: sp.Poly
    ratio_den: sp.Poly
    ratio_identity: sp.Expr
    X0: sp.Matrix
    residuals: dict
    proved: bool

    @property
    def symbols(self):
        """Every symbol, in a fixed order (P, the joints branch by branch, A_r)."""
        out = list(self.P)
        for branch in self.joints:
            for A in branch:
                out += list(A)
        return out + list(self.A_r)

    def ratio_det_at(self, values):
        """The literal ``det J_a' / det J_a`` at ``values`` (one per :attr:`symbols`), exactly.

        The symbolic branches are evaluated at the rationals nearest ``values``; then each
        branch is inverted exactly, the active rows are stacked (eq. 6) and the two
        determinants divided.

        Parameters
        ----------
        values : sequence of float
            One number per symbol of :attr:`symbols`, in that order.
        """
        sub = {
            x: sp.nsimplify(float(v), rational=True)
            for x, v in zip(self.symbols, values, strict=True)
        }
        Js = [J.subs(sub) for J in self.branches]
        restored = Js[0].copy()
        restored[:, self.j] = self.c_r.subs(sub)

        def stack(branches):
            rows = [J.inv()[a, :] for J, a in zip(branches, self.active, strict=True)]
            return sp.Matrix.vstack(*rows)

        return stack(Js).det() / stack([restored, *Js[1:]]).det()


def _reduced(expr):
    """The expanded numerator of ``expr`` in cancelled form: 0 exactly when ``expr`` is 0."""
    return sp.expand(sp.numer(sp.cancel(sp.together(expr))))


def planar_identity(j=0, active=(0, 0, 0)):
    r"""Derive ``|det J_a'| / |det J_a| = |N^T c_r| / |N^T c_j|`` and its distance form, planar.

    Three planar branches of three revolute joints (real symbols for every joint centre, the
    platform point P and the backup's centre ``A_r``); one active joint per branch; joint ``j``
    of branch 0 jams and the backup column ``c_r = [1; -(P - A_r)_y; (P - A_r)_x]`` replaces it.

    1. ``N = c_k x c_l`` of the two healthy columns is reciprocal to both: it spans
       ``nsp(-jJ^T)`` (eq. 7).
    2. Literally, ``J_a^-1`` stacks row ``active[i]`` of each branch inverse (eq. 6); the ratio
       of determinants minus ``N^T c_r / N^T c_j`` cancels to 0 (eq. 12).
    3. ``N = [n_z; F]`` is a force along the line through
       ``X0 = P + n_z (F_y, -F_x) / |F|^2``; ``N^T c_r = (X0 - A_r) x F = w . A_r + b`` (the
       moment about the backup point, affine in ``A_r``);
    4. so, with signed distances ``s(A) = (A - X0) x F / |F|``,
       ``N^T c_r / N^T c_j = s(A_r) / s(A_j)``: the ratio of the distances to the line.

    .. math::

        \frac{\det {}^{i}_{-j+r}J_a}{\det J_a} = \frac{N^T\mathbf{c}_r}{N^T\mathbf{c}_j}
        = \frac{s(A_r)}{s(A_j)}

    Parameters
    ----------
    j : int, optional
        The jammed joint of branch 0 (0, 1 or 2); must be ``active[0]``.
    active : sequence of int, optional
        The active joint of each branch.

    Returns
    -------
    PlanarProof
    """
    active = tuple(int(a) for a in active)
    if len(active) != 3 or any(a not in (0, 1, 2) for a in active):
        raise ValueError(f"active must give one joint index 0..2 per branch, got {active!r}")
    if j != active[0]:
        raise ValueError(f"j = {j} must be the active joint of branch 0, active[0] = {active[0]}")
    P = sp.Matrix(sp.symbols("P_x P_y", real=True))
    joints = tuple(
        tuple(
            sp.Matrix(sp.symbols(f"A{i + 1}{k + 1}_x A{i + 1}{k + 1}_y", real=True))
            for k in range(3)
        )
        for i in range(3)
    )
    A_r = sp.Matrix(sp.symbols("A_rx A_ry", real=True))
    Js = [sp.Matrix.hstack(*(planar_column_expr(P, A) for A in branch)) for branch in joints]
    c_r = planar_column_expr(P, A_r)
    c_j = Js[0][:, j]
    k, l = (x for x in range(3) if x != j)
    N = Js[0][:, k].cross(Js[0][:, l])
    reciprocity = sp.Matrix([sp.expand(N.dot(Js[0][:, x])) for x in (k, l)])

    gens = [*P, *(x for branch in joints for A in branch for x in A), *A_r]

    def poly(expr):
        return sp.Poly(sp.expand(expr), *gens)

    def det3(rows):
        (a, b_, c), (d, e, f), (g, h, i_) = rows
        return a * (e * i_ - f * h) - b_ * (d * i_ - f * g) + c * (d * h - e * g)

    def stack_det(branches):
        """det J_a^-1 = det of the rows adj(J_i)[a_i] / det J_i: (numerator, denominator)."""
        rows = [
            [poly(x) for x in J.adjugate()[a, :]] for J, a in zip(branches, active, strict=True)
        ]
        den = poly(1)
        for J in branches:
            den = den * poly(J.det())
        return det3(rows), den

    J_restored = Js[0].copy()
    J_restored[:, j] = c_r
    num_old, den_old = stack_det(Js)
    num_new, den_new = stack_det([J_restored, Js[1], Js[2]])
    # det J_a = 1 / det J_a^-1, so det J_a' / det J_a = det(J_a^-1) / det(J_a'^-1).
    ratio_num, ratio_den = num_old * den_new, den_old * num_new
    identity_residual = ratio_num * poly(N.dot(c_j)) - ratio_den * poly(N.dot(c_r))
    ratio_identity = N.dot(c_r) / N.dot(c_j)
    n, Fx, Fy = N
    F = sp.Matrix([Fx, Fy])
    X0 = P + n * sp.Matrix([Fy, -Fx]) / (Fx**2 + Fy**2)

    def cross(a, b):
        return a[0] * b[1] - a[1] * b[0]

    def signed_distance(A):
        return cross(A - X0, F) / sp.sqrt(Fx**2 + Fy**2)

    w = sp.Matrix([-Fy, Fx])
    b = n - Fx * P[1] + Fy * P[0]
    residuals = {
        "reciprocity": reciprocity,
        "identity": identity_residual.as_expr(),
        "moment": _reduced(N.dot(c_r) - cross(X0 - A_r, F)),
        "affine": _reduced(N.dot(c_r) - (w.dot(A_r) + b)),
        "distance": _reduced(signed_distance(A_r) / signed_distance(joints[0][j]) - ratio_identity),
    }
    proved = reciprocity.is_zero_matrix and all(
        residuals[key] == 0 for key in ("identity", "moment", "affine", "distance")
    )
    return PlanarProof(
        P,
        joints,
        A_r,
        active,
        0,
        j,
        tuple(Js),
        c_r,
        N,
        ratio_num,
        ratio_den,
        ratio_identity,
        X0,
        residuals,
        bool(proved),
    )
