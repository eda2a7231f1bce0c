"""The pruned combination on three kinds of case sets side by side: real, copies, isotropic."""

from __future__ import annotations

import time

import numpy as np

from ..checks import check_count, check_seed
from ..combination import combine
from ..study import CHUNK_COLUMNS, failure_cases, sample_poses
from ._scaling import scaled_cases
from ._targets import ISOTROPIC_K, KINDS_K, SET_KINDS

__all__ = [
    "kind_cases",
    "kinds_table",
]


def kind_cases(kind, K, seed=0, model=None, branch=0, location=None, sample=None):
    """``K`` failure cases of one kind, for :func:`kinds_table`.

    ``"real"``
        The cases of ``ceil(K / n_ia)`` sampled poses of the model (``n_ia`` active joints of
        the branch), the first ``K`` of them: what a study of that many poses combines.
    ``"copies"``
        :func:`~ftjam.bench.scaled_cases` of the real cases of ``sample`` poses: the sampled
        cases, then copies of them turned by about a degree (the benchmark's set before the
        real one).
    ``"isotropic"``
        Rows drawn uniformly on the sphere with ``d = 1``: no direction is preferred, nearly
        every weight is within the pruning margin of the largest, and the pruned path costs
        about what the full one does (the worst case, reported, not a target).

    Parameters
    ----------
    kind : {"real", "copies", "isotropic"}
    K : int
    seed : int, optional
        Seed of the poses, the copies' turns or the rows.
    model : ParallelManipulator, optional
        The paper's example if omitted.
    branch : int, optional
    location : BackupLocation, optional
        The model's first backup location if omitted.
    sample : int, optional
        Poses of the copies' sampled cases (``min(K, 20000)`` cases' worth if omitted, as
        many as the benchmark's default ``c_t``: up to that size the copies are the real set).

    Returns
    -------
    B : numpy.ndarray, shape (K, 3)
    d : numpy.ndarray, shape (K,)

    Examples
    --------
    >>> B, d = kind_cases("isotropic", 5, seed=1)
    >>> B.shape, bool(np.allclose(np.linalg.norm(B, axis=1), 1.0)), d.tolist()
    ((5, 3), True, [1.0, 1.0, 1.0, 1.0, 1.0])
    """
    from ..model import example_manipulator

    if kind not in SET_KINDS:
        raise ValueError(f"kind must be one of {SET_KINDS}, got {kind!r}")
    K = check_count(K, "K")
    seed = check_seed(seed)
    if kind == "isotropic":
        rng = np.random.default_rng(seed)
        B = rng.normal(size=(K, 3))
        return B / np.linalg.norm(B, axis=1, keepdims=True), np.ones(K)
    model = example_manipulator() if model is None else model
    location = model.backup_locations[0] if location is None else location
    n_ia = len(model.active[branch])
    c_t = (
        -(-K // n_ia)
        if kind == "real"
        else check_count(sample or -(-min(K, 20_000) // n_ia), "sample")
    )
    cases = failure_cases(model, sample_poses(c_t, seed, model), branch, location)
    if kind == "real":
        return cases.B[:K], cases.d[:K]
    return scaled_cases(cases.B, cases.d, K, seed)


def kinds_table(K_values=KINDS_K, isotropic_K=ISOTROPIC_K, seed=0, model=None, branch=0,
                location=None, cases=None):  # fmt: skip
    """Time the pruned path of :func:`~ftjam.combination.combine` on each kind of case set.

    For each ``K`` of ``K_values``, the ``"real"`` and ``"copies"`` sets of
    :func:`kind_cases`, and for each of ``isotropic_K`` the ``"isotropic"`` set, are combined
    with the study's chunking (``method="pruned"``); the pruning's counts do not depend on
    the machine or its load, the times do.

    Parameters
    ----------
    K_values : sequence of int, optional
    isotropic_K : sequence of int, optional
    seed : int, optional
    model, branch, location : optional
        The cases' manipulator, branch and backup location (:func:`kind_cases`).
    cases : dict, optional
        ``{("real", K): (B, d), ...}``: sets already built (e.g. the real cases of a large
        sample), used instead of building them.

    Returns
    -------
    list of dict
        One row per set: ``kind``, ``K``, ``seconds`` (wall time), ``cpu_seconds`` (the
        processor time of this process: the combination runs in it alone), ``kept``
        (candidates evaluated exactly), ``kept_by_pruning``, ``fragile``, ``terms`` (ratios
        evaluated, bounds included), ``terms_fraction`` (over ``K**2``) and ``ns_per_term``.
    """
    jobs = [(kind, K) for K in K_values for kind in ("real", "copies")]
    jobs += [("isotropic", K) for K in isotropic_K]
    rows = []
    for kind, K in jobs:
        K = check_count(K, "K_values")
        given = (cases or {}).get((kind, K))
        B, d = given if given is not None else kind_cases(kind, K, seed, model, branch, location)
        t0, c0 = time.perf_counter(), time.process_time()
        r = combine(B, d, method="pruned", chunk_entries=CHUNK_COLUMNS * K)
        seconds, cpu = time.perf_counter() - t0, time.process_time() - c0
        stats = r.pruning
        rows.append(
            {
                "kind": kind,
                "K": K,
                "seconds": seconds,
                "cpu_seconds": cpu,
                "kept": stats["kept"],
                "kept_by_pruning": stats["kept_by_pruning"],
                "fragile": bool(r.fragile),
                "terms": stats["terms"],
                "terms_fraction": stats["terms"] / K**2,
                "ns_per_term": 1e9 * seconds / stats["terms"],
            }
        )
    return rows
