"""The poses and failure cases the checks and the baseline run on, seeded.

Reachable poses near the example pose (:func:`baseline_poses`, drawn by the checks' own sampler
with a cap on the draws) and the failure cases of a branch's active joints there
(:func:`baseline_cases`).
"""

from __future__ import annotations

import numpy as np

from ..checks import check_index
from ..failure import failure_case
from ..model import EXAMPLE_POSE, LOCATION_A, example_manipulator
from ._results import SEED

__all__ = [
    "baseline_poses",
    "baseline_cases",
]


def _sample_poses(model, n, rng, spread_deg=10.0, spread_m=0.03):
    """``n`` reachable poses near the example pose (seeded), in batches, with a cap.

    Raises
    ------
    ValueError
        If fewer than one drawn pose in :data:`MAX_DRAWS_PER_POSE` is reachable (a geometry
        whose workspace misses the example pose), instead of drawing for ever.
    """
    spread = np.array([spread_deg] * 3 + [spread_m] * 3)
    kept, drawn = [], 0
    while sum(len(k) for k in kept) < n:
        if drawn >= MAX_DRAWS_PER_POSE * n:
            raise ValueError(
                f"only {sum(len(k) for k in kept)} of {drawn} poses drawn near the example pose "
                f"are reachable by {model.name}; the checks need {n}"
            )
        batch = np.array(EXAMPLE_POSE) + rng.uniform(-spread, spread, size=(2 * n, 6))
        drawn += batch.shape[0]
        kept.append(batch[model.reachable(batch)])
    return np.concatenate(kept)[:n]


#: Poses drawn per pose wanted before :func:`_sample_poses` gives up.
MAX_DRAWS_PER_POSE = 100


def baseline_poses(n, seed=SEED, model=None):
    """``n`` seeded reachable poses within 10 deg and 0.03 m of the example pose, (n, 6).

    The first ``c`` poses of ``baseline_poses(n)`` are ``baseline_poses(c)``, so the baseline's
    case sets are nested.

    Parameters
    ----------
    n : int
        Number of poses (at least 1).
    seed : int, optional
        Seed of the sampling.
    model : ParallelManipulator, optional
        The example manipulator if omitted.
    """
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ValueError(f"n must be a positive integer number of poses, got {n!r}")
    model = example_manipulator() if model is None else model
    return _sample_poses(model, n, np.random.default_rng(seed))


def baseline_cases(poses, branch=0, location=LOCATION_A, model=None):
    """The failure cases ``(B, d)`` of the active joints of ``branch`` at ``poses``.

    Two cases per pose (the paper's joints 1 and 3) for the example manipulator, backup at
    ``location`` (location A by default).

    Parameters
    ----------
    poses : array_like, shape (c_t, 6)
        Task poses of the example manipulator (degrees, metres).
    branch : int, optional
        0-based branch whose active joints fail.
    location : BackupLocation, optional
        Where the backup joint sits.
    model : ParallelManipulator, optional
        The example manipulator if omitted.

    Returns
    -------
    B : numpy.ndarray, shape (2 c_t, 3)
    d : numpy.ndarray, shape (2 c_t,)
    """
    model = example_manipulator() if model is None else model
    branch = check_index(branch, model.n_branches, "branch")
    poses = np.atleast_2d(np.asarray(poses, dtype=float))
    B, d = [], []
    for pose in poses:
        J = model.branch_jacobians(pose)[branch]
        p = location.p_r(model, pose, branch)
        R = location.R_r(model, pose, branch=branch)
        for j in model.active[branch]:
            b, dj = failure_case(J, j, p, R)
            B.append(b)
            d.append(dj)
    return np.array(B), np.array(d)
