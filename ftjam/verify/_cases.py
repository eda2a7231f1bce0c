"""The poses and failure cases the checks and the baseline run on, seeded.

Reachable poses near the example pose (:func:`baseline_poses`, drawn by the package's one
sampler, :func:`ftjam.kinematics.sample_reachable`) and the failure cases of a branch's active
joints there (:func:`baseline_cases`).
"""

from __future__ import annotations

import numpy as np

from ..checks import check_index
from ..failure import failure_case
from ..kinematics import sample_reachable
from ..model import EXAMPLE_POSE, LOCATION_A, example_manipulator
from ._results import SEED

__all__ = [
    "baseline_poses",
    "baseline_cases",
]


def _sample_poses(model, n, seed, spread_deg=10.0, spread_m=0.03):
    """``n`` reachable poses near the example pose, seeded: the package's one sampler.

    The box ``EXAMPLE_POSE +- (spread_deg, spread_m)`` drawn by
    :func:`ftjam.kinematics.sample_reachable`, which gives up (a :class:`ValueError`) when
    fewer than one pose in :data:`~ftjam.kinematics.DRAWS_PER_REACHABLE` is reachable (a
    geometry whose workspace misses the example pose) instead of drawing for ever.
    """
    spread = np.array([spread_deg] * 3 + [spread_m] * 3)
    low, high = np.subtract(EXAMPLE_POSE, spread), np.add(EXAMPLE_POSE, spread)
    try:
        return sample_reachable(model, low, high, n, seed)
    except ValueError as err:
        raise ValueError(
            f"the checks need {n} poses near the example pose reachable by {model.name}: {err}"
        ) from None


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
    return _sample_poses(model, n, seed)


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
