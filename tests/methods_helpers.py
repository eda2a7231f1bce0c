"""Shared helpers of the tests of the certified searches (ftjam.maxmin) and the methods."""

import numpy as np

from conftest import failure_cases

#: A small search budget: the bounds stay certified, the gaps may stay wider.
SEARCH = {"level": 3, "max_entries": 10**6}


def seeded_cases(seed, K=None):
    rng = np.random.default_rng(seed)
    K = int(rng.integers(1, 25)) if K is None else K
    B = rng.normal(size=(K, 3)) * rng.uniform(0.2, 2.0, size=(K, 1))
    d = rng.uniform(0.2, 2.0, size=K)
    return B, d, rng


def random_directions(rng, n):
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


methods_cases = failure_cases(min_K=1, max_K=24)
