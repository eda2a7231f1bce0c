"""The log weights of eq. (16): the axis set, the ratios and the one kernel of both paths."""

from __future__ import annotations

import numpy as np

from ..checks import (
    TOL,
    check_array,
    check_cases,
)
from ..failure import zero_ratio

__all__ = [
    "axis_set",
    "single_case_ratios",
    "ratio_matrix",
    "log_weights",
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
    cos[zero_ratio(cos, 1.0)] = 0.0  # the one zero rule, on unit rows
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
_BLOCK_CASES = 16384

#: Candidates per block of :func:`_log_weight_columns`: ``16 x 16384`` cosines (2 MB) stay in
#: the processor cache through the kernel's passes, with few passes of the interpreter per
#: entry (measured at ``K = 10**5`` on a 2-core machine, when the cosines were a BLAS product:
#: 0.7 ns per entry, alone or beside a second process doing the same; 1 ns alone and 1.25 ns
#: beside another with ``16 x 4096``; 4 MB blocks fall to 2-5 ns beside another; the sum
#: without the BLAS of :func:`_cosines` costs about 0.4 ns more per entry than a one-thread
#: BLAS, and starts no threads). Speed only (rows do not interact).
_BLOCK_CANDIDATES = 16

#: A group product ``|prod|`` at or below this may hide a zero ratio (``|cos| <= TOL``); only
#: the groups with such a product are searched for one. Every ``|cos|`` is at
#: most ``1 + 4e-16``, so a group holding a ``|cos| <= TOL`` has ``|prod| <= TOL (1 + 1e-14)``;
#: the factor 2 leaves room for any rounding. Speed only: the search decides.
_ZERO_SUSPECT = 2.0 * TOL


def _cosines(c, U, out):
    """``c @ U`` for candidate rows ``c`` ``(r, 3)`` and unit columns ``U`` ``(3, n)``, in ``out``.

    ``c_0 u_0 + c_1 u_1 + c_2 u_2`` left to right, element by element (``numpy.einsum``, not the
    BLAS): the same value of an entry whichever rows and columns are computed with it, and no
    BLAS threads (a threaded matrix product of this shape ran 15 times slower per entry on a
    loaded 2-core machine, and slower still in worker processes that each start their own).
    """
    return np.einsum("ij,jk->ik", c, U, out=out)


#: Upper bound of what one case can add to a sum ``sum_g log|cos|`` (every computed ``|cos|``
#: is at most ``1 + 4e-16``): the remaining cases of a partial sum add at most this each.
_TERM_CEILING = 1e-15


def _partial_slack(partial, K):
    """What the rounding of the kernel's sums can add to a partial sum ``partial`` of ``K`` cases.

    The blocks' sums and their running total round by at most ``2**-53`` each, relative to
    the totals, over at most ``K / _BLOCK_CASES + 1`` blocks of pairwise sums: a relative
    ``4e-16`` per block (64 more for the pairwise sums) covers them many times over.
    """
    return 4e-16 * (K / _BLOCK_CASES + 64.0) * (np.abs(partial) + K)


def _log_weight_rows(cols, UT, out, zero, stop=None, done=None):
    """``sum_g log|cos(s_g, s)|`` of the candidates ``cols`` (``(m, 3)``) into ``out``/``zero``.

    Blocks of :data:`_BLOCK_CANDIDATES` candidates by :data:`_BLOCK_CASES` cases: the cosines
    (:func:`_cosines`), their products by groups of :data:`_GROUP` (signed: ``|prod|`` is the
    product of the ``|cos|`` to the last bit), one ``log`` per group and a sum per block; the
    blocks of a candidate are added in order. A candidate with a group product at or below
    :data:`_ZERO_SUSPECT` in a block has that block's suspect groups searched for a ``|cos|
    <= TOL``.

    With ``stop`` (a number), a candidate is left after a block when a zero ratio was found
    (its sum is then ``-inf`` whatever follows; ``zero`` is set) or when its partial sum, with
    the most the remaining cases and the rounding can add (:data:`_TERM_CEILING`,
    :func:`_partial_slack`), lies below ``stop``: ``out`` then holds that upper bound of its
    sum and ``done`` (a boolean array, set to True on entry) is set to False. The sums that
    run to the end are the same sequence of operations with or without ``stop``. Returns the
    number of cosines evaluated.
    """
    K = UT.shape[1]
    m = cols.shape[0]
    buf = np.empty((_BLOCK_CANDIDATES, _BLOCK_CASES))
    terms = 0
    with np.errstate(divide="ignore", invalid="ignore"):
        for r0 in range(0, m, _BLOCK_CANDIDATES):
            live = np.arange(r0, min(m, r0 + _BLOCK_CANDIDATES))
            for b0 in range(0, K, _BLOCK_CASES):
                n = min(_BLOCK_CASES, K - b0)
                r = live.size
                cos = _cosines(cols[live], UT[:, b0 : b0 + n], buf[:r, :n])
                terms += r * n
                nG = n - n % _GROUP
                prod = np.multiply.reduce(cos[:, :nG].reshape(r, _GROUP, nG // _GROUP), axis=1)
                np.abs(prod, out=prod)
                block = np.log(prod).sum(axis=1)
                if nG < n:
                    rest = np.abs(cos[:, nG:])
                    block += np.log(rest).sum(axis=1)
                out[live] += block
                suspect = prod <= _ZERO_SUSPECT
                if suspect.any() or (nG < n and (rest <= _ZERO_SUSPECT).any()):
                    zero[live] |= _has_zero_ratio(cos, prod, suspect, nG)
                if stop is None:
                    continue
                left = K - b0 - n
                if not left:
                    break
                total = out[live]
                upper = total + left * _TERM_CEILING + _partial_slack(total, K)
                leave = zero[live] | (upper < stop)
                if leave.any():
                    gone = live[leave & ~zero[live]]
                    out[gone] = upper[leave & ~zero[live]]
                    done[gone] = False
                    live = live[~leave]
                    if not live.size:
                        break
    return terms


def _has_zero_ratio(cos, prod, suspect, nG):
    """Which rows of a block of cosines hold a zero ratio (``|cos| <= TOL``, the zero rule).

    Only the groups whose product is suspect (:data:`_ZERO_SUSPECT`) and the cases left over
    after the last whole group are searched: a group without a zero has a product above it.
    """
    r = cos.shape[0]
    rows, groups = np.nonzero(suspect)
    found = np.zeros(r, dtype=bool)
    if rows.size:
        members = cos[:, :nG].reshape(r, _GROUP, nG // _GROUP)[rows, :, groups]
        hit = zero_ratio(np.abs(members).min(axis=1), 1.0)
        found[rows[hit]] = True
    if nG < cos.shape[1]:
        found |= zero_ratio(np.abs(cos[:, nG:]).min(axis=1), 1.0)
    return found


def _log_weight_columns(cols, UT, base, stop=None):
    """``log w`` of the candidates ``cols`` (rows, ``(m, 3)``): the one kernel of eq. (16).

    ``sum_g log|cos(s_g, s)| + base``, one ``log`` per product of :data:`_GROUP` cosines, a
    candidate with ``|cos| <= TOL`` somewhere set to ``-inf``, over blocks of
    :data:`_BLOCK_CASES` cases (:func:`_log_weight_rows`). Both paths of :func:`combine` call
    it: a candidate's value is the same computation whichever path, batch or block of
    candidates asks for it.

    With ``stop`` (a log weight), a candidate whose sum is found below ``stop`` before its
    last block is left there: returns ``(log_w, done, terms)``, where ``log_w`` is exact where
    ``done`` and an upper bound below ``stop`` elsewhere, and ``terms`` counts the cosines
    evaluated. Without, returns ``log_w``.
    """
    m = cols.shape[0]
    total = np.zeros(m)
    zero = np.zeros(m, dtype=bool)
    done = np.ones(m, dtype=bool)
    terms = _log_weight_rows(cols, UT, total, zero, None if stop is None else stop - base, done)
    total += base
    total[zero] = -np.inf
    if stop is None:
        return total
    return total, done, terms
