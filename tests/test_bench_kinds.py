"""Three kinds of case sets side by side: real cases, turned copies, isotropic rows.

The room ``ftjam.bench._kinds``.
"""

import numpy as np
import pytest

from ftjam.bench import kind_cases, kinds_table, scaled_cases
from ftjam.model import example_manipulator
from ftjam.study import failure_cases, sample_poses


def test_the_real_cases_are_those_of_a_study_of_half_as_many_poses():
    B, d = kind_cases("real", 41, seed=2)
    cases = failure_cases(example_manipulator(), sample_poses(21, seed=2), 0)
    # the same poses and cases (to the rounding of a batched inverse kinematics)
    np.testing.assert_allclose(B, cases.B[:41], rtol=0, atol=1e-12)
    np.testing.assert_allclose(d, cases.d[:41], rtol=1e-12)


def test_the_copies_start_with_real_cases_and_the_isotropic_rows_are_unit():
    B, d = kind_cases("copies", 50, seed=1, sample=10)
    cases = failure_cases(example_manipulator(), sample_poses(10, seed=1), 0)
    want = scaled_cases(cases.B, cases.d, 50, seed=1)
    np.testing.assert_allclose(B, want[0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(d, want[1], rtol=1e-12)
    B, d = kind_cases("isotropic", 200, seed=1)
    np.testing.assert_allclose(np.linalg.norm(B, axis=1), 1.0)
    assert np.all(d == 1.0) and abs(B.mean(axis=0)).max() < 0.2
    with pytest.raises(ValueError, match="kind must be one of"):
        kind_cases("clustered", 10)


def test_the_kinds_table_reports_what_each_set_kept():
    rows = kinds_table(K_values=[2000], isotropic_K=[300], seed=0)
    assert [(r["kind"], r["K"]) for r in rows] == [
        ("real", 2000),
        ("copies", 2000),
        ("isotropic", 300),
    ]
    for r in rows:
        assert 1 <= r["kept_by_pruning"] <= r["kept"] <= r["K"]
        assert r["terms"] >= r["kept"] * r["K"]
        assert r["terms_fraction"] == pytest.approx(r["terms"] / r["K"] ** 2)
        assert r["ns_per_term"] == pytest.approx(1e9 * r["seconds"] / r["terms"])
        assert r["cpu_seconds"] > 0
    real, _, isotropic = rows
    # the isotropic rows are the worst case: nearly every candidate is within the margin
    assert isotropic["kept"] > 0.9 * isotropic["K"] and real["kept"] < 0.5 * real["K"]
