"""Shared fixtures and hypothesis strategies: random parallel manipulators built from screws."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

import ftjam

settings.register_profile(
    "ftjam",
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
    derandomize=True,
)
settings.load_profile("ftjam")

#: Largest condition number of a random branch or J_a accepted by the property tests.
MAX_COND = 1e4


def random_unit(rng, n=3):
    """A uniformly random unit vector of R^n."""
    v = rng.normal(size=n)
    return v / np.linalg.norm(v)


def random_branch(rng, P=None, kind="revolute"):
    """A random branch Jacobian (6, 6).

    ``kind="revolute"``: six revolute joints, random unit axes through random points;
    ``kind="twist"``: six random unit twists (general screws, any pitch).
    """
    if kind == "twist":
        return np.column_stack([random_unit(rng, 6) for _ in range(6)])
    P = np.zeros(3) if P is None else np.asarray(P, float)
    axes = np.array([random_unit(rng) for _ in range(6)])
    points = rng.uniform(-1.0, 1.0, size=(6, 3))
    return ftjam.branch_jacobian(axes, points, P)


def random_active_sets(rng, n_branches):
    """Random active joints: six in all, spread over the branches (at least one each)."""
    counts = np.ones(n_branches, dtype=int)
    for _ in range(6 - n_branches):
        counts[rng.integers(n_branches)] += 1
    return [sorted(rng.choice(6, size=c, replace=False).tolist()) for c in counts]


def random_manipulator(seed, n_branches=3, kind="revolute"):
    """A random well-conditioned manipulator (branch_jacobians, active), or None."""
    rng = np.random.default_rng(seed)
    Js = [random_branch(rng, kind=kind) for _ in range(n_branches)]
    active = random_active_sets(rng, n_branches)
    if max(np.linalg.cond(J) for J in Js) > MAX_COND:
        return None
    try:
        Ja = ftjam.parallel_jacobian(Js, active)
    except ValueError:
        return None
    if np.linalg.cond(Ja) > MAX_COND:
        return None
    return Js, active


seeds = st.integers(min_value=0, max_value=2**32 - 1)
branch_counts = st.sampled_from([2, 3, 6])
branch_kinds = st.sampled_from(["revolute", "twist"])


@pytest.fixture
def rng():
    """A seeded generator for tests that need a few random numbers."""
    return np.random.default_rng(12345)
