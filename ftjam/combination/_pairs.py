r"""Two backups over many poses: the pair of axes that maximizes the product of the pair ratios.

Two jams of one branch, two backups at fixed locations, ``P`` poses: at pose ``p`` the ratio of
the pair is ``f_p(s1, s2) = |s1^T M_p s2| / d_p`` (:func:`ftjam.failure.jam_pair_matrix`), and
the objective of eq. (16) for the pair is

.. math::

    \log w(\mathbf{s}_1, \mathbf{s}_2) = \sum_p \log\frac{|\mathbf{s}_1^{T} M_p \mathbf{s}_2|}{d_p}.

For a fixed ``s1`` it is the single-backup problem in ``s2`` with the rows ``M_p^T s1`` and the
denominators ``d_p``, so eqs. (13)-(20) (:func:`~ftjam.combination.combine`) apply to ``s2``, and
symmetrically to ``s1`` for a fixed ``s2``. :func:`combine_pair` alternates the two
(each step keeps the better of the combination's ``s_opt`` and a local ascent of ``log w``
from it and from the current axis, :func:`ftjam.maxmin.refine_log_weight`, so that ``log w``
never decreases), and bounds the whole problem by branch and bound over pairs of geodesic
triangles of the two hemispheres (every axis up to sense).

The bound over a pair of caps
-----------------------------
Write ``s_b = (c_b + t_b) / |c_b + t_b|`` with ``t_b`` in the plane tangent at the cap's centre
``c_b``, ``|t_b| <= tau_b = tan rho_b``. With ``A = M_p / d_p``,

.. math::

    (\mathbf{c}_1 + \mathbf{t}_1)^{T} A (\mathbf{c}_2 + \mathbf{t}_2)
    = a + \mathbf{g}_1\cdot\mathbf{t}_1 + \mathbf{g}_2\cdot\mathbf{t}_2
    + \mathbf{t}_1^{T} A \mathbf{t}_2,\qquad a = \mathbf{c}_1^{T} A \mathbf{c}_2,\
    \mathbf{g}_1 = A\mathbf{c}_2,\ \mathbf{g}_2 = A^{T}\mathbf{c}_1,

and ``|c_b + t_b| >= 1``, so ``log f_p <= log(|a + g_1 . t_1 + g_2 . t_2| + e)`` with
``e = tau_1 tau_2 sigma_1(A)``. Where the affine part keeps its sign over the caps
(``|g_1| tau_1 + |g_2| tau_2 < |a|``, tangent parts) this is the logarithm of a positive affine
function, concave, below its tangent plane at ``t = 0``; summed over the poses,

.. math::

    \log w \le \sum_p \log(|a_p| + e_p) + \mathbf{G}_1\cdot\mathbf{t}_1
    + \mathbf{G}_2\cdot\mathbf{t}_2 - \frac{n}{2}\log(1 + |\mathbf{t}_1|^2)
    - \frac{n}{2}\log(1 + |\mathbf{t}_2|^2),\qquad
    \mathbf{G}_b = \sum_p \frac{\pm\mathbf{g}_{b,p}}{|a_p| + e_p},

where the last two terms are the ``-log|c_b + t_b|`` of the ``n`` poses bounded through
``(c_1 + t_1)^T A (c_2 + t_2)``. A pose whose affine part may vanish on the caps contributes the
constant ``min(log(|a| + |g_1| tau_1 + |g_2| tau_2 + e), log sigma_1(A))`` and no gradient (it
counts in ``n`` when the first term is the smaller: the second bounds ``|s_1^T A s_2|`` itself).
The maximum over ``|t_b| <= tau_b`` separates: ``max_r |G_b| r - (n / 2) log(1 + r^2)`` on
``[0, tau_b]``, in closed form (the smaller root of ``|G| r^2 - n r + |G| = 0`` when it lies in
the interval, else ``tau_b``). Near a smooth maximum this exceeds the maximum over the caps by
about ``|G_b|^2 / (2 n)``, second order, so the branch and bound closes its gap in few
subdivisions. A relative slack of ``1e-12`` covers the rounding of the sums.

What is certified
-----------------
``bound`` is an upper bound of ``log w`` over **all** pairs of unit axes (in exact arithmetic;
the slack covers the rounding): no pair of axes at these two locations does better. ``log_w``
is the value at the pair returned, computed exactly (with the zero rule), so the true maximum
lies in ``[log_w, bound]``; ``certified`` says whether the gap closed to ``gap_tol``. The
alternation with eqs. (13)-(20) is a heuristic that finds good pairs fast; the certificate is
the branch and bound's alone. A search that hits ``max_cells`` first returns its bound with
``certified`` false.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from ..checks import TOL, canonical_sign, check_array, check_count
from ..maxmin import hemisphere_triangles, refine_log_weight, subdivide_triangles, triangle_caps
from ._combine import combine

__all__ = ["PairCombination", "combine_pair", "pair_log_weight"]

#: Entries (pairs of caps times poses) of one block of the bounds.
_ENTRIES = 1 << 16


@dataclass(frozen=True, eq=False)
class PairCombination:
    """The result of :func:`combine_pair`.

    Parameters
    ----------
    s1, s2 : numpy.ndarray, shape (3,)
        The two backup axes (unit, canonical senses of :func:`~ftjam.checks.canonical_sign`).
    log_w : float
        ``sum_p log(|s1^T M_p s2| / d_p)`` at the pair (``-inf`` if some ratio is zero by the
        zero rule).
    bound : float
        A certified upper bound of ``log w`` over every pair of unit axes (module notes).
    certified : bool
        Whether ``bound - log_w <= gap_tol`` (relative to ``max(1, |log_w|)``), or the bound is
        ``-inf`` (no pair restores every pose).
    f : numpy.ndarray, shape (P,)
        The pair's ratio at each pose.
    alternations : int
        Steps of the alternation (each a fixed ``s1`` or a fixed ``s2``) that improved ``log w``.
    details : dict
        The search's statistics: ``rounds``, ``cells`` (pairs of caps bounded), ``open_cells``.
    """

    s1: np.ndarray
    s2: np.ndarray
    log_w: float
    bound: float
    certified: bool
    f: np.ndarray
    alternations: int
    details: dict

    @property
    def gap(self):
        """``bound - log_w`` (``0`` when both are ``-inf``)."""
        if self.bound == -np.inf:
            return 0.0
        return float(self.bound - self.log_w)

    @property
    def restores_all(self):
        """Whether every pose's ratio is nonzero at the pair."""
        return bool(np.all(self.f > 0))


