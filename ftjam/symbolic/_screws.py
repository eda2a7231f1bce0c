r"""Eqs. (5) and (8) in SymPy: the revolute column ``[a; a x p]`` and the matrix ``C``.

Real symbol columns (:func:`vector_symbols`), the twist column of eq. (5), ``C`` of eq. (8) as
the paper prints it, and ``C`` derived as the Jacobian of the column (:func:`derive_moment_matrix`).
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

__all__ = [
    "vector_symbols",
    "revolute_column_expr",
    "moment_matrix_expr",
    "derive_moment_matrix",
]


def vector_symbols(name, n=3, components="xyz"):
    """A column of ``n`` real symbols ``name_x, name_y, ...`` (or ``name_0, ...`` if ``n > 3``).

    Parameters
    ----------
    name : str
        Base name of the symbols.
    n : int, optional
        Number of components.
    components : str, optional
        Suffixes of the components when ``n <= 3``.

    Examples
    --------
    >>> vector_symbols("a").T
    Matrix([[a_x, a_y, a_z]])
    """
    if not isinstance(name, str) or not name:
        raise ValueError(f"name must be a non-empty string, got {name!r}")
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ValueError(f"n must be a positive integer, got {n!r}")
    labels = components if n <= len(components) else [str(k) for k in range(n)]
    return sp.Matrix([sp.Symbol(f"{name}_{labels[k]}", real=True) for k in range(n)])


def _column3(v, name):
    M = sp.Matrix(v)
    if M.shape != (3, 1):
        raise ValueError(f"{name} must be a 3-vector, got shape {M.shape}")
    return M


def revolute_column_expr(a, p):
    r"""The twist column of a revolute joint, eq. (5), as a SymPy column.

    .. math::

        \mathbf{c}_r = \begin{bmatrix}\mathbf{a} \\ \mathbf{a}\times\mathbf{p}\end{bmatrix}

    Parameters
    ----------
    a : sympy.Matrix or sequence, shape (3,)
        The axis direction.
    p : sympy.Matrix or sequence, shape (3,)
        ``p = P - A``: the platform point relative to a point of the axis.

    Returns
    -------
    sympy.Matrix, shape (6, 1)

    Examples
    --------
    >>> revolute_column_expr(vector_symbols("a"), [0, 0, 1]).T
    Matrix([[a_x, a_y, a_z, a_y, -a_x, 0]])
    """
    a, p = _column3(a, "a"), _column3(p, "p")
    return sp.Matrix.vstack(a, a.cross(p))


def moment_matrix_expr(p):
    r"""The matrix ``C`` of eq. (8), entry by entry as the paper prints it.

    .. math::

        C = \begin{bmatrix} 1 & 0 & 0 \\ 0 & 1 & 0 \\ 0 & 0 & 1 \\
        0 & p_z & -p_y \\ -p_z & 0 & p_x \\ p_y & -p_x & 0 \end{bmatrix}

    Parameters
    ----------
    p : sympy.Matrix, shape (3, 1)
        The vector ``p_r`` from the backup point to ``P`` (symbols or numbers).

    Examples
    --------
    >>> moment_matrix_expr(vector_symbols("p"))[3:, :]
    Matrix([
    [   0,  p_z, -p_y],
    [-p_z,    0,  p_x],
    [ p_y, -p_x,    0]])
    """
    px, py, pz = _column3(p, "p")
    return sp.Matrix([[1, 0, 0], [0, 1, 0], [0, 0, 1], [0, pz, -py], [-pz, 0, px], [py, -px, 0]])


@dataclass(frozen=True)
class ColumnDerivation:
    """Eqs. (5) and (8) derived: see :func:`derive_moment_matrix`."""

    a: sp.Matrix
    p: sp.Matrix
    column: sp.Matrix
    C_derived: sp.Matrix
    C_paper: sp.Matrix
    residual: sp.Matrix

    @property
    def proved(self):
        """True when ``C a - [a; a x p]`` and ``C_derived - C_paper`` are identically zero."""
        return self.residual.is_zero_matrix is True and (
            (self.C_derived - self.C_paper).is_zero_matrix is True
        )


def derive_moment_matrix(a=None, p=None):
    r"""Derive ``C`` of eq. (8) from the column of eq. (5) and show ``C a = [a; a x p]``.

    The column is linear in ``a``, so ``C`` is its Jacobian with respect to ``a``:

    .. math::

        C = \frac{\partial}{\partial\mathbf{a}}\begin{bmatrix}\mathbf{a} \\
        \mathbf{a}\times\mathbf{p}\end{bmatrix},\qquad C\,\mathbf{a} = \mathbf{c}_r

    Parameters
    ----------
    a, p : sympy.Matrix, shape (3, 1), optional
        Symbols to use (real symbols ``a_x, ...`` and ``p_x, ...`` if omitted).

    Returns
    -------
    ColumnDerivation
        ``column``, ``C_derived`` (the Jacobian), ``C_paper`` (:func:`moment_matrix_expr`) and
        ``residual = expand(C_paper a - column)``.

    Examples
    --------
    >>> d = derive_moment_matrix()
    >>> d.proved, d.residual.T
    (True, Matrix([[0, 0, 0, 0, 0, 0]]))
    """
    a = vector_symbols("a") if a is None else _column3(a, "a")
    p = vector_symbols("p") if p is None else _column3(p, "p")
    if not all(isinstance(x, sp.Symbol) for x in a):
        raise ValueError("a must hold three symbols (C is the Jacobian with respect to them)")
    column = revolute_column_expr(a, p)
    C_derived = column.jacobian(a)
    C_paper = moment_matrix_expr(p)
    residual = (C_paper * a - column).applyfunc(sp.expand)
    return ColumnDerivation(a, p, column, C_derived, C_paper, residual)
