"""The timed lines of the benchmark: the jam simulation with its animation, and the comparison of
the methods.

The room ``ftjam.bench._timings``.
"""

import re

import pytest

from ftjam.bench import run_comparison, simulate_timing, targets_met
from ftjam.cli.bench import main
from ftjam.model import LOCATION_A


def test_the_jam_simulation_benchmark_line(capsys):
    fig = simulate_timing("gough-stewart", n_instants=30, frames=5)
    assert fig["simulate_location"] == "base_out" and fig["simulate_followed"] == 30
    assert fig["animation_frames"] == 5 and 0 < fig["animation_bytes"] < 5_000_000
    assert fig["simulate_seconds"] > 0 and fig["animation_seconds"] > 0
    assert fig["animation_cpu_seconds"] > 0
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
    argv = ["--poses", "20", "--no-study", "--no-ik", "--no-scaling", "--no-kinds"]
    argv += ["--no-scale-studies", "--instants", "12"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert re.search(
        r"jam simulation, gough-stewart \(backup at base_out\): 12 path instants in "
        r"[0-9.]+ s .*12 followed; animation of 12 frames in [0-9.]+ s",
        out,
    )
    with pytest.raises(SystemExit) as exc:
        main(["--poses", "20", "--instants", "1"])  # refused before any benchmark runs
    assert exc.value.code == 2
    assert "argument --instants: a path needs at least 2 instants, got 1" in capsys.readouterr().err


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
