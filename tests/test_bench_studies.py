"""Studies in a process of their own: time and memory, the studies at scale and their targets,
another model's study against the example's, the default location.

The room ``ftjam.bench._studies``.
"""

import pytest

import ftjam
from ftjam.bench import (
    TARGETS,
    default_location,
    model_study_figures,
    run_bench,
    run_study_process,
    scale_studies,
    targets_met,
)
from ftjam.model import example_manipulator

MODEL = example_manipulator()


def test_the_studies_at_scale_run_every_model_and_location_and_have_targets(monkeypatch):
    calls = []

    def fake(c_t, seed, locations, model=None):
        calls.append((c_t, seed, locations, model))
        return {"study_seconds": 10.0 * len(calls), "study_peak_memory_mb": 500.0}

    monkeypatch.setattr(ftjam.bench._studies, "run_study_process", fake)
    rows = scale_studies(c_t=30, seed=2)
    example = ftjam.example_manipulator()
    assert calls == [
        (30, 2, ("base_out",), "gough-stewart"),
        (30, 2, tuple(loc.name for loc in example.backup_locations), "paper-3rrrs"),
    ]
    assert [r["target"] for r in rows] == ["scale_study_seconds", "example_scale_study_seconds"]
    base = {"speedup_vs_literal": 1e4, "max_disagreement": 0.0}
    met = targets_met({**base, "scale_studies": rows})
    assert met["scale_study_seconds"] and met["example_scale_study_seconds"]
    assert met["scale_study_peak_memory_mb"]
    rows[0]["study_seconds"] = TARGETS["scale_study_seconds"] + 1.0
    rows[1]["study_peak_memory_mb"] = TARGETS["scale_study_peak_memory_mb"] + 1.0
    met = targets_met({**base, "scale_studies": rows})
    assert not met["scale_study_seconds"] and met["example_scale_study_seconds"]
    assert not met["scale_study_peak_memory_mb"]


def test_the_study_process_reports_time_and_memory():
    fig = run_study_process(c_t=10, seed=0)
    assert fig["study_branches"] == [0, 1, 2] and fig["study_locations"] == ["A"]
    assert fig["study_seconds"] > 0 and 10 < fig["study_peak_memory_mb"] < 1024
    assert fig["study_timing"]["total"] <= fig["study_seconds"]
    # processor time (the study's process and its workers'), over the processors, and the load
    assert fig["study_cpu_seconds"] > 0 and fig["study_cores"] >= 1
    assert fig["study_quiet_seconds"] == pytest.approx(
        fig["study_cpu_seconds"] / fig["study_cores"]
    )
    assert len(fig["study_load_average"]) == 2 and min(fig["study_load_average"]) >= 0
    # the pruning statistics of every (branch, location) pair, from the study's JSON
    pairs = fig["study_pairs"]
    assert [(p["branch"], p["location"]) for p in pairs] == [(0, "A"), (1, "A"), (2, "A")]
    for p in pairs:
        assert p["method"] == "full" and p["kept"] == p["kept_by_pruning"] == p["candidates"]
        assert p["terms"] == p["candidates"] ** 2 and p["seconds"] > 0
        assert isinstance(p["fragile"], bool)
    assert set(fig["study_branch_seconds"]) == {"0", "1", "2"}
    assert sum(fig["study_branch_seconds"].values()) == pytest.approx(
        sum(p["seconds"] for p in pairs)
    )
    assert fig["study_branch_spread"] >= 1.0


def test_the_model_study_is_compared_per_case_with_the_example():
    fig = model_study_figures("gough-stewart", c_t=12, seed=0)
    assert fig["study_model"] == "gough-stewart" and fig["study_locations"] == ["base_out"]
    assert fig["study_branches"] == list(range(6))
    assert fig["study_cases"] == 6 * fig["study_poses_studied"]  # one active leg per branch
    assert fig["study_seconds_per_case"] == pytest.approx(fig["study_seconds"] / fig["study_cases"])
    assert fig["cost_per_case_vs_example"] == pytest.approx(
        fig["study_seconds_per_case"] / fig["example_study_seconds_per_case"]
    )
    assert fig["example_study_cases"] <= 3 * 2 * 12
    assert set(targets_met({**fig, **run_bench(c_t=12, literal_entries=8, repeat=1)})) >= {
        "study_seconds",
        "cost_per_case_vs_example",
    }


def test_the_default_location_restores_every_case():
    gs = ftjam.builtin_manipulator("gough-stewart")
    assert default_location(MODEL) == "A"
    assert default_location(gs) == "base_out"  # A, at the universal joint, is on the leg's line
