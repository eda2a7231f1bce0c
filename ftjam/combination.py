r"""Combining many failure cases into one backup axis, eqs. (13)-(20).

A branch with ``n_ia`` active joints, studied at ``c_t`` poses, has ``K = n_ia * c_t`` failure
cases. Case ``g`` is given by its row ``B[g]`` (eq. 10) and ``d[g] = |N_g^T c_j|``, so that the
ratio of eq. (12) for a unit axis ``s`` is ``f_g(s) = |B[g] . s| / d[g]``.

Numerics
--------
* Weights (eq. 16) are products of ``K`` ratios; for large ``K`` they under- or overflow, so the
  module works with ``log w``. Only ratios of weights matter for the SVD of eq. (17).
* ``G`` (eq. 15) is never needed whole: ``log w_k = sum_g log|cos(s_g, s_k)| + sum_g log f_g``
  is accumulated over chunks of columns.
* A ratio ``f_{g,k}`` counts as exactly zero when ``|cos(s_g, s_k)| <= TOL``, so rounding noise
  in an orthogonal pair cannot produce a tiny but "nonzero" weight.

Ties (the ``degenerate`` flag)
------------------------------
The sense choice after eq. (17) keeps, of ``+-s_k``, the sense with a non-negative product with
``u1(S_w)``. It is undetermined when (a) every weight is zero (``S_w = 0``), (b) the two largest
singular values of ``S_w`` are equal within ``TOL`` (``u1`` not unique), or (c) ``|u1 . s_k| <=
TOL`` for some ``k``. In each of these cases the paper's rule is: **a vector whose sense is
undetermined keeps the sense it was given** (the sense of ``B[g]``, which
:func:`~ftjam.failure.failure_case` fixes by the sign rule of
:func:`~ftjam.failure.constraint_wrench`), and ``degenerate`` is set. If the realigned vectors
sum to zero, the paper's ``s_opt`` falls back to ``u1`` (or, with ``u1`` undefined, to the axis
of largest weight, lowest index first among tied weights). This is the paper's ``s_opt``,
:attr:`CombineResult.paper_s_opt`, kept unchanged for the reproduction of Section 4.

Fragile realignments and the guarantee
--------------------------------------
The paper's choice of senses can be *fragile* without being a tie: when the two largest
singular values of ``S_w`` are close, or some ``|u1 . s_k|`` is small, within
:data:`~ftjam.checks.REALIGN_TOL` (relative), ``u1`` and with it the senses can swing under a
change of the inputs far below their accuracy. Near the paper's example (two mirror-image poses
a degree apart), two candidates that are the same axis up to sense then keep opposite senses and
cancel in eq. (18): the paper's ``s_opt`` restores none of the cases they came from.
:func:`combine` therefore returns, as ``s_opt``:

1. the paper's ``s_opt`` when its realignment is not fragile;
2. otherwise the **robust realignment**: the senses that are not fragile are kept, and the
   fragile candidates are taken in decreasing order of weight (weights within ``REALIGN_TOL``
   in index order) and each is given the sense that agrees with the resultant of the vectors
   already placed ("clustered towards the vectors with the highest weights", the paper's
   stated objective, without the SVD's fragile vote); a candidate orthogonal to that resultant
   within ``REALIGN_TOL`` keeps its given sense and the choice is listed in
   :attr:`CombineResult.ambiguous`, its other resolution in
   :attr:`CombineResult.alternatives`;
3. and, **the guarantee**: if the axis of 1-2 leaves a case unrestored (a ratio that is zero by
   the zero rule) while an axis exists that restores every case, that axis is returned
   instead: the best single-case axis when its weight is nonzero, else the max-min axis of the
   certified search (:func:`ftjam.methods.max_min_method`); ``fallback`` names it and
   ``reasons`` says why. If no axis is found that restores every case, the result says so
   (``restores_all`` is false, a :class:`UserWarning` unless the search proved that none
   exists).

The zero rule: a ratio with ``|cos(B_g, s)| <= TOL`` is exactly 0 (the case is not restored).

Pruning (the exact pruned path)
-------------------------------
``combine(method="full")`` evaluates every entry of ``G``: ``K**2`` ratios. Eqs. (16)-(20)
need far less. Write ``log w_k = sum_g log|cos(u_g, s_k)| + sum_g log(|B_g| / d_g)`` with
``u_g = B_g / |B_g|``; then:

* ``S_w`` enters only through its SVD, and a column whose weight is below
  ``exp(-PRUNE_MARGIN) / K`` of the largest changes no sum of the SVD (nor of the weighted
  variant of eq. 18) in double precision: all such columns together weigh less than
  ``exp(-40) = 4.2e-18``, below half an ulp of the largest column, which is 1. Only the
  candidates within :data:`PRUNE_MARGIN` ``+ log K`` of the largest ``log w`` need their exact
  weights; the others' columns of ``S_w`` are set to 0.
* The realignment and eq. (18) sum the **unweighted** unit vectors of every case, with the sense
  given by ``u1 . s_k``: once ``u1`` is known, the paper's ``s_opt``, ``f_opt`` and
  ``log w_opt`` (eqs. 18-20), the fragility test and the guarantee's best single axis (the
  largest weight, exact) cost ``O(K)``.
* The robust realignment places the fragile candidates in decreasing order of weight, and that
  order needs their weights exactly (and, for its groups of weights within ``REALIGN_TOL``,
  the weights of any candidate that may lie among them). The pruned path evaluates exactly
  the fragile candidates that it dropped, then every dropped candidate whose bound reaches the
  smallest nonzero weight of a fragile one; a candidate below that comes after every fragile
  one of nonzero weight and changes none of their places. A few
  candidates near the plane ``u1^perp`` cost a few columns of ``G``; a fragile *gap* (the two
  largest singular values of ``S_w`` within ``REALIGN_TOL``) makes every candidate fragile,
  and the pruned path then evaluates every weight, at the full path's cost (still without a
  ``K x K`` array). ``pruning["kept_by_pruning"]`` counts the candidates the pruning kept,
  ``pruning["kept"]`` all those evaluated exactly.
* Ties with the largest weight (:func:`~ftjam.checks.tied_with_best`: within ``TOL *
  max(1, |log w|)``) lie far inside the margin unless ``|log w|`` exceeds ``4e10``; should it,
  the candidates within the tie tolerance are evaluated too.
* Upper bounds of ``log w_k`` are cheap. The candidates are grouped into cells of a cube map of
  lines (each face of the cube, a ``grid x grid`` division of its members' range in gnomonic
  coordinates); a cell has ``n`` members, a centre ``c`` (their normalized mean) and an angular
  radius ``rho``. If the plane ``s^perp`` misses the cell's cap (``|c . s| > sin rho``), every
  ``u_g . s`` of the cell has one sign, ``log|x . s|`` is concave there, and with
  ``x_g = u_g / (u_g . c)`` Jensen's inequality gives

  .. math::

      \sum_{g \in \text{cell}} \log|\mathbf{u}_g\cdot\mathbf{s}| \le L + n\log|\mathbf{m}\cdot
      \mathbf{s}|,\qquad L = \sum_g \log(\mathbf{u}_g\cdot\mathbf{c}),\quad
      \mathbf{m} = \frac{1}{n}\sum_g \mathbf{x}_g ,

  tight to second order in ``rho``. A cell the plane cuts gives ``n log(|c . s| + 2 sin(rho /
  2))`` or, where cheap, its members' exact terms. For a whole cell of candidates (every ``s`` in
  a cap), the sum of Jensen's bounds is bounded again by its tangent plane (concave in ``s``
  once ``s`` is scaled onto the plane tangent at the cap's centre, as in
  :mod:`ftjam.methods`), and the pairs of cells that may hold perpendicular lines by the
  angular bound ``|u . s| <= cos(max(0, phi - rho_A - rho_B))``.

The pruned path (:func:`pruned_log_weights`) bounds every cell, visits the cells best bound
first, bounds their candidates one by one, and evaluates exactly, best bound first, each
candidate whose bound is within the margin of the largest exact ``log w`` found so far; the
rest are dropped. An exact evaluation goes through the full path's kernel, a few candidates
at a time: every exact ``log w_k`` is the full path's up to the rounding of the BLAS's
three-term dot products (a few ulps of a cosine, which every decision's tolerance dwarfs), so
the largest ``log w``, its index and every column of ``S_w`` that is not 0 are the full path's,
the SVD sees the same matrix up to columns below half an ulp and that rounding, and ``u1``,
the singular values, the tie and fragility decisions, the senses (the paper's and the robust
ones), the paper's and the returned ``s_opt``, the alternatives, the guarantee's fallback,
``f_opt``, ``log w_opt`` and the reasons are the same. The zero rule is the same (it
is part of the kernel): a candidate with a zero ratio is exactly ``-inf`` when evaluated, and
never dropped for being ``-inf`` otherwise (a dropped candidate's ``log_w`` is its finite
bound even when its weight is 0). When many candidates have nearly equal weights nothing can be
dropped (an all-equal set keeps every candidate; so does a single tight cluster of directions)
and the pruned path costs what the full path costs; no ``K x K`` array is ever held (memory
linear in ``K``). The bounds hold in exact arithmetic; the rounding of the full path's
cosines, at most 3.3 in ``log w`` up to ``K = 5 * 10**6`` (:data:`PRUNE_MARGIN`), is absorbed by
the factor ``exp(3.3)`` between ``exp(-40)`` and half an ulp.
The results say which path ran (``method``), which log weights are exact (``log_w_exact``;
the others hold their upper bounds, so ``log_w`` bounds the true weights everywhere) and how
much work it took (``pruning``).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from .checks import (  # check_cases: re-exported, ftjam.combination.check_cases keeps working
    REALIGN_TOL,
    TOL,
    canonical_sign,
    check_array,
    check_cases,
    choose_axis,
    tied_with_best,
)
from .maxmin import max_min_method  # the certified search of the guarantee, a module below

__all__ = [
    "PRUNE_MARGIN",
    "PRUNE_FROM_K",
    "PRUNE_GRID_MAX",
    "PRUNE_CELL_CASES",
    "DOT_ROUNDING",
    "ANGLE_SLACK",
    "COMBINE_METHODS",
    "CombineResult",
    "check_cases",
    "axis_set",
    "single_case_ratios",
    "ratio_matrix",
    "log_weights",
    "default_grid",
    "pruned_log_weights",
    "weighted_axis_set",
    "principal_direction",
    "realign_axes",
    "resultant_axis",
    "optimal_ratios",
    "log_weight_opt",
    "combine",
    "MAX_ALTERNATIVES",
]

#: Entries of one chunk of G held in memory at once by :func:`log_weights`.
CHUNK_ENTRIES = 1 << 22


def axis_set(B):
    r"""The single-case optimal axes as columns, eq. (13): ``s_k = B_k / |B_k|``.

    .. math::

        {}^{i}S = \pm\begin{bmatrix} {}^{i}\mathbf{s}_1 & \cdots & {}^{i}\mathbf{s}_k & \cdots &
        {}^{i}\mathbf{s}_{n_{ia}\times c_t}\end{bmatrix}

    Parameters
    ----------
    B : array_like, shape (K, 3)

    Returns
    -------
    numpy.ndarray, shape (3, K)

    Examples
    --------
    >>> axis_set([[0, -0.428, 0]])
    array([[ 0.],
           [-1.],
           [ 0.]])
    """
    B = check_array(B, "B", shape=(None, 3))
    norms = np.linalg.norm(B, axis=1)
    if np.any(norms == 0):
        raise ValueError(f"B[{int(np.argmin(norms))}] is zero: its optimal axis is undefined")
    return (B / norms[:, None]).T


def single_case_ratios(B, d):
    r"""Ratio of each case at its own optimum, eq. (14): ``f_k = |B_k| / d_k``.

    .. math::

        {}^{i}\mathbf{f} = \begin{bmatrix}{}^{i}f_1 & \cdots & {}^{i}f_{n_{ia}\times c_t}
        \end{bmatrix}^T,\qquad {}^{i}f_k = {}^{i}f({}^{i}\mathbf{s}_k)

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10), one per case.
    d : array_like, shape (K,)
        The positive ``d_g = |N^T c_j|`` of the cases (the denominators of eq. 12).

    Examples
    --------
    >>> single_case_ratios([[0, -0.428, 0]], [0.5])
    array([0.856])
    """
    B, d = check_cases(B, d)
    return np.linalg.norm(B, axis=1) / d


def ratio_matrix(B, d, S=None):
    r"""The matrix ``G`` of eq. (15): ``G[g, k] = |B_g . s_k| / d_g``.

    .. math::

        {}^{i}G = \left[{}^{i}f_{g,k}\right],\qquad
        {}^{i}f_{g,k} = {}^{i}f_g({}^{i}\mathbf{s}_k) = \frac{|B_g\,\mathbf{s}_k|}{d_g}

    Entries with ``|cos(s_g, s_k)| <= TOL`` are set to exactly zero (see the module notes).

    Parameters
    ----------
    B : array_like, shape (K, 3)
    d : array_like, shape (K,)
    S : array_like, shape (3, M), optional
        Candidate axes (unit columns); :func:`axis_set` of ``B`` if omitted.

    Returns
    -------
    numpy.ndarray, shape (K, M)
        Row ``g`` is a failure case, column ``k`` a candidate axis; ``diag(G) = f``.
    """
    B, d = check_cases(B, d)
    S = axis_set(B) if S is None else _check_axes(S, "S")
    Bn = np.linalg.norm(B, axis=1)
    cos = np.abs((B / Bn[:, None]) @ S)
    cos[cos <= TOL] = 0.0
    return cos * (Bn / d)[:, None]


def _check_axes(S, name):
    S = check_array(S, name, shape=(3, None))
    norms = np.linalg.norm(S, axis=0)
    if np.any(np.abs(norms - 1.0) > 1e3 * TOL):
        raise ValueError(f"{name} must hold unit axes as columns")
    return S


def log_weights(B, d, S=None, chunk_entries=CHUNK_ENTRIES):
    r"""Logarithms of the weights of eq. (16), ``log w_k = sum_g log f_{g,k}``, chunk by chunk.

    .. math::

        {}^{i}w_k = \prod_{g=1}^{n_{ia}\times c_t} {}^{i}f_{g,k}

    Computed as ``sum_g log|cos(s_g, s_k)| + sum_g log f_g`` over chunks of columns of ``G``, so
    the whole ``K x K`` matrix is never held and the product cannot underflow. A zero ratio gives
    ``-inf``.

    Parameters
    ----------
    B : array_like, shape (K, 3)
    d : array_like, shape (K,)
    S : array_like, shape (3, M), optional
        Candidate axes; :func:`axis_set` of ``B`` if omitted.
    chunk_entries : int, optional
        Entries of ``G`` evaluated at once.

    Returns
    -------
    numpy.ndarray, shape (M,)

    Examples
    --------
    >>> B = np.full((2000, 3), [0.5, 0.0, 0.0])  # 0.5**2000 underflows to 0.0
    >>> lw = log_weights(B, np.ones(2000))
    >>> bool(np.allclose(lw, 2000 * np.log(0.5))), float(np.prod(np.exp(lw)))
    (True, 0.0)
    """
    B, d = check_cases(B, d)
    S = axis_set(B) if S is None else _check_axes(S, "S")
    UT, base = _kernel_inputs(B, d)
    K, M = B.shape[0], S.shape[1]
    step = _chunk_columns(K, chunk_entries)
    out = np.empty(M)
    for k0 in range(0, M, step):
        # column k of G, row-wise
        out[k0 : k0 + step] = _log_weight_columns(
            np.ascontiguousarray(S[:, k0 : k0 + step].T), UT, base
        )
    return out


#: Cosines multiplied together before one ``log`` in :func:`log_weights`. In a column without
#: a zero ratio every ``|cos| > TOL``, so a product of 16 is above ``TOL**16 = 1e-144``, far
#: from underflow; a column with a zero ratio is set to ``-inf`` whatever its product.
_GROUP = 16


def _kernel_inputs(B, d):
    """The unit rows of ``B`` as columns ``(3, K)`` (contiguous) and ``sum_g log f_g``."""
    Bn = np.linalg.norm(B, axis=1)
    UT = np.ascontiguousarray((B / Bn[:, None]).T)  # (3, K): a chunk's rows are contiguous
    return UT, float(np.sum(np.log(Bn / d)))


def _chunk_columns(K, chunk_entries):
    """Columns of ``G`` per chunk for ``chunk_entries`` entries at once (at least 1)."""
    return max(1, int(chunk_entries) // K)


#: Cases per block of :func:`_log_weight_columns` (a multiple of :data:`_GROUP`). Fixed, so
#: that a candidate's ``log w`` is the same sequence of operations whichever batch, block or
#: path asks for it: its sum runs over the same blocks in the same order.
_BLOCK_CASES = 4096

#: Candidates per block of :func:`_log_weight_columns`: ``16 x 4096`` cosines (512 kB) stay in
#: the processor cache through the kernel's passes. Speed only (rows do not interact).
_BLOCK_CANDIDATES = 16

#: A group product ``|prod|`` at or below this may hide a zero ratio (``|cos| <= TOL``); only
#: the blocks of a candidate with such a product are searched for one. Every ``|cos|`` is at
#: most ``1 + 4e-16``, so a group holding a ``|cos| <= TOL`` has ``|prod| <= TOL (1 + 1e-14)``;
#: the factor 2 leaves room for any rounding. Speed only: the search decides.
_ZERO_SUSPECT = 2.0 * TOL


def _log_weight_rows(cols, UT, out, zero):
    """``sum_g log|cos(s_g, s)|`` of the candidates ``cols`` (``(m, 3)``) into ``out``/``zero``.

    Blocks of :data:`_BLOCK_CANDIDATES` candidates by :data:`_BLOCK_CASES` cases: the cosines
    (a matrix product), their products by groups of :data:`_GROUP` (signed: ``|prod|`` is the
    product of the ``|cos|`` to the last bit), one ``log`` per group and a sum per block; the
    blocks of a candidate are added in order. A candidate with a group product at or below
    :data:`_ZERO_SUSPECT` in a block has that block searched for a ``|cos| <= TOL``.
    """
    K = UT.shape[1]
    m = cols.shape[0]
    buf = np.empty((_BLOCK_CANDIDATES, _BLOCK_CASES))
    with np.errstate(divide="ignore"):
        for r0 in range(0, m, _BLOCK_CANDIDATES):
            c = cols[r0 : r0 + _BLOCK_CANDIDATES]
            r = c.shape[0]
            total = out[r0 : r0 + r]
            has_zero = zero[r0 : r0 + r]
            for b0 in range(0, K, _BLOCK_CASES):
                n = min(_BLOCK_CASES, K - b0)
                cos = buf[:r, :n]
                np.matmul(c, UT[:, b0 : b0 + n], out=cos)
                nG = n - n % _GROUP
                prod = np.multiply.reduce(cos[:, :nG].reshape(r, _GROUP, nG // _GROUP), axis=1)
                np.abs(prod, out=prod)
                suspect = (prod <= _ZERO_SUSPECT).any(axis=1)
                if nG < n:
                    rest = np.abs(cos[:, nG:])
                    suspect |= rest.min(axis=1) <= _ZERO_SUSPECT
                if suspect.any():
                    rows = np.flatnonzero(suspect)
                    has_zero[rows] |= np.abs(cos[rows]).min(axis=1) <= TOL
                total += np.log(prod).sum(axis=1)
                if nG < n:
                    total += np.log(rest).sum(axis=1)


def _log_weight_columns(cols, UT, base):
    """``log w`` of the candidates ``cols`` (rows, ``(m, 3)``): the one kernel of eq. (16).

    ``sum_g log|cos(s_g, s)| + base``, one ``log`` per product of :data:`_GROUP` cosines, a
    candidate with ``|cos| <= TOL`` somewhere set to ``-inf``, over blocks of
    :data:`_BLOCK_CASES` cases (:func:`_log_weight_rows`). Both paths of :func:`combine` call
    it: a candidate's value is the same computation whichever path, batch or block of
    candidates asks for it, up to the rounding of the three-term dot products by the BLAS.
    """
    m = cols.shape[0]
    total = np.zeros(m)
    zero = np.zeros(m, dtype=bool)
    _log_weight_rows(cols, UT, total, zero)
    total += base
    total[zero] = -np.inf
    return total


# ------------------------------------------------------------------------------------------
# The exact pruned path (see the module notes, "Pruning")
# ------------------------------------------------------------------------------------------

#: Pruning margin of the pruned path, in ``log w``. A candidate is dropped when an upper bound
#: of its ``log w_k`` lies more than ``PRUNE_MARGIN + log K`` below the largest ``log w`` found
#: so far; the dropped candidates then weigh together less than ``K * exp(-PRUNE_MARGIN -
#: log K) = exp(-40) = 4.2e-18`` of the largest weight, below half an ulp (``2**-53 =
#: 1.1e-16``) of the largest column of ``S_w`` (which is 1): leaving them out changes no sum
#: of eqs. (17)-(18) in double precision. The factor ``exp(3.3) = 26`` between the two numbers
#: absorbs rounding: the bounds hold in exact arithmetic on the stored unit vectors, and the
#: full path's own ``log w_k`` differs from that by at most ``6.7e-16 / |cos|`` per case
#: (:data:`DOT_ROUNDING`), below ``1e-12`` per case where ``|cos| >= 1e-3`` and ``6.7e-7`` even
#: at ``|cos| = TOL``: at most 3.3 in all up to ``K = 5 * 10**6`` cases whatever the cosines.
PRUNE_MARGIN = 40.0

#: ``combine(method="auto")`` takes the full path for ``K <= PRUNE_FROM_K`` cases and the
#: pruned path above. Both give the same ``s_opt``; the full path also gives every ``log w_k``
#: exactly (the book's plots show them all), and at this size it takes under 0.1 s.
PRUNE_FROM_K = 5000

#: Divisions per cube face of the pruning cells at most (``3 * 32**2 = 3072`` cells).
PRUNE_GRID_MAX = 32

#: Cases per pruning cell the default grid aims at: ``grid = sqrt(K / PRUNE_CELL_CASES)``,
#: between 2 and :data:`PRUNE_GRID_MAX`.
PRUNE_CELL_CASES = 64

#: Bound on how far two evaluations of ``|u . s|`` for the same unit 3-vectors can differ:
#: each is within ``3 * 2**-53 / (1 - 3 * 2**-53) = 3.3e-16`` of the exact product (three
#: products and two sums, with or without fused multiply-adds), so two differ by less than
#: ``6.7e-16``. Added to every cosine, or bound of one, that enters an upper bound of ``log w``.
DOT_ROUNDING = 1e-15

#: Radians added to every cell radius and taken from every angle that enters a bound, against
#: the rounding of ``arcsin`` and ``arccos``.
ANGLE_SLACK = 1e-12

#: The methods of :func:`combine`.
COMBINE_METHODS = ("auto", "full", "pruned")


def default_grid(K):
    """The default number of divisions per cube face of the pruning cells for ``K`` cases.

    ``sqrt(K / PRUNE_CELL_CASES)`` rounded down, between 2 and :data:`PRUNE_GRID_MAX`: about
    :data:`PRUNE_CELL_CASES` cases per cell while the cells are coarse, at most ``3 * 32**2``
    cells. The grid changes the speed of the pruned path, never its result.

    Parameters
    ----------
    K : int
        Number of failure cases.

    Returns
    -------
    int

    Examples
    --------
    >>> default_grid(2), default_grid(20_000), default_grid(10**6)
    (2, 17, 32)
    """
    K = _check_count(K, "K")
    return int(min(PRUNE_GRID_MAX, max(2, math.isqrt(K // PRUNE_CELL_CASES))))


def _check_count(n, name):
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise ValueError(f"{name} must be a positive integer, got {n!r}")
    return int(n)


@dataclass(frozen=True, eq=False)
class _Cells:
    """The candidates grouped into cells of the cube map of lines (see the module notes).

    Members of cell ``c`` are ``order[starts[c]:starts[c + 1]]``; ``V`` holds the unit
    vectors in that order, each with the sense that makes its largest component positive.
    """

    order: np.ndarray  # (K,) candidates sorted by cell
    starts: np.ndarray  # (M + 1,)
    cell: np.ndarray  # (K,) cell of each candidate
    V: np.ndarray  # (K, 3) sorted, sign-aligned unit vectors
    C: np.ndarray  # (M, 3) unit centres
    rho: np.ndarray  # (M,) angular radii, widened
    n: np.ndarray  # (M,) member counts (float)
    L: np.ndarray  # (M,) sum of log(v_g . c) over the members
    m: np.ndarray  # (M, 3) mean of v_g / (v_g . c) over the members

    @property
    def M(self):
        return self.C.shape[0]


def _pruning_cells(U, grid):
    """Group the unit rows ``U`` (K, 3) into the cells of a ``grid x grid`` cube map of lines."""
    K = U.shape[0]
    r = np.arange(K)
    face = np.argmax(np.abs(U), axis=1)
    V = U * np.where(U[r, face] < 0.0, -1.0, 1.0)[:, None]
    lead = V[r, face]
    key = face * grid * grid
    for axis, scale in ((1, grid), (2, 1)):
        # gnomonic coordinate (in [-1, 1]), in grid steps across the range of the face's members
        x = V[r, (face + axis) % 3] / lead
        low, span = np.zeros(3), np.ones(3)
        for f in range(3):
            on = x[face == f]
            if on.size and on.max() > on.min():
                low[f], span[f] = on.min(), on.max() - on.min()
        i = np.clip(((x - low[face]) / span[face] * grid).astype(np.int64), 0, grid - 1)
        key = key + i * scale
    order = np.argsort(key, kind="stable")
    sorted_key = key[order]
    starts = np.concatenate([[0], np.flatnonzero(np.diff(sorted_key)) + 1, [K]])
    first = starts[:-1]
    counts = np.diff(starts)
    member_cell = np.repeat(np.arange(first.size), counts)
    cell = np.empty(K, dtype=np.int64)
    cell[order] = member_cell
    V = V[order]
    C = np.add.reduceat(V, first, axis=0)
    C /= np.linalg.norm(C, axis=1, keepdims=True)
    Cm = C[member_cell]
    chord = np.linalg.norm(V - Cm, axis=1)
    angle = 2.0 * np.arcsin(np.minimum(chord / 2.0, 1.0))
    rho = np.maximum.reduceat(angle, first) * (1.0 + 1e-9) + ANGLE_SLACK
    dots = np.einsum("ij,ij->i", V, Cm)  # >= 1/3: a cell spans at most 1 x 1 of its face
    L = np.add.reduceat(np.log(dots), first)
    m = np.add.reduceat(V / dots[:, None], first, axis=0) / counts[:, None]
    return _Cells(order, starts, cell, V, C, rho, counts.astype(float), L, m)


def _cell_bounds(cells, block_entries):
    r"""Upper bounds ``F_A >= sum_g log|u_g . s|`` for every ``s`` in each cell's cap.

    Pairs of cells whose caps cannot hold a perpendicular pair of lines use Jensen's bound of
    the case cell and the tangent plane of the candidate cap; the others the angular bound.
    """
    C, rho, n, L, m = cells.C, cells.rho, cells.n, cells.L, cells.m
    M = cells.M
    m_norm = np.linalg.norm(m, axis=1)
    out = np.empty(M)
    block = max(1, block_entries // M)
    right = np.pi / 2 - ANGLE_SLACK
    for a0 in range(0, M, block):
        cA = C[a0 : a0 + block]
        rA = rho[a0 : a0 + block, None]
        phi = np.arccos(np.minimum(np.abs(cA @ C.T), 1.0)) - ANGLE_SLACK  # line angles
        far = phi + rA + rho < right
        crude = n * np.log(
            np.minimum(1.0, np.cos(np.clip(phi - rA - rho, 0.0, None)) + DOT_ROUNDING)
        )
        mc = cA @ m.T  # nonzero on far pairs: m_B lies in the cone over cap B
        mc_far = np.where(far, mc, 1.0)
        log_mc = np.log(np.abs(mc_far))
        at_centre = np.where(far, L + n * log_mc, 0.0).sum(axis=1)
        grad = np.where(far, n / mc_far, 0.0) @ m  # (a, 3)
        grad -= np.sum(grad * cA, axis=1, keepdims=True) * cA
        tangent = at_centre + np.linalg.norm(grad, axis=1) * np.tan(rA[:, 0])
        psi = np.arccos(np.minimum(np.abs(mc_far) / m_norm, 1.0)) - ANGLE_SLACK
        pairwise = np.where(
            far, L + n * (np.log(m_norm) + np.log(np.cos(np.clip(psi - rA, 0.0, None)))), 0.0
        ).sum(axis=1)
        out[a0 : a0 + block] = np.minimum(tangent, pairwise) + np.where(far, 0.0, crude).sum(axis=1)
    return out


def _candidate_bounds(s, cells, threshold, max_terms):
    r"""Upper bounds ``>= sum_g log|u_g . s_k|`` for the candidate rows ``s`` (m, 3).

    A cell whose cap the plane ``s_k^perp`` misses gives Jensen's bound
    ``L_B + n_B log|m_B . s_k|``; a cell it cuts first the angular bound ``n_B log(|c_B . s_k|
    + chord_B)``, then, for a candidate whose bound is still at least ``threshold`` and whose
    cut cells hold at most ``max_terms`` members, every member's ``log(|u_g . s_k| +
    DOT_ROUNDING)``. Returns the bounds and the number of single terms evaluated.
    """
    C, n, L, m = cells.C, cells.n, cells.L, cells.m
    sin_rho = np.sin(cells.rho) + ANGLE_SLACK
    chord = 2.0 * np.sin(cells.rho / 2.0) + DOT_ROUNDING
    counts = np.diff(cells.starts)
    L_all = float(L.sum())
    out = np.empty(s.shape[0])
    terms = 0
    rows_per = max(1, _BOUND_ENTRIES // cells.M)
    for r0 in range(0, s.shape[0], rows_per):
        sc = s[r0 : r0 + rows_per]
        cs = np.abs(sc @ C.T)
        near = cs <= sin_rho
        lm = np.abs(sc @ m.T)
        lm[near] = 1.0
        np.log(lm, out=lm)
        bound = L_all - near @ L + lm @ n  # Jensen's bound of the cells the plane misses
        rows, cols = np.nonzero(near)
        if rows.size:
            angular = n[cols] * np.log(np.minimum(1.0, cs[rows, cols] + chord[cols]))
            bound += np.bincount(rows, weights=angular, minlength=sc.shape[0])
            load = np.bincount(rows, weights=counts[cols], minlength=sc.shape[0])
            refine = (bound >= threshold) & (load <= max_terms)
            pick = refine[rows]
            rows, cols = rows[pick], cols[pick]
        if rows.size:
            # the cut cells' members of the candidates still above the threshold
            cnt = counts[cols]
            exact_near = np.zeros(sc.shape[0])
            ends = np.cumsum(cnt)
            # expand at most _BOUND_ENTRIES members (or one pair's) at once
            cut = np.searchsorted(ends, np.arange(_BOUND_ENTRIES, ends[-1], _BOUND_ENTRIES))
            for p0, p1 in zip(np.r_[0, cut], np.r_[cut, rows.size], strict=True):
                if p1 <= p0:
                    continue
                c_ = cnt[p0:p1]
                rep = np.repeat(rows[p0:p1], c_)
                offset = np.repeat(cells.starts[cols[p0:p1]] - (np.cumsum(c_) - c_), c_)
                members = np.arange(rep.size) + offset
                cos = np.abs(np.einsum("ij,ij->i", sc[rep], cells.V[members]))
                exact_near += np.bincount(
                    rep, weights=np.log(np.minimum(1.0, cos + DOT_ROUNDING)), minlength=sc.shape[0]
                )
                terms += rep.size
            angular_rows = np.bincount(
                rows,
                weights=n[cols] * np.log(np.minimum(1.0, cs[rows, cols] + chord[cols])),
                minlength=sc.shape[0],
            )
            has = np.bincount(rows, minlength=sc.shape[0]) > 0
            bound[has] = np.minimum(bound[has], bound[has] - angular_rows[has] + exact_near[has])
        out[r0 : r0 + rows_per] = bound
    return out, terms


#: Entries of the bound computations held at once (cell pairs, candidate-cell pairs, members).
_BOUND_ENTRIES = 1 << 18

#: Candidates bounded together on the pruned path (the members of whole cells, best first).
_CELL_BATCH = 256

#: Cells whose most central candidate is evaluated first, for a first lower bound.
_FIRST_CELLS = 4

#: What a (candidate, cell) term of a bound costs in terms of one ratio of the exact kernel
#: (measured: about 25 ns against 1.2 ns; the bounds make more numpy temporaries per term): a
#: candidate gets a bound of its own only when ``M * _BOUND_COST <= K``. Speed only.
_BOUND_COST = 20

#: The same for a member of a cut cell summed into a candidate's bound (gathers and scatters:
#: about 80 ns): done only for candidates whose cut cells hold at most ``K / _NEAR_COST``
#: members. Speed only.
_NEAR_COST = 64


def _pruned_log_weights(S, UT, base, step, grid):
    """The pruned path on checked inputs (see :func:`pruned_log_weights`)."""
    K = S.shape[1]
    U = np.ascontiguousarray(S.T)
    margin = PRUNE_MARGIN + math.log(K)
    cells = _pruning_cells(U, grid)
    M = cells.M
    cell_ub = _cell_bounds(cells, _BOUND_ENTRIES) + base
    log_w = cell_ub[cells.cell]  # an upper bound of every log w_k, tightened below
    exact = np.zeros(K, dtype=bool)
    stats = {"bounded": 0, "bound_terms": 0, "chunks": 0}
    best = -np.inf

    def evaluate(ks):
        nonlocal best
        ks = np.asarray(ks, dtype=np.int64)
        stats["chunks"] += _evaluate_columns(S, UT, base, step, log_w, exact, ks)
        best = max(best, float(log_w[ks].max()))

    by_cell = np.argsort(-cell_ub, kind="stable")
    # a first lower bound: the most central candidate of the best-bounded cells
    first = by_cell[:_FIRST_CELLS]
    for c in first:
        k = cells.order[
            cells.starts[c]
            + int(np.argmax(cells.V[cells.starts[c] : cells.starts[c + 1]] @ cells.C[c]))
        ]
        if not exact[k]:
            evaluate([k])
    visited = 0
    bound_each = M * _BOUND_COST <= K  # else a bound of its own costs more than exactness
    pos = 0
    while pos < M:
        if cell_ub[by_cell[pos]] < best - margin:
            break
        # a batch of cells, best bound first, of about _CELL_BATCH members
        stop = pos
        members = 0
        while stop < M and members < _CELL_BATCH and cell_ub[by_cell[stop]] >= best - margin:
            members += cells.starts[by_cell[stop] + 1] - cells.starts[by_cell[stop]]
            stop += 1
        batch = by_cell[pos:stop]
        visited += batch.size
        pos = stop
        cand = np.concatenate([cells.order[cells.starts[c] : cells.starts[c + 1]] for c in batch])
        cand = cand[~exact[cand]]
        if not cand.size:
            continue
        if bound_each:
            ub, terms = _candidate_bounds(U[cand], cells, best - margin - base, K // _NEAR_COST)
            stats["bounded"] += cand.size
            stats["bound_terms"] += terms
            log_w[cand] = np.minimum(log_w[cand], ub + base)
        # best bound first, ``step`` candidates at a time, while the bounds reach the margin
        cand = cand[np.argsort(-log_w[cand], kind="stable")]
        for p0 in range(0, cand.size, step):
            picks = cand[p0 : p0 + step]
            picks = picks[log_w[picks] >= best - margin]
            if not picks.size:
                break
            evaluate(picks)
    # the tie rule's margin (tied_with_best) is far below PRUNE_MARGIN for any log w short of
    # 4e10 in size; should it not be, the candidates within it are evaluated too
    if np.isfinite(best):
        tie = TOL * max(1.0, abs(best))
        if tie >= margin:
            late = np.flatnonzero(~exact & (log_w >= best - tie))
            stats["chunks"] += _evaluate_columns(S, UT, base, step, log_w, exact, late)
    stats.update(method="pruned", K=K, grid=grid, cells=M, cells_visited=visited, margin=margin)
    return log_w, exact, _count_work(stats, exact)


def _evaluate_columns(S, UT, base, step, log_w, exact, ks):
    """Evaluate exactly the log weights of the candidates ``ks``, ``step`` columns at a time.

    Through the kernel of :func:`log_weights` (:func:`_log_weight_columns`): each value is a
    row of the same computation, the same three-term dot products and the same order of the
    products and sums, whichever columns share its batch. Writes ``log_w`` and ``exact`` in
    place; returns the number of batches (candidates already exact are skipped).
    """
    ks = np.asarray(ks, dtype=np.int64)
    ks = ks[~exact[ks]]
    for p0 in range(0, ks.size, step):
        picks = ks[p0 : p0 + step]
        log_w[picks] = _log_weight_columns(np.ascontiguousarray(S[:, picks].T), UT, base)
        exact[picks] = True
    return -(-ks.size // step)


def _count_work(stats, exact):
    """``stats`` with the counts of the pruning (kept, pruned, terms) brought up to date."""
    K = exact.size
    n_exact = int(exact.sum())
    stats.update(
        kept=n_exact,
        pruned=K - n_exact,
        exact_terms=n_exact * K,
        terms=n_exact * K + stats["bound_terms"],
    )
    return stats


def pruned_log_weights(B, d, chunk_entries=CHUNK_ENTRIES, grid=None):
    r"""Log weights of eq. (16) where they matter, upper bounds elsewhere: the pruned path.

    .. math::

        \log {}^{i}w_k = \sum_{g} \log f_{g,k} \;\le\; \text{bound}_k ,\qquad
        \text{candidate } k \text{ dropped when } \text{bound}_k <
        \max_{k'} \log w_{k'} - \mathtt{PRUNE\_MARGIN} - \log K

    Every candidate gets an upper bound from its pruning cell, the candidates of the cells
    that are not dropped a bound of their own, and those not dropped then the exact value,
    best bound first, by the kernel of :func:`log_weights`. See the module
    notes ("Pruning") for the bounds and why the result of :func:`combine` is exact.

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10), one per case.
    d : array_like, shape (K,)
        The positive ``d_g = |N^T c_j|`` of the cases (the denominators of eq. 12).
    chunk_entries : int, optional
        Entries of ``G`` evaluated at once (``chunk_entries // K`` candidates per batch).
    grid : int, optional
        Divisions per cube face of the pruning cells, 2 to :data:`PRUNE_GRID_MAX`
        (:func:`default_grid` if omitted). Changes the speed and the bounds, not the exact
        values.

    Returns
    -------
    log_w : numpy.ndarray, shape (K,)
        ``log w_k`` where ``exact[k]``, else an upper bound of it, below the largest
        ``log w`` by more than ``PRUNE_MARGIN + log K``.
    exact : numpy.ndarray of bool, shape (K,)
        The candidates evaluated exactly (always including every one within the margin of
        the largest).
    stats : dict
        ``method`` (``"pruned"``), ``K``, ``grid``, ``cells`` (non-empty cells),
        ``cells_visited``, ``margin``, ``kept`` (candidates evaluated exactly), ``pruned``
        (the others), ``bounded`` (candidates given a bound of their own), ``exact_terms``
        (ratios ``f_{g,k}`` evaluated exactly, ``kept * K``), ``bound_terms`` (ratios
        evaluated for the bounds) and ``terms`` (their sum; the full path evaluates ``K**2``).

    Examples
    --------
    Two clusters of directions (as for a branch with two active joints), four columns of
    ``G`` at a time (the study's chunks):

    >>> rng = np.random.default_rng(0)
    >>> B = np.repeat([[1.0, 0.2, 0.1], [0.1, 1.0, 0.3]], 1500, axis=0)
    >>> B += 0.05 * rng.normal(size=(3000, 3))
    >>> lw, exact, stats = pruned_log_weights(B, np.ones(3000), chunk_entries=4 * 3000)
    >>> full = log_weights(B, np.ones(3000), chunk_entries=4 * 3000)
    >>> same = np.allclose(lw[exact], full[exact], rtol=1e-12, atol=0)  # to the rounding
    >>> bool(same), bool(np.all(lw >= full - 1e-9))
    (True, True)
    >>> int(np.argmax(lw)) == int(np.argmax(full)), stats["kept"] < 100, stats["pruned"] > 2900
    (True, True, True)
    """
    B, d = check_cases(B, d)
    K = B.shape[0]
    grid = _check_grid(grid, K)
    UT, base = _kernel_inputs(B, d)
    return _pruned_log_weights(axis_set(B), UT, base, _chunk_columns(K, chunk_entries), grid)


def _check_grid(grid, K):
    if grid is None:
        return default_grid(K)
    if isinstance(grid, bool) or not isinstance(grid, int | np.integer):
        raise ValueError(f"grid must be an integer from 2 to {PRUNE_GRID_MAX}, got {grid!r}")
    if not 2 <= grid <= PRUNE_GRID_MAX:
        raise ValueError(f"grid must be an integer from 2 to {PRUNE_GRID_MAX}, got {grid!r}")
    return int(grid)


def weighted_axis_set(S, log_w):
    r"""The weighted axis set of eq. (17), scaled so that the largest weight is 1.

    .. math::

        {}^{i}S_w = \pm\begin{bmatrix} {}^{i}w_1\,{}^{i}\mathbf{s}_1 & \cdots &
        {}^{i}w_k\,{}^{i}\mathbf{s}_k & \cdots \end{bmatrix}

    Columns are ``exp(log_w_k - max log_w) s_k``; scaling all weights by one factor changes no
    singular vector. If every weight is zero the result is the zero matrix.

    Parameters
    ----------
    S : array_like, shape (3, K)
    log_w : array_like, shape (K,)
        May contain ``-inf`` (zero weights), not NaN or ``+inf``.

    Returns
    -------
    numpy.ndarray, shape (3, K)
    """
    S = _check_axes(S, "S")
    log_w = np.asarray(log_w, dtype=float)
    if log_w.shape != (S.shape[1],):
        raise ValueError(f"log_w must have shape ({S.shape[1]},), got {log_w.shape}")
    if np.any(np.isnan(log_w)) or np.any(log_w == np.inf):
        raise ValueError("log_w must not contain NaN or +inf")
    top = float(log_w.max())
    if top == -np.inf:
        return np.zeros_like(S)
    return S * np.exp(log_w - top)


def principal_direction(S_w, tol=TOL):
    r"""The left singular vector ``u1(S_w)`` of the largest singular value, after eq. (17).

    .. math::

        {}^{i}S_w = U\,\Sigma\,V^{T},\qquad \mathbf{u}_1({}^{i}S_w) = U_{:,1}

    Parameters
    ----------
    S_w : array_like, shape (3, K)
    tol : float, optional
        ``u1`` is undetermined if ``sigma_1 = 0`` or ``sigma_1 - sigma_2 <= tol * sigma_1``.

    Returns
    -------
    u1 : numpy.ndarray, shape (3,)
        Unit vector with its first non-negligible component positive; the zero vector when
        undetermined.
    determined : bool
        False when ``u1`` is not unique (a tie).

    Examples
    --------
    >>> principal_direction(np.zeros((3, 2)))
    (array([0., 0., 0.]), False)
    """
    S_w = check_array(S_w, "S_w", shape=(3, None))
    if S_w.shape[1] == 0:
        raise ValueError("S_w must have at least one column")
    U, s, _ = np.linalg.svd(S_w, full_matrices=False)
    if s[0] <= 0.0:
        return np.zeros(3), False
    second = s[1] if s.size > 1 else 0.0
    if s[0] - second <= tol * s[0]:
        return np.zeros(3), False
    return canonical_sign(U[:, 0]), True


def realign_axes(S, u1, determined=True, tol=TOL):
    r"""Choose the sense of every ``s_k`` from ``u1``, the realignment after eq. (17).

    .. math::

        {}^{i}\mathbf{s}_k \leftarrow \operatorname{sign}\left(\mathbf{u}_1^{T}\,
        {}^{i}\mathbf{s}_k\right)\,{}^{i}\mathbf{s}_k

    Of ``+-s_k``, the sense with a negative product with ``u1(S_w)`` is eliminated. A vector
    with ``|u1 . s_k| <= tol``, or every vector when ``u1`` is undetermined, keeps the sense it
    was given (see the module notes on ties).

    Parameters
    ----------
    S : array_like, shape (3, K)
    u1 : array_like, shape (3,)
    determined : bool, optional
        Whether ``u1`` is unique (from :func:`principal_direction`).
    tol : float, optional

    Returns
    -------
    S_aligned : numpy.ndarray, shape (3, K)
    tied : numpy.ndarray of bool, shape (K,)
        The vectors whose sense could not be decided by ``u1``.

    Examples
    --------
    >>> S_al, tied = realign_axes(np.array([[1.0, -1.0], [0.0, 0.0], [0.0, 0.0]]), [1, 0, 0])
    >>> S_al[0], tied
    (array([1., 1.]), array([False, False]))
    """
    S = _check_axes(S, "S")
    K = S.shape[1]
    if not determined:
        return S.copy(), np.ones(K, dtype=bool)
    u1 = check_array(u1, "u1", shape=(3,))
    dots = u1 @ S
    tied = np.abs(dots) <= tol
    sense = np.where(dots < 0, -1.0, 1.0)
    sense[tied] = 1.0
    return S * sense, tied


def resultant_axis(S_aligned, weights=None):
    r"""The resultant of the realigned axes, eq. (18).

    .. math::

        {}^{i}\mathbf{s}_{opt} = \frac{\sum_k {}^{i}\mathbf{s}_k}{\left\|\sum_k {}^{i}\mathbf{s}_k
        \right\|}

    Parameters
    ----------
    S_aligned : array_like, shape (3, K)
    weights : array_like, shape (K,), optional
        Weighted-sum variant ``sum_k w_k s_k`` (not the paper's method; offered for comparison).

    Returns
    -------
    s : numpy.ndarray, shape (3,)
        Unit vector, or the zero vector when the sum vanishes (the caller decides the fallback).
    """
    S = _check_axes(S_aligned, "S_aligned")
    if weights is None:
        total = S.sum(axis=1)
    else:
        w = check_array(weights, "weights", shape=(S.shape[1],))
        total = S @ w
    norm = float(np.linalg.norm(total))
    scale = float(S.shape[1]) if weights is None else max(float(np.abs(w).sum()), TOL)
    if norm <= TOL * scale:
        return np.zeros(3)
    return total / norm


def optimal_ratios(B, d, s):
    r"""Ratios of every case for one backup axis ``s``, eq. (19): ``f_{k,opt} = |B_k . s| / d_k``.

    .. math::

        {}^{i}\mathbf{f}_{opt} = \begin{bmatrix} {}^{i}f_{1,opt} & \cdots &
        {}^{i}f_{n_{ia}\times c_t, opt}\end{bmatrix}^T

    A ratio with ``|cos(B_k, s)| <= TOL`` is exactly 0 (the zero rule of the module notes).

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10), one per case.
    d : array_like, shape (K,)
        The positive ``d_g = |N^T c_j|`` of the cases (the denominators of eq. 12).
    s : array_like, shape (3,)
        A unit backup axis (direction only; world frame of the design pose).

    Examples
    --------
    >>> optimal_ratios([[0, -0.5, 0], [1, 0, 0]], [1, 1], [0, 1, 0])
    array([0.5, 0. ])
    """
    B, d = check_cases(B, d)
    s = check_array(s, "s", shape=(3,))
    if abs(float(np.linalg.norm(s)) - 1.0) > 1e3 * TOL:
        raise ValueError("s must be a unit axis")
    proj = np.abs(B @ s)
    proj[proj <= TOL * np.linalg.norm(B, axis=1)] = 0.0  # the zero rule: not restored
    return proj / d


def log_weight_opt(f_opt):
    r"""Log of the weight of ``s_opt``, eq. (20): ``log w_opt = sum_k log f_{k,opt}``.

    .. math::

        {}^{i}w_{opt} = \prod_{k=1}^{n_{ia}\times c_t} {}^{i}f_{k,opt}

    Parameters
    ----------
    f_opt : array_like, shape (K,)
        The non-negative ratios ``f_{k,opt}`` of eq. (19); a zero gives ``-inf``.

    Examples
    --------
    >>> float(log_weight_opt([1.0, np.e]))
    1.0
    """
    f = check_array(f_opt, "f_opt", ndim=1)
    if np.any(f < 0):
        raise ValueError("f_opt must be non-negative")
    with np.errstate(divide="ignore"):
        return float(np.sum(np.log(f)))


@dataclass(frozen=True, eq=False)
class CombineResult:
    """Everything eqs. (13)-(20) compute for one branch and backup location.

    Attributes
    ----------
    B : numpy.ndarray, shape (K, 3)
    d : numpy.ndarray, shape (K,)
    S : numpy.ndarray, shape (3, K)
        Single-case optimal axes (eq. 13), in the senses of ``B``.
    f : numpy.ndarray, shape (K,)
        Single-case optimal ratios (eq. 14).
    log_w : numpy.ndarray, shape (K,)
        Log weights (eq. 16); ``-inf`` for a zero weight. On the pruned path, exact where
        ``log_w_exact`` and an upper bound elsewhere (more than ``PRUNE_MARGIN + log K`` below
        the largest), so that ``log_w`` is at least the true log weight everywhere.
    S_w : numpy.ndarray, shape (3, K)
        Weighted axes (eq. 17), scaled so the largest weight is 1; on the pruned path the
        columns of the pruned candidates are 0 (their weights are below ``exp(-PRUNE_MARGIN) /
        K`` of the largest, see the module notes).
    u1 : numpy.ndarray, shape (3,)
        Principal direction of ``S_w``; zero when undetermined.
    S_aligned : numpy.ndarray, shape (3, K)
        The realigned axes that ``s_opt`` is the resultant of (the paper's realignment unless
        it was fragile, see the module notes).
    s_opt : numpy.ndarray, shape (3,)
        The combined backup axis (eq. 18; robust realignment and guarantee of the module notes),
        in the canonical sense.
    f_opt : numpy.ndarray, shape (K,)
        Ratios at ``s_opt`` (eq. 19).
    log_w_opt : float
        Log weight of ``s_opt`` (eq. 20).
    degenerate : bool
        The paper's sense choice was a tie (see the module notes).
    reasons : tuple of str
        Why, when ``degenerate``, ``fragile`` or a ``fallback`` was taken.
    tied : numpy.ndarray of bool, shape (K,)
        Cases whose sense the paper's ``u1`` could not decide (kept as given).
    weighted : bool
        Whether eq. (18) was replaced by the weighted-sum variant.
    paper_S_aligned : numpy.ndarray, shape (3, K)
        The paper's realignment (``u1`` and the tie rule), unchanged.
    paper_s_opt : numpy.ndarray, shape (3,)
        The paper's ``s_opt`` of eq. (18), unchanged (the reproduction of Section 4).
    singular_values : numpy.ndarray, shape (3,)
        Of ``S_w``; the relative gap of the first two decides whether ``u1`` is fragile.
    fragile : bool
        Whether the paper's realignment was fragile (``REALIGN_TOL``), so that ``s_opt`` comes
        from the robust realignment.
    ambiguous : tuple of int
        Candidates whose sense the robust realignment found orthogonal to the resultant and
        kept as given (a true tie: the example's mirror twins).
    alternatives : tuple of numpy.ndarray
        ``s_opt`` first, then the axes of the other resolutions of the ambiguous choices
        (canonical sense, distinct lines, at most :data:`MAX_ALTERNATIVES`).
    fallback : str or None
        ``"best_single"`` or ``"max_min"`` when the guarantee replaced the realigned axis.
    restores_all : bool
        Whether ``s_opt`` restores every case (no ratio zero by the zero rule).
    best_alternative : numpy.ndarray or None, shape (3,)
        When the guarantee could not be met (``restores_all`` false): the best alternative the
        guarantee found, the max-min axis of the certified search (the largest worst-case
        ratio it reached), carried beside ``s_opt``; ``None`` otherwise.
    method : str
        ``"full"`` or ``"pruned"``: the path that computed the log weights.
    log_w_exact : numpy.ndarray of bool, shape (K,)
        Where ``log_w`` is exact (everywhere on the full path).
    pruning : dict
        How much work the log weights took: ``method``, ``K``, ``kept`` (candidates evaluated
        exactly), ``pruned``, ``terms`` (ratios ``f_{g,k}`` evaluated; ``K**2`` on the full
        path) and, on the pruned path, the other statistics of :func:`pruned_log_weights` and
        ``kept_by_pruning`` (the candidates the pruning kept; ``kept`` adds those a fragile
        realignment needed, see the module notes).
    """

    B: np.ndarray
    d: np.ndarray
    S: np.ndarray
    f: np.ndarray
    log_w: np.ndarray
    S_w: np.ndarray
    u1: np.ndarray
    S_aligned: np.ndarray
    s_opt: np.ndarray
    f_opt: np.ndarray
    log_w_opt: float
    degenerate: bool
    reasons: tuple = field(default=())
    tied: np.ndarray = field(default=None, repr=False)
    weighted: bool = False
    paper_S_aligned: np.ndarray = field(default=None, repr=False)
    paper_s_opt: np.ndarray = None
    singular_values: np.ndarray = field(default=None, repr=False)
    fragile: bool = False
    ambiguous: tuple = ()
    alternatives: tuple = ()
    fallback: str | None = None
    restores_all: bool = True
    best_alternative: np.ndarray | None = None
    method: str = "full"
    log_w_exact: np.ndarray = field(default=None, repr=False)
    pruning: dict = field(default_factory=dict, repr=False)

    @property
    def K(self):
        """Number of failure cases."""
        return self.B.shape[0]

    @cached_property
    def G(self):
        """The full ``K x K`` matrix of eq. (15), computed on first access (on either path)."""
        return ratio_matrix(self.B, self.d, self.S)

    @property
    def best_single(self):
        """Index of the single-case axis with the largest weight (lowest index on ties).

        Weights within the tie tolerance of the largest (:func:`~ftjam.checks.tied_with_best`)
        count as tied, so that rounding noise cannot change the index.
        """
        return _best_index(self.log_w)

    @property
    def worst_case(self):
        """Index of the case with the smallest ratio at ``s_opt``."""
        return int(np.argmin(self.f_opt))

    @cached_property
    def paper_f_opt(self):
        """Ratios at the paper's ``s_opt`` (eq. 19), shape (K,)."""
        return optimal_ratios(self.B, self.d, self.paper_s_opt)

    @property
    def paper_log_w_opt(self):
        """Log weight of the paper's ``s_opt`` (eq. 20)."""
        return log_weight_opt(self.paper_f_opt)

    @property
    def tie(self):
        """Whether ``s_opt`` was chosen among tied alternatives (listed in ``alternatives``)."""
        return len(self.alternatives) > 1


#: Largest number of alternative axes :func:`combine` lists for ambiguous sense choices.
MAX_ALTERNATIVES = 8


def _best_index(log_w):
    """Lowest index among the log weights tied with the largest (the tie rule)."""
    return int(np.argmax(tied_with_best(log_w)))


def _resultant_or_fallback(S_aligned, weights, u1, determined, log_w, S):
    """Eq. (18) (plain or weighted sum), with the paper's fallbacks when the sum vanishes."""
    s = resultant_axis(S_aligned, weights)
    vanished = not s.any()
    if vanished:
        s = u1 if determined else S[:, _best_index(log_w)].copy()
    return canonical_sign(s), vanished


def _weight_order(log_w, tol):
    """Indices by decreasing weight; weights within ``tol`` (relative, in ``w``) in index order."""
    order = sorted(range(log_w.size), key=lambda k: (-log_w[k], k))
    groups, top = [], None
    for k in order:
        lw = log_w[k]
        same = groups and (
            (top == -np.inf and lw == -np.inf) or (top != -np.inf and lw >= top - tol)
        )
        if same:
            groups[-1].append(k)
        else:
            groups.append([k])
            top = lw
    return [k for g in groups for k in sorted(g)]


def _fragile_order(log_w, fragile, tol):
    """The fragile candidates in the order of :func:`_weight_order`, from the weights needed.

    The order of the whole set restricted to the fragile candidates, computed on the
    candidates whose log weight is at least the smallest finite one of a fragile candidate,
    and the fragile ones of weight zero: a candidate below that comes after every fragile one
    of nonzero weight in the scan of :func:`_weight_order` and cannot change their groups, nor
    the index order of the group of zero weights. So the pruned path needs the exact weights
    of these candidates only.
    """
    finite = fragile & np.isfinite(log_w)
    keep = fragile.copy()
    if finite.any():
        keep |= log_w >= log_w[finite].min()
    sub = np.flatnonzero(keep)
    order = sub[_weight_order(log_w[sub], tol)]
    return order[fragile[order]]


def _robust_senses(S, log_w, weights, senses, fragile, order, tol, forced=None):
    """The robust realignment (module notes): fragile senses agree with the running resultant.

    ``senses`` holds the decided senses (+-1) of the candidates that are not fragile. Returns
    the senses and the indices whose choice was ambiguous (kept as given). ``forced`` maps an
    index to the sense it must take (to list the other resolution of an ambiguous choice).
    """
    senses = senses.copy()
    w = np.ones(S.shape[1]) if weights is None else weights
    partial = (S[:, ~fragile] * (senses[~fragile] * w[~fragile])).sum(axis=1)
    ambiguous = []
    for k in order:
        if not fragile[k]:
            continue
        dot = float(partial @ S[:, k])
        if forced is not None and k in forced:
            senses[k] = forced[k]
        elif not partial.any():
            senses[k] = 1.0  # the first vector placed: its sense only sets the overall sign
        elif abs(dot) <= tol * float(np.linalg.norm(partial)):
            senses[k] = 1.0  # orthogonal to everything placed so far: keep the given sense
            ambiguous.append(int(k))
        else:
            senses[k] = 1.0 if dot > 0 else -1.0
        partial = partial + senses[k] * w[k] * S[:, k]
    return senses, ambiguous


def _restoring_alternative(B, d, log_w, S):
    """An axis that restores every case, for the guarantee.

    Returns ``(axis, name, proved_none, best_found)``: the best single-case axis when its
    weight is nonzero (all its ratios are then positive), else the max-min axis of the
    certified search when its worst ratio is positive; else ``axis`` is ``None``,
    ``proved_none`` is true when the search's certified bound on the worst ratio is zero, and
    ``best_found`` is the search's max-min axis, the best alternative it found.
    """
    k = _best_index(log_w)
    if np.isfinite(log_w[k]):
        return canonical_sign(S[:, k]), "best_single", False, None
    mm = max_min_method(B, d)
    if mm.min_f > 0:
        return mm.axis, "max_min", False, None
    proved_none = bool(mm.upper_bound is not None and mm.upper_bound <= 0)
    return None, None, proved_none, mm.axis


def combine(
    B,
    d,
    *,
    weighted=False,
    tol=TOL,
    realign_tol=REALIGN_TOL,
    guarantee=True,
    chunk_entries=CHUNK_ENTRIES,
    method="auto",
    grid=None,
):
    r"""Combine ``K`` failure cases into one backup axis, eqs. (13)-(20).

    The paper's steps, with its realignment made robust where it is fragile and the guarantee
    that the axis returned restores every case when some axis does (module notes); the
    paper's own ``s_opt`` is kept in :attr:`CombineResult.paper_s_opt`.

    .. math::

        {}^{i}\mathbf{s}_{opt} = \frac{\sum_k {}^{i}\mathbf{s}_k}{\|\sum_k {}^{i}\mathbf{s}_k\|}

    Parameters
    ----------
    B : array_like, shape (K, 3)
        Row ``g`` is ``B`` of eq. (10) for failure case ``g``.
    d : array_like, shape (K,)
        ``d[g] = |N_g^T c_j|``, so that ``f_g(s) = |B[g] . s| / d[g]``.
    weighted : bool, optional
        Use the weighted sum ``sum_k w_k s_k`` instead of eq. (18)'s plain sum (a variant for
        comparison; the paper sums the realigned unit vectors).
    tol : float, optional
        Tie tolerance of the paper's steps for ``u1`` and the sense choice (:data:`TOL`).
    realign_tol : float, optional
        Below this relative margin a sense choice is fragile
        (:data:`~ftjam.checks.REALIGN_TOL`).
    guarantee : bool, optional
        Apply the guarantee (module notes); ``False`` returns the realigned axis as it is.
    chunk_entries : int, optional
        Entries of ``G`` evaluated at once.
    method : {"auto", "full", "pruned"}, optional
        ``"full"``: every log weight from every entry of ``G`` (``K**2`` ratios; eq. 16 as
        printed). ``"pruned"``: the exact pruned path (:func:`pruned_log_weights`; about ``K``
        times the candidates within reach of the largest weight). ``"auto"``: the full path
        for ``K <= PRUNE_FROM_K``, else the pruned one. Both give the same ``s_opt``,
        ``f_opt``, ``log_w_opt``, largest ``log w``, senses, flags and reasons (module notes).
    grid : int, optional
        Divisions per cube face of the pruning cells (:func:`pruned_log_weights`); the pruned
        path's speed only.

    Returns
    -------
    CombineResult

    Raises
    ------
    ValueError
        On malformed ``B`` or ``d``, ``K = 0``, a zero row of ``B``, ``d[g] <= 0``, an
        unknown ``method`` or a bad ``grid``.

    Warns
    -----
    UserWarning
        When ``s_opt`` leaves a case unrestored and the search neither found an axis that
        restores every case nor proved that none exists.

    Examples
    --------
    The two cases of the paper's example are orthogonal to each other's optimum, so both
    weights vanish and the senses stay as given; the other choice gives the mirror axis:

    >>> r = combine([[0, -0.428, 0], [0.409, 0, -0.098]], [0.331, 0.2443])
    >>> r.degenerate, np.round(r.s_opt, 3), np.round(r.alternatives[1], 3)
    (True, array([ 0.688, -0.707, -0.165]), array([ 0.688,  0.707, -0.165]))
    """
    B, d = check_cases(B, d)
    if not (np.isfinite(tol) and 0 < tol < 1):
        raise ValueError(f"tol must be a small positive number, got {tol!r}")
    if not (np.isfinite(realign_tol) and tol <= realign_tol < 1):
        raise ValueError(f"realign_tol must lie in [tol, 1), got {realign_tol!r}")
    for name, flag in (("weighted", weighted), ("guarantee", guarantee)):
        if not isinstance(flag, bool | np.bool_):
            raise ValueError(f"{name} must be True or False, got {flag!r}")
    if method not in COMBINE_METHODS:
        raise ValueError(f"method must be one of {COMBINE_METHODS}, got {method!r}")
    K = B.shape[0]
    grid = _check_grid(grid, K)
    if method == "auto":
        method = "full" if K <= PRUNE_FROM_K else "pruned"
    S = axis_set(B)
    f = single_case_ratios(B, d)
    if method == "full":
        log_w = log_weights(B, d, S, chunk_entries)
        exact = np.ones(K, dtype=bool)
        stats = {"method": "full", "K": K, "kept": K, "pruned": 0, "terms": K * K}
        S_w = weighted_axis_set(S, log_w)
    else:
        UT, base = _kernel_inputs(B, d)
        step = _chunk_columns(K, chunk_entries)
        log_w, exact, stats = _pruned_log_weights(S, UT, base, step, grid)
        stats["kept_by_pruning"] = stats["kept"]
        S_w = weighted_axis_set(S, np.where(exact, log_w, -np.inf))
    # the SVD of S_w is that of its nonzero columns (on the pruned path, a few of K)
    live = S_w.any(axis=0)
    S_w_live = S_w[:, live] if live.any() and not live.all() else S_w
    u1, determined = principal_direction(S_w_live, tol)
    S_aligned, tied = realign_axes(S, u1, determined, tol)
    reasons = []
    if np.all(log_w == -np.inf):
        reasons.append("all weights are zero (S_w = 0), so u1 is undefined")
    elif not determined:
        reasons.append("the two largest singular values of S_w are equal, so u1 is not unique")
    elif tied.any():
        reasons.append(f"{int(tied.sum())} axis(es) orthogonal to u1 within tolerance")
    degenerate = bool(reasons)
    weights = None
    if weighted:
        top = float(log_w.max())
        weights = np.zeros_like(log_w) if top == -np.inf else np.exp(log_w - top)
        weights[~exact] = 0.0  # below exp(-PRUNE_MARGIN) / K each: see the module notes
        if not weights.any():
            weights = None
            reasons.append("weighted sum with all weights zero: fell back to the plain sum")
    paper_s_opt, vanished = _resultant_or_fallback(S_aligned, weights, u1, determined, log_w, S)
    if vanished:
        reasons.append("the realigned axes sum to zero; s_opt fell back to u1 or the best axis")

    # -- fragility of the paper's realignment, and the robust realignment ------------------
    sv = np.linalg.svd(S_w_live, compute_uv=False)
    sv = np.concatenate([sv, np.zeros(3 - sv.size)])
    gap_fragile = not determined or sv[0] - sv[1] <= realign_tol * sv[0]
    fragile = np.ones(S.shape[1], dtype=bool) if gap_fragile else np.abs(u1 @ S) <= realign_tol
    senses = np.sign(np.sum(S_aligned * S, axis=0))  # the paper's senses (+-1 per candidate)
    ambiguous, alternatives = [], [paper_s_opt]
    s_opt, S_opt_aligned = paper_s_opt, S_aligned
    if fragile.any():
        if method == "pruned":
            # the order of the fragile candidates needs their exact weights, and those of the
            # candidates that may lie among them (module notes, "Pruning")
            stats["chunks"] += _evaluate_columns(
                S, UT, base, step, log_w, exact, np.flatnonzero(fragile)
            )
            low = log_w[fragile & np.isfinite(log_w)]
            if low.size:
                among = np.flatnonzero(~exact & (log_w >= low.min()))
                stats["chunks"] += _evaluate_columns(S, UT, base, step, log_w, exact, among)
            _count_work(stats, exact)
        order = _fragile_order(log_w, fragile, realign_tol)
        senses, ambiguous = _robust_senses(S, log_w, weights, senses, fragile, order, realign_tol)
        S_opt_aligned = S * senses
        s_opt, _ = _resultant_or_fallback(S_opt_aligned, weights, u1, determined, log_w, S)
        alternatives = [s_opt]
        for k in ambiguous[:MAX_ALTERNATIVES]:
            other, _ = _robust_senses(
                S, log_w, weights, np.sign(np.sum(S_aligned * S, axis=0)), fragile, order,
                realign_tol, forced={k: -1.0},
            )  # fmt: skip
            alternatives.append(_resultant_or_fallback(S * other, weights, u1, True, log_w, S)[0])
        if gap_fragile and determined:
            reasons.append(
                "the two largest singular values of S_w are within REALIGN_TOL: u1 is fragile, "
                "the senses come from the robust realignment"
            )
        elif not gap_fragile:
            reasons.append(
                f"{int(fragile.sum())} sense choice(s) within REALIGN_TOL of u1's plane: fragile, "
                "chosen by the robust realignment"
            )
    alternatives = choose_axis(np.array(alternatives)) if len(alternatives) > 1 else [s_opt]
    alternatives = [s_opt] + [a for a in alternatives if 1.0 - abs(float(a @ s_opt)) > tol]

    # -- the guarantee ----------------------------------------------------------------------
    f_opt = optimal_ratios(B, d, s_opt)
    fallback = best_alternative = None
    restores_all = bool(np.all(f_opt > 0))
    if guarantee and not restores_all:
        axis, name, proved_none, best_found = _restoring_alternative(B, d, log_w, S)
        if axis is not None:
            lost = int(np.count_nonzero(f_opt == 0))
            reasons.append(
                f"the realigned axis restored {f_opt.size - lost} of {f_opt.size} cases; the "
                f"{name.replace('_', ' ')} axis restores every case and is returned instead"
            )
            s_opt, fallback = axis, name
            f_opt = optimal_ratios(B, d, s_opt)
            alternatives = [s_opt]
            restores_all = True
        elif proved_none:
            reasons.append("no axis restores every case (the certified search proves it)")
        else:
            best_alternative = best_found
            message = (
                "s_opt leaves a case unrestored and no axis restoring every case was found "
                "(the search's budget ran out before it could prove that none exists); the "
                "max-min axis found is carried in best_alternative"
            )
            reasons.append(message)
            warnings.warn(message, UserWarning, stacklevel=2)
    return CombineResult(
        B=B,
        d=d,
        S=S,
        f=f,
        log_w=log_w,
        S_w=S_w,
        u1=u1,
        S_aligned=S_opt_aligned,
        s_opt=s_opt,
        f_opt=f_opt,
        log_w_opt=log_weight_opt(f_opt),
        degenerate=degenerate,
        reasons=tuple(reasons),
        tied=tied,
        weighted=weighted,
        paper_S_aligned=S_aligned,
        paper_s_opt=paper_s_opt,
        singular_values=sv,
        fragile=bool(fragile.any()),
        ambiguous=tuple(ambiguous),
        alternatives=tuple(alternatives),
        fallback=fallback,
        restores_all=restores_all,
        best_alternative=best_alternative,
        method=method,
        log_w_exact=exact,
        pruning=stats,
    )
