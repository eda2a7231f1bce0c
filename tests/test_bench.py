import json
import re

import numpy as np
import pytest

import ftjam
import ftjam.cli.bench as bench_cli
from ftjam.bench import (
    FULL_MEASURED_K,
    TARGETS,
    combine_scaling,
    default_location,
    identity_log_weights,
    literal_ratios,
    model_study_figures,
    plain_log_weights,
    run_bench,
    run_comparison,
    run_study_process,
    scale_studies,
    scaled_cases,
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


def test_the_combination_targets_apply_at_a_million_cases():
    row = {
        "K": 10**6,
        "pruned_seconds": 61.0,
        "pruned_peak_memory_mb": 900.0,
        "max_disagreement": 0.0,
        "same_decisions": True,
    }
    met = targets_met({"speedup_vs_literal": 1e4, "max_disagreement": 0.0, "scaling": [row]})
    assert not met["combine_seconds"] and met["combine_peak_memory_mb"]
    assert met["pruned_max_disagreement"]
    row["bounds_hold"] = False
    assert not targets_met({"speedup_vs_literal": 1e4, "max_disagreement": 0.0, "scaling": [row]})[
        "pruned_max_disagreement"
    ]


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


def test_cli_json_keys(capsys, tmp_path):
    out_file = tmp_path / "bench.json"
    argv = ["--poses", "20", "--no-study", "--no-simulate", "--scaling", "30", "50", "--json"]
    assert main([*argv, "--output", str(out_file)]) == 0
    fig = json.loads(capsys.readouterr().out)
    keys = {"speedup_vs_literal", "max_disagreement", "identity_seconds"}
    keys |= {"literal_seconds_extrapolated", "K", "c_t", "scaling", "targets_met"}
    assert keys <= set(fig)
    assert [r["K"] for r in fig["scaling"]] == [30, 50]
    assert json.loads(out_file.read_text()) == fig
    assert main(["--poses", "20", "--no-study", "--no-simulate", "--scaling", "40"]) == 0
    out = capsys.readouterr().out
    assert "speed-up over literal" in out and "pruned" in out and "targets:" in out
    assert "floor" not in out
    assert main(["--poses", "20", "--no-study", "--no-simulate", "--no-scaling", "--no-ik"]) == 0
    assert "targets" not in capsys.readouterr().out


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
        (["--scaling", "0"], "argument --scaling: must be a positive integer, got 0"),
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
    argv = [
        "--model",
        "6-rus",
        "--poses",
        "20",
        "--no-study",
        "--no-ik",
        "--no-scaling",
        "--no-simulate",
    ]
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
