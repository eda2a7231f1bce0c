"""The combination at scale: the scaled copies of sampled cases, and the full and pruned paths
measured with their agreement.

The room ``ftjam.bench._scaling``.
"""

import numpy as np
import pytest

from ftjam.bench import (
    FULL_MEASURED_K,
    combine_scaling,
    scaled_cases,
    targets_met,
)
from ftjam.model import example_manipulator
from ftjam.study import failure_cases, sample_poses

MODEL = example_manipulator()


def test_scaled_cases_start_with_the_sampled_ones():
    cases = failure_cases(MODEL, sample_poses(10, seed=2), 0)
    B, d = scaled_cases(cases.B, cases.d, 75, seed=3)
    assert B.shape == (75, 3) and d.shape == (75,)
    np.testing.assert_array_equal(B[:20], cases.B)
    np.testing.assert_array_equal(d[:20], cases.d)
    # each copy turns every row a little (norms kept) and scales its d by about 1
    copies = B[20:60].reshape(2, 20, 3)
    np.testing.assert_allclose(
        np.linalg.norm(copies, axis=2), np.linalg.norm(cases.B, axis=1)[None].repeat(2, 0)
    )
    cos = np.sum(copies * cases.B, axis=2) / np.linalg.norm(cases.B, axis=1) ** 2
    assert np.all(cos > np.cos(np.radians(10))) and np.all(cos < 1.0)
    assert np.all(np.abs(np.log(d[20:] / np.tile(cases.d, 3)[:55])) < 0.1)
    np.testing.assert_array_equal(scaled_cases(cases.B, cases.d, 75, seed=3)[0], B)


def test_combine_scaling_measures_both_paths_and_their_agreement():
    cases = failure_cases(MODEL, sample_poses(300, seed=5), 0)
    K_values = (400, FULL_MEASURED_K + 1000)
    rows = combine_scaling(cases.B, cases.d, K_values, seed=1, literal_seconds_per_entry=1e-4)
    small, big = rows
    assert [r["K"] for r in rows] == list(K_values)
    assert (small["sampled"], big["sampled"]) == (400, cases.K)
    assert small["full_measured"] and not big["full_measured"]
    assert small["max_disagreement"] <= 1e-12 and small["same_decisions"]
    assert big["bounds_hold"] and big["sample_disagreement"] <= 1e-12
    assert big["top_disagreement"] <= 1e-12
    for r in rows:
        assert r["literal_seconds_extrapolated"] == pytest.approx(1e-4 * r["K"] ** 2)
        assert r["speedup_vs_full"] == pytest.approx(r["full_seconds"] / r["pruned_seconds"])
        assert r["kept"] + r["pruned"] == r["K"] and r["terms"] >= r["kept"] * r["K"]
        assert r["terms_fraction"] == pytest.approx(r["terms"] / r["K"] ** 2)
        assert 10 < r["pruned_memory_before_mb"] <= r["pruned_peak_memory_mb"] < 1024
    assert big["kept"] < 0.01 * big["K"]  # realistic cases: almost every candidate is dropped
    met = targets_met({"speedup_vs_literal": 1e4, "max_disagreement": 0.0, "scaling": rows})
    assert met == {
        "speedup_vs_literal": True,
        "max_disagreement": True,
        "pruned_max_disagreement": True,
    }
    with pytest.raises(ValueError, match="K_values must be a positive integer"):
        combine_scaling(cases.B, cases.d, [0], memory=False)
