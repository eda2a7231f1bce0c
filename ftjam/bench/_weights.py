"""The log weights of eq. (16): the literal two-determinant path against the branch identity."""

from __future__ import annotations

import time

import numpy as np

from ..checks import TOL
from ..combination import log_weights
from ..failure import fault_tolerance_ratio_det
from ..model import LOCATION_A, example_manipulator
from ..screws import revolute_column
from ..study import CHUNK_COLUMNS, failure_cases, sample_poses
from ._scaling import _best_time, _relative, combine_scaling

__all__ = [
    "literal_ratios",
    "plain_log_weights",
    "identity_log_weights",
    "run_bench",
]


def literal_ratios(model, poses, cases, rows, cols, design_pose=None):
    r"""Entries ``f_{g,k}`` of ``G`` from two determinants each, eq. (12) taken literally.

    .. math::

        f_{g,k} = \mathrm{abs}\left(\frac{|{}^{i}_{-j+r}J_a|}{|J_a|}\right),\qquad
        \mathbf{c}_r = \begin{bmatrix} R_r\,\mathbf{s}_k \\ R_r\,\mathbf{s}_k\times\mathbf{p}_r
        \end{bmatrix}

    at the pose and jammed joint of case ``g``, with ``s_k = B_k / |B_k|``.

    Parameters
    ----------
    model : ParallelManipulator
    poses : array_like, shape (c_t, 6)
    cases : FailureCases
    rows, cols : sequence of int
        Cases ``g`` and candidate axes ``k``.
    design_pose : array_like, shape (6,), optional

    Returns
    -------
    numpy.ndarray, shape (len(rows), len(cols))
    """
    rows = np.asarray(rows, dtype=int)
    cols = np.asarray(cols, dtype=int)
    poses = np.asarray(poses, dtype=float)
    sub = poses[cases.pose_index[rows]]
    J = model.branch_jacobians(sub)
    loc, i = cases.location, cases.branch
    p = loc.p_r(model, sub, i)
    R = loc.R_r(model, sub, design_pose, i)
    S = cases.B[cols] / np.linalg.norm(cases.B[cols], axis=1, keepdims=True)
    out = np.empty((rows.size, cols.size))
    for a, g in enumerate(rows):
        Js = list(J[a])
        for b in range(cols.size):
            column = revolute_column(R[a] @ S[b], p[a])
            out[a, b] = fault_tolerance_ratio_det(Js, model.active, i, int(cases.joint[g]), column)
    return out


def plain_log_weights(B):
    """``sum_g log|B_g . s_k|`` with one ``log`` per entry, one column of ``G`` at a time.

    An independent formulation of the log weights (not the library's kernel, which takes one
    ``log`` per product of 16 cosines and applies the zero rule), against which the benchmark
    checks them.

    Parameters
    ----------
    B : numpy.ndarray, shape (K, 3)
        The rows ``B_g`` of the failure cases; the ``d_g`` are left out (their logs are a
        constant ``sum_g log d_g`` subtracted from every weight).

    Examples
    --------
    >>> plain_log_weights(np.array([[2.0, 0, 1.0], [1.0, 1.0, 0], [0, 1.0, 3.0]]))
    array([ 0.98704051,  0.34657359, -0.05268026])
    """
    S = B / np.linalg.norm(B, axis=1, keepdims=True)
    out = np.empty(B.shape[0])
    v = np.empty(B.shape[0])
    for k in range(B.shape[0]):
        np.dot(B, S[k], out=v)
        np.abs(v, out=v)
        np.log(v, out=v)
        out[k] = v.sum()
    return out


def identity_log_weights(B, d):
    """The library's log weights (eq. 16) with the chunking the study uses.

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10), one per case.
    d : array_like, shape (K,)
        The positive ``d_g = |N^T c_j|`` of the cases (the denominators of eq. 12).
    """
    return log_weights(B, d, chunk_entries=CHUNK_COLUMNS * B.shape[0])


def run_bench(
    c_t=10_000,
    seed=0,
    branch=0,
    location=LOCATION_A,
    literal_entries=1000,
    repeat=2,
    model=None,
    scaling=None,
    memory=True,
):
    """Time the literal and identity paths on the same cases, and optionally the combination.

    Parameters
    ----------
    c_t : int, optional
        Task poses (``K = n_ia c_t`` failure cases, ``n_ia`` active joints of the branch).
    seed : int, optional
        Seed of the poses, of the literal subsample and of :func:`combine_scaling`.
    branch : int, optional
    location : BackupLocation, optional
    literal_entries : int, optional
        Size of the literal subsample (about ``literal_entries`` entries of ``G``).
    repeat : int, optional
        The identity path is timed this many times; the best time counts.
    model : ParallelManipulator, optional
        The manipulator (the paper's example if omitted); its poses are sampled from its
        description's workspace.
    scaling : sequence of int, optional
        Numbers of cases for :func:`combine_scaling` on these cases (e.g. :data:`SCALING_K`);
        not run if omitted.
    memory : bool, optional
        Whether :func:`combine_scaling` measures the pruned path's memory in a fresh process.

    Returns
    -------
    dict
        Times in seconds, ``speedup_vs_literal``, ``max_disagreement`` (relative; the larger of
        ``max_disagreement_literal``, literal against identity entry by entry on the
        subsample, and ``max_disagreement_plain``, every ``log w_k`` against
        :func:`plain_log_weights`) and, with ``scaling``, ``scaling`` (the rows of
        :func:`combine_scaling`).
    """
    model = example_manipulator() if model is None else model
    poses = sample_poses(c_t, seed, model)
    cases = failure_cases(model, poses, branch, location)
    B, d = cases.B, cases.d
    K = cases.K
    t_identity, lw = _best_time(lambda: identity_log_weights(B, d), repeat)
    lw_plain = plain_log_weights(B)
    rng = np.random.default_rng(seed)
    n_cols = min(K, 4)
    n_rows = min(K, max(1, literal_entries // n_cols))
    rows = np.sort(rng.choice(K, size=n_rows, replace=False))
    cols = np.sort(rng.choice(K, size=n_cols, replace=False))
    t0 = time.perf_counter()
    G_lit = literal_ratios(model, poses, cases, rows, cols)
    t_lit_sub = time.perf_counter() - t0
    per_entry = t_lit_sub / G_lit.size
    t_literal = per_entry * K * K
    S = B[cols] / np.linalg.norm(B[cols], axis=1, keepdims=True)
    G_id = np.abs(B[rows] @ S.T) / d[rows, None]
    f_rows = np.linalg.norm(B[rows], axis=1) / d[rows]
    scale = np.maximum(G_id, TOL * f_rows[:, None])
    dis_literal = float(np.max(np.abs(G_lit - G_id) / scale))
    finite = np.isfinite(lw)
    dis_plain = _relative(lw[finite], lw_plain[finite] - float(np.sum(np.log(d))))
    fig = {
        "model": model.name,
        "c_t": c_t,
        "K": K,
        "G_entries": K * K,
        "seed": seed,
        "branch": branch,
        "location": location.name,
        "literal_subsample_entries": int(G_lit.size),
        "literal_seconds_per_entry": per_entry,
        "literal_seconds_extrapolated": t_literal,
        "identity_seconds": t_identity,
        "speedup_vs_literal": t_literal / t_identity,
        "max_disagreement": max(dis_literal, dis_plain),
        "max_disagreement_literal": dis_literal,
        "max_disagreement_plain": dis_plain,
    }
    if scaling is not None:
        fig["scaling"] = combine_scaling(B, d, scaling, seed, per_entry, memory)
    return fig
