import json
import re

import numpy as np
import pytest

import ftjam
import ftjam.cli.bench as bench_cli
from ftjam.bench import (
    default_location,
    floor_log_weights,
    identity_log_weights,
    literal_ratios,
    model_study_figures,
    plain_log_weights,
    run_bench,
    run_comparison,
    run_study_process,
    simulate_timing,
    targets_met,
)
from ftjam.cli.bench import main
from ftjam.model import LOCATION_A, default_backup_locations, example_manipulator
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
    np.testing.assert_allclose(floor_log_weights(cases.B) - log_d, lw, rtol=1e-11)
    np.testing.assert_allclose(plain_log_weights(cases.B) - log_d, lw, rtol=1e-11)


def test_run_bench_figures():
    fig = run_bench(c_t=30, seed=1, literal_entries=40, repeat=1)
    assert fig["K"] == 60 and fig["G_entries"] == 3600
    assert fig["literal_subsample_entries"] == 40
    assert fig["max_disagreement"] <= 1e-9
    assert fig["max_disagreement"] == max(
        fig["max_disagreement_literal"], fig["max_disagreement_floor"]
    )
    for key in ("identity_seconds", "floor_seconds", "literal_seconds_extrapolated"):
        assert fig[key] > 0
    assert fig["speedup_vs_literal"] == pytest.approx(
        fig["literal_seconds_extrapolated"] / fig["identity_seconds"]
    )
    assert fig["ratio_to_floor"] == pytest.approx(fig["identity_seconds"] / fig["floor_seconds"])


def test_cli_json_keys(capsys, tmp_path):
    out_file = tmp_path / "bench.json"
    argv = ["--poses", "20", "--no-study", "--no-simulate"]
    assert main([*argv, "--json", "--output", str(out_file)]) == 0
    fig = json.loads(capsys.readouterr().out)
    keys = {"speedup_vs_literal", "ratio_to_floor", "max_disagreement", "identity_seconds"}
    keys |= {"floor_seconds", "literal_seconds_extrapolated", "K", "c_t"}
    assert keys <= set(fig)
    assert json.loads(out_file.read_text()) == fig
    assert main(["--poses", "20", "--no-study", "--no-simulate"]) == 0
    assert "speed-up over literal" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--poses", "0"], "argument --poses: must be a positive integer, got 0"),
        (["--seed", "-3"], "argument --seed: must be a non-negative integer (a seed), got -3"),
        (["--seed", "x"], "argument --seed: must be an integer, got 'x'"),
        (["--location", "Z"], "argument --location: 'Z' is not a backup location of paper-3rrrs"),
        (["--model", "delta"], "argument --model: 'delta' is neither a manipulator"),
        (["--output", "/nonexistent-folder/x.json"], "argument --output: cannot write"),
        (["--output", "."], "argument --output: '.' is a directory, not a file"),
    ],
)
def test_cli_refuses_bad_arguments_before_any_work(capsys, monkeypatch, argv, message):
    def no_work(*args, **kwargs):
        raise AssertionError("the benchmark started despite a bad argument")

    monkeypatch.setattr(bench_cli, "run_bench", no_work)
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    assert message in capsys.readouterr().err


def test_the_jam_simulation_benchmark_line(capsys):
    fig = simulate_timing("gough-stewart", n_instants=30, frames=5)
    assert fig["simulate_location"] == "base_out" and fig["simulate_followed"] == 30
    assert fig["animation_frames"] == 5 and 0 < fig["animation_bytes"] < 5_000_000
    assert fig["simulate_seconds"] > 0 and fig["animation_seconds"] > 0
    met = targets_met(
        {
            **fig,
            "study_seconds": 1.0,
            "study_peak_memory_mb": 1.0,
            "ratio_to_floor": 1.0,
            "speedup_vs_literal": 1e4,
            "max_disagreement": 0,
        }
    )
    assert set(met) >= {"simulate_seconds", "animation_seconds"}
    argv = ["--poses", "20", "--no-study", "--no-ik", "--instants", "12"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert re.search(
        r"jam simulation, gough-stewart \(backup at base_out\): 12 path instants in "
        r"[0-9.]+ s .*12 followed; animation of 12 frames in [0-9.]+ s",
        out,
    )
    with pytest.raises(SystemExit) as exc:
        main(["--poses", "20", "--no-study", "--no-ik", "--instants", "1"])
    assert exc.value.code == 2
    assert "argument --instants: a path needs at least 2 instants, got 1" in capsys.readouterr().err


def test_the_study_process_reports_time_and_memory():
    fig = run_study_process(c_t=10, seed=0)
    assert fig["study_branches"] == [0, 1, 2] and fig["study_locations"] == ["A"]
    assert fig["study_seconds"] > 0 and 10 < fig["study_peak_memory_mb"] < 1024
    assert fig["study_timing"]["total"] <= fig["study_seconds"]


def test_comparison_rows():
    rows = run_comparison((1, 3), seed=0, location=LOCATION_A, lagrange_timeout=None)
    assert {(r["c_t"], r["method"]) for r in rows} == {
        (c, m)
        for c in (1, 3)
        for m in ("paper", "robust", "weighted", "best_single", "global_max", "max_min", "lagrange")
    }
    for r in rows:
        if r["method"] == "lagrange":
            assert r["status"] == "not attempted"
        else:
            assert r["status"] == "ok" and r["K"] == 2 * r["c_t"] and len(r["axis"]) == 3
    top = {r["c_t"]: r for r in rows if r["method"] == "global_max"}
    for r in rows:
        if r["status"] == "ok":
            assert r["log_w"] <= top[r["c_t"]]["upper_bound"]


def test_bench_on_another_model(capsys):
    argv = ["--model", "6-rus", "--poses", "20", "--no-study", "--no-ik", "--no-simulate"]
    assert main([*argv, "--json"]) == 0
    fig = json.loads(capsys.readouterr().out)
    assert fig["model"] == "6-rus" and fig["location"] == "A" and fig["K"] == 20
    assert fig["max_disagreement"] < 1e-9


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
