"""The benchmark's log weights: the literal determinants of eq. (12) against the branch identity,
the two kernels of eq. (16), and the figures of ``run_bench``.

The room ``ftjam.bench._weights``.
"""

import numpy as np
import pytest

import ftjam
from ftjam.bench import (
    identity_log_weights,
    literal_ratios,
    plain_log_weights,
    run_bench,
)
from ftjam.model import default_backup_locations, example_manipulator
from ftjam.study import failure_cases, sample_poses

MODEL = example_manipulator()


@pytest.mark.parametrize("location", default_backup_locations()[:3], ids=lambda loc: loc.name)
def test_identity_and_literal_determinants_agree(location):
    poses = sample_poses(5, seed=8)
    cases = failure_cases(MODEL, poses, 1, location)
    rows, cols = np.arange(cases.K), np.arange(cases.K)
    lit = literal_ratios(MODEL, poses, cases, rows, cols)
    S = cases.B / np.linalg.norm(cases.B, axis=1, keepdims=True)
    G = ftjam.ratio_matrix(cases.B, cases.d, S.T)
    np.testing.assert_allclose(lit, G, rtol=1e-9)
    np.testing.assert_allclose(np.diag(lit), ftjam.single_case_ratios(cases.B, cases.d), rtol=1e-9)


def test_the_kernels_compute_the_log_weights():
    poses = sample_poses(37, seed=9)
    cases = failure_cases(MODEL, poses, 2)  # K = 74: not a multiple of 16
    lw = identity_log_weights(cases.B, cases.d)
    # eq. (16) from the definition of eq. (12): every entry by two determinants of J_a
    G = literal_ratios(MODEL, poses, cases, np.arange(cases.K), np.arange(cases.K))
    np.testing.assert_allclose(lw, np.log(G).sum(axis=0), rtol=1e-9)
    log_d = np.sum(np.log(cases.d))
    np.testing.assert_allclose(plain_log_weights(cases.B) - log_d, lw, rtol=1e-11)


def test_run_bench_figures():
    fig = run_bench(c_t=30, seed=1, literal_entries=40, repeat=1)
    assert fig["K"] == 60 and fig["G_entries"] == 3600
    assert fig["literal_subsample_entries"] == 40
    assert fig["max_disagreement"] <= 1e-9
    assert fig["max_disagreement"] == max(
        fig["max_disagreement_literal"], fig["max_disagreement_plain"]
    )
    for key in ("identity_seconds", "literal_seconds_extrapolated"):
        assert fig[key] > 0
    assert fig["speedup_vs_literal"] == pytest.approx(
        fig["literal_seconds_extrapolated"] / fig["identity_seconds"]
    )
    assert "scaling" not in fig and not any("floor" in key for key in fig)