def _check_pair_cases(M, d):
    M = check_array(M, "M", shape=(None, 3, 3))
    if M.shape[0] == 0:
        raise ValueError("M must hold at least one pose, got shape (0, 3, 3)")
    d = check_array(d, "d", shape=(M.shape[0],))
    if np.any(d <= 0):
        raise ValueError("d must be positive at every pose (|det(N^T C_j)| of a regular branch)")
    return M, d


def _values(A, sig, S1, S2):
    """``log w`` at pairs of unit axes (Q, 3) on the scaled ``A`` (P, 3, 3), the zero rule."""
    x = np.abs(np.einsum("qi,pij,qj->qp", S1, A, S2))
    with np.errstate(divide="ignore"):
        v = np.log(x).sum(axis=1)
    v[(x <= TOL * sig).any(axis=1)] = -np.inf
    return v


def _ratios(A, sig, s1, s2):
    x = np.abs(np.einsum("i,pij,j->p", s1, A, s2))
    x[x <= TOL * sig] = 0.0
    return x


def _tangent(g, c):
    return g - np.einsum("qpi,qi->qp", g, c)[:, :, None] * c[:, None, :]


def _radial_gain(g, tau, n):
    """``max over 0 <= r <= tau`` of ``g r - (n / 2) log(1 + r^2)`` (module notes)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        disc = np.sqrt(np.maximum(n * n - 4.0 * g * g, 0.0))
        r_star = np.where(g > 0, (n - disc) / (2.0 * np.where(g > 0, g, 1.0)), 0.0)
    r = np.where((n >= 2.0 * g) & (r_star <= tau), r_star, tau)
    return g * r - 0.5 * n * np.log1p(r * r)


def _bounds(A, sig, C1, r1, C2, r2):
    """Values at the centres and certified upper bounds of ``log w`` over pairs of caps."""
    t1, t2 = np.tan(r1)[:, None], np.tan(r2)[:, None]
    P, Q = A.shape[0], C1.shape[0]
    g1 = (C2 @ A.reshape(P * 3, 3).T).reshape(Q, P, 3)  # A_p c2
    g2 = (C1 @ A.transpose(1, 0, 2).reshape(3, P * 3)).reshape(Q, P, 3)  # A_p^T c1
    a = np.einsum("qpi,qi->qp", g1, C1)
    g1, g2 = _tangent(g1, C1), _tangent(g2, C2)
    n1, n2 = np.linalg.norm(g1, axis=2), np.linalg.norm(g2, axis=2)
    e = t1 * t2 * sig[None, :]
    absa = np.abs(a)
    near = n1 * t1 + n2 * t2 >= absa
    with np.errstate(divide="ignore", invalid="ignore"):
        far_term = np.log(absa + e)
        q_term = np.log(absa + n1 * t1 + n2 * t2 + e)
        sig_term = np.broadcast_to(np.log(sig)[None, :], q_term.shape)
        # a near pose bounded through q keeps its share of -log|c + t| (module notes)
        by_q = ~near | (q_term <= sig_term)
        term = np.where(near, np.minimum(q_term, sig_term), far_term)
        w = np.where(near, 0.0, np.sign(a) / (absa + e))
        G1 = np.linalg.norm(np.einsum("qp,qpi->qi", w, g1), axis=1)
        G2 = np.linalg.norm(np.einsum("qp,qpi->qi", w, g2), axis=1)
        total = term.sum(axis=1)
        finite = np.isfinite(term)
        slack = 1e-12 * (np.where(finite, np.abs(term), 0.0).sum(axis=1) + 1.0)
        n_q = by_q.sum(axis=1).astype(float)
        upper = total + _radial_gain(G1, t1[:, 0], n_q) + _radial_gain(G2, t2[:, 0], n_q)
        upper = upper + slack
        value = np.log(absa).sum(axis=1)
    value[(absa <= TOL * sig).any(axis=1)] = -np.inf
    upper[np.isnan(upper)] = -np.inf  # -inf + finite gradient terms of a pose of zero M
    return value, upper


def _improve(A, sig, s_fixed, s_free, side):
    """The best free axis for a fixed one: eqs. (13)-(20) and a local ascent (never worse)."""
    rows = np.einsum("i,pij->pj", s_fixed, A) if side == 2 else np.einsum("pij,j->pi", A, s_fixed)
    norms = np.linalg.norm(rows, axis=1)
    if np.any(norms <= TOL * sig):  # a pose this fixed axis cannot restore: no free axis can
        return s_free, -np.inf
    ones = np.ones(rows.shape[0])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        s_paper = combine(rows, ones, guarantee=False).s_opt
    best_s, best_v = s_free, -np.inf
    for start in (s_free, s_paper):
        s, v = refine_log_weight(rows, ones, start)
        if v > best_v:
            best_s, best_v = np.asarray(s, dtype=float), float(v)
    return best_s, best_v


def _better(v, value):
    """Whether ``v`` improves on ``value`` by more than the tie tolerance."""
    if not np.isfinite(value):
        return bool(np.isfinite(v))
    return bool(v > value + TOL * max(1.0, abs(value)))


def _chunked_bounds(A, sig, C1, r1, C2, r2):
    """:func:`_bounds` a block of pairs at a time (``Q x P`` entries of a few arrays)."""
    step = max(1, _ENTRIES // A.shape[0])
    parts = [
        _bounds(A, sig, C1[q : q + step], r1[q : q + step], C2[q : q + step], r2[q : q + step])
        for q in range(0, C1.shape[0], step)
    ]
    return np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts])


def _alternate(A, sig, s1, s2, value, max_steps):
    """Alternate fixed ``s1`` / fixed ``s2`` from a pair while ``log w`` improves."""
    steps = 0
    for k in range(max_steps):
        side = 2 if k % 2 == 0 else 1
        if side == 2:
            cand, v = _improve(A, sig, s1, s2, 2)
            new = (s1, cand)
        else:
            cand, v = _improve(A, sig, s2, s1, 1)
            new = (cand, s2)
        v = float(_values(A, sig, new[0][None], new[1][None])[0])
        if not _better(v, value):
            if k > 0:
                break
            continue
        s1, s2, value = new[0], new[1], v
        steps += 1
    return s1, s2, value, steps


def _tangent_basis(s):
    """Two unit vectors orthogonal to ``s`` and to each other, shape (3, 2)."""
    k = int(np.argmin(np.abs(s)))
    e = np.zeros(3)
    e[k] = 1.0
    u = np.cross(s, e)
    u /= np.linalg.norm(u)
    return np.column_stack([u, np.cross(s, u)])


def _newton_pair(A, sig, s1, s2, value, max_iter=60):
    """Joint Riemannian Newton ascent of ``log w`` on the two spheres from a pair (never worse).

    ``log w`` is homogeneous of degree ``P`` in each axis, so on each sphere the Riemannian
    Hessian is the projected one minus ``P`` times the identity (as in
    :func:`ftjam.maxmin.refine_log_weight`); the cross block is projected only. Where the
    4 x 4 Hessian is not negative definite its eigenvalues are replaced by minus their
    magnitudes (an ascent direction), and a backtracking line search keeps every step an
    improvement.
    """
    if not np.isfinite(value):
        return s1, s2, value
    P = A.shape[0]
    for _ in range(max_iter):
        g1 = A @ s2  # (P, 3): A_p s2
        g2 = s1 @ A  # (P, 3): A_p^T s1
        x = g1 @ s1
        w = 1.0 / x
        E1, E2 = _tangent_basis(s1), _tangent_basis(s2)
        grad = np.concatenate([E1.T @ (w @ g1), E2.T @ (w @ g2)])
        scale = float(np.abs(w) @ (np.linalg.norm(g1, axis=1) + np.linalg.norm(g2, axis=1))) + P
        if np.linalg.norm(grad) <= 1e-14 * scale:
            break
        H = np.empty((4, 4))
        H[:2, :2] = -(E1.T @ (g1 * (w * w)[:, None]).T @ g1 @ E1) - P * np.eye(2)
        H[2:, 2:] = -(E2.T @ (g2 * (w * w)[:, None]).T @ g2 @ E2) - P * np.eye(2)
        cross = np.einsum("p,pij->ij", w, A) - (g1 * (w * w)[:, None]).T @ g2
        H[:2, 2:] = E1.T @ cross @ E2
        H[2:, :2] = H[:2, 2:].T
        lam, V = np.linalg.eigh(H)
        lam = -np.maximum(np.abs(lam), 1e-12 * scale)
        step = V @ ((V.T @ grad) / -lam)
        alpha, improved = 1.0, False
        while alpha > 1e-12:
            c1 = s1 + alpha * (E1 @ step[:2])
            c2 = s2 + alpha * (E2 @ step[2:])
            c1, c2 = c1 / np.linalg.norm(c1), c2 / np.linalg.norm(c2)
            v = float(_values(A, sig, c1[None], c2[None])[0])
            if v > value:
                s1, s2, value, improved = c1, c2, v, True
                break
            alpha /= 2.0
        if not improved:
            break
    return s1, s2, value


def pair_log_weight(M, d, s1, s2):
    r"""``log w(s1, s2) = sum_p log(|s1^T M_p s2| / d_p)`` at one pair of axes, the zero rule.

    .. math::

        \log w(\mathbf{s}_1, \mathbf{s}_2) = \sum_p
        \log\frac{|\mathbf{s}_1^{T} M_p \mathbf{s}_2|}{d_p}

    Parameters
    ----------
    M : array_like, shape (P, 3, 3)
        :func:`ftjam.failure.jam_pair_matrix` at each pose.
    d : array_like, shape (P,)
        ``|det(N^T C_j)|`` at each pose, positive.
    s1, s2 : array_like, shape (3,)
        The axes (normalized here).

    Returns
    -------
    float
        ``-inf`` when some ratio is zero within ``TOL`` of ``sigma_1(M_p) / d_p``.

    Examples
    --------
    >>> M = np.stack([np.diag([2.0, 1.0, 0.0]), np.eye(3)])
    >>> round(pair_log_weight(M, [1.0, 1.0], [1, 0, 0], [1, 0, 0]), 9)  # log(2 * 1)
    0.693147181
    """
    M, d = _check_pair_cases(M, d)
    A = M / d[:, None, None]
    sig = np.linalg.norm(A, ord=2, axis=(1, 2))
    s = []
    for name, v in (("s1", s1), ("s2", s2)):
        v = check_array(v, name, shape=(3,))
        n = float(np.linalg.norm(v))
        if n == 0.0:
            raise ValueError(f"{name} must be a nonzero axis")
        s.append(v / n)
    return float(_values(A, sig, s[0][None], s[1][None])[0])


def combine_pair(M, d, *, gap_tol=1e-5, level=1, max_cells=400_000, max_alternations=20):
    r"""The pair of backup axes of two jams that maximizes the product of the ratios over poses.

    .. math::

        \max_{|\mathbf{s}_1| = |\mathbf{s}_2| = 1}\ \sum_p
        \log\frac{|\mathbf{s}_1^{T} M_p \mathbf{s}_2|}{d_p}

    eqs. (13)-(20) for a pair: alternately for ``s2`` (rows ``M_p^T s1``) and ``s1`` (rows
    ``M_p s2``), with a branch and bound over pairs of hemisphere triangles that certifies an
    upper bound (the bound over a pair of caps is derived in the notes of this room,
    ``ftjam.combination._pairs``). For one pose the maximum is
    :func:`ftjam.failure.optimal_backup_pair`'s closed form.

    Parameters
    ----------
    M : array_like, shape (P, 3, 3)
        :func:`ftjam.failure.jam_pair_matrix` (or :func:`ftjam.failure.batched_pair_cases`) at
        each pose; backup 1 replaces the first jammed joint.
    d : array_like, shape (P,)
        ``|det(N^T C_j)|`` at each pose, positive.
    gap_tol : float, optional
        The search stops when the bound is within ``gap_tol * max(1, |log w|)`` of the best
        pair's ``log w``.
    level : int, optional
        Subdivisions of the icosahedron for the first triangles of each hemisphere.
    max_cells : int, optional
        Largest number of pairs of caps bounded; a search that reaches it stops uncertified.
    max_alternations : int, optional
        Largest number of steps of each alternation.

    Returns
    -------
    PairCombination

    Raises
    ------
    ValueError
        On malformed ``M`` or ``d`` (``d`` must be positive) or bad options.

    Notes
    -----
    What is certified: ``bound`` is an upper bound of ``log w`` over every pair of unit axes
    (in exact arithmetic, a relative slack of ``1e-12`` covering the rounding), and ``log_w``
    is the exact value at the pair returned, so the true maximum lies in ``[log_w, bound]``.
    The alternation with eqs. (13)-(20) and the joint Newton ascent that follows it only find
    good pairs; they certify nothing. When ``certified`` is false (the search reached
    ``max_cells``) the pair is the best found and the bound still holds. Mirror-image optima
    (two pairs of equal ``log w``) are not told apart: one of them is returned.

    Examples
    --------
    >>> M = np.stack([np.diag([2.0, 1.0, 0.0]), np.diag([1.0, 3.0, 0.0])])
    >>> r = combine_pair(M, [1.0, 1.0])
    >>> r.certified, round(float(np.exp(r.log_w)), 6)  # max of (1 + u)(3 - 2u), u = 1/4
    (True, 3.125)
    """
    M, d = _check_pair_cases(M, d)
    if not (np.isfinite(gap_tol) and 0 < gap_tol < 1):
        raise ValueError(f"gap_tol must be a small positive number, got {gap_tol!r}")
    if isinstance(level, bool) or not isinstance(level, int) or not 0 <= level <= 4:
        raise ValueError(f"level must be an integer in 0..4, got {level!r}")
    max_cells = check_count(max_cells, "max_cells")
    max_alternations = check_count(max_alternations, "max_alternations")
    A = M / d[:, None, None]
    sig = np.linalg.norm(A, ord=2, axis=(1, 2))
    T = hemisphere_triangles(level)
    n = T.shape[0]
    T1 = np.repeat(T, n, axis=0)
    T2 = np.tile(T, (n, 1, 1))
    best_s1, best_s2, best = np.array([0.0, 0.0, 1.0]), np.array([0.0, 0.0, 1.0]), -np.inf
    steps, cells, rounds = 0, 0, 0
    upper = np.inf
    while True:
        C1, r1 = triangle_caps(T1)
        C2, r2 = triangle_caps(T2)
        value, ub = _chunked_bounds(A, sig, C1, r1, C2, r2)
        cells += T1.shape[0]
        rounds += 1
        m = int(np.argmax(value))
        if rounds == 1 or _better(float(value[m]), best):
            s1, s2, v, k = _alternate(A, sig, C1[m], C2[m], float(value[m]), max_alternations)
            s1, s2, v = _newton_pair(A, sig, s1, s2, v)
            steps += k
            if rounds == 1 or _better(v, best):
                best_s1, best_s2, best = s1, s2, v
        keep = ub > best
        T1, T2, r1, r2, ub = T1[keep], T2[keep], r1[keep], r2[keep], ub[keep]
        upper = float(ub.max()) if ub.size else best
        tol = gap_tol * max(abs(best), 1.0) if np.isfinite(best) else 0.0
        if not ub.size or upper - best <= tol or upper == -np.inf:
            break
        if cells + 4 * T1.shape[0] > max_cells:
            break
        first = r1 >= r2  # split the wider side of each pair in four
        K1, K2 = subdivide_triangles(T1[first]), subdivide_triangles(T2[~first])
        T1 = np.concatenate([K1, np.repeat(T1[~first], 4, axis=0)])
        T2 = np.concatenate([np.repeat(T2[first], 4, axis=0), K2])
    bound = max(upper, best)
    tol = gap_tol * max(abs(best), 1.0) if np.isfinite(best) else 0.0
    certified = bool(bound == -np.inf or bound - best <= tol)
    s1, s2 = (
        canonical_sign(best_s1 / np.linalg.norm(best_s1)),
        canonical_sign(best_s2 / np.linalg.norm(best_s2)),
    )
    details = {"rounds": rounds, "cells": cells, "open_cells": int(T1.shape[0])}
    return PairCombination(
        s1=s1,
        s2=s2,
        log_w=float(best),
        bound=float(bound),
        certified=certified,
        f=_ratios(A, sig, s1, s2),
        alternations=steps,
        details=details,
    )
