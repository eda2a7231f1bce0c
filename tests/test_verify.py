"""Tests of ftjam.verify: every check passes, a failing check fails, the command's output."""

from __future__ import annotations

import io
import json
import math
from contextlib import redirect_stdout
from unittest import mock

import numpy as np
import pytest

import ftjam.cli.verify as verify_cli
from ftjam import verify as V
from ftjam.cli import main as cli_main


@pytest.fixture(scope="module")
def command():
    """``python -m ftjam verify-derivations``, run once (the test command's only run of it).

    Returns the exit code, the printed table and the results the command computed.
    """
    computed = []

    def recording(checks=None):
        computed.extend(V.run_checks(checks))
        return computed

    out = io.StringIO()
    with mock.patch.object(verify_cli, "run_checks", recording), redirect_stdout(out):
        code = cli_main(["verify-derivations"])
    return code, out.getvalue(), computed


@pytest.fixture(scope="module")
def results(command):
    computed = command[2]
    checks = V.CHECKS + V.CATALOGUE_CHECKS  # the command runs the catalogue check last
    assert len(computed) == len(checks)
    return {check.__name__: r for check, r in zip(checks, computed, strict=True)}


def test_the_command_passes_and_prints_one_line_per_check(command):
    code, text, computed = command
    assert code == 0
    assert text.splitlines()[-1] == f"{len(computed)} of {len(computed)} checks passed"
    for r in computed:
        assert r.name in text


@pytest.mark.parametrize("name", [c.__name__ for c in V.CHECKS + V.CATALOGUE_CHECKS])
def test_every_check_passes(results, name):
    r = results[name]
    assert r.passed, f"{r.name}: error {r.max_abs_error} > {r.tolerance} ({r.detail})"
    assert r.max_abs_error <= r.tolerance
    assert r.equation and r.detail


def test_symbolic_checks_have_zero_error(results):
    symbolic = [r for r in results.values() if r.tolerance == 0.0]
    assert len(symbolic) >= 5
    assert all(r.max_abs_error == 0.0 for r in symbolic)


def test_numeric_check_fails_above_its_tolerance():
    r = V._numeric("x", "5", [0.0, 2e-9], 1e-9, "")
    assert not r.passed and r.max_abs_error == 2e-9
    assert not V._numeric("x", "5", [], 1e-9, "").passed


def test_symbolic_check_fails_on_a_nonzero_residual():
    import sympy as sp

    x = sp.Symbol("x", real=True)
    r = V._symbolic("x", "5", [sp.Matrix([(x + 1) ** 2 - x**2 - 1 - 1e-3 * x])], [x], "")
    assert not r.passed and r.max_abs_error > 0
    assert V._symbolic("x", "5", [sp.Matrix([(x + 1) ** 2 - x**2 - 2 * x - 1])], [x], "").passed
    assert not V._symbolic("x", "5", [sp.zeros(1, 1)], [x], "", proved=False).passed


def test_a_crashing_check_is_a_failed_check():
    def broken():
        raise RuntimeError("boom")

    (r,) = V.run_checks([broken])
    assert not r.passed and "boom" in r.detail and math.isinf(r.max_abs_error)
    assert r.to_json()["max_abs_error"] is None


def test_format_table_lists_every_check(results):
    text = V.format_table(list(results.values()))
    lines = text.splitlines()
    assert len(lines) == len(results) + 2
    assert lines[-1] == f"{len(results)} of {len(results)} checks passed"
    assert all(line.rstrip().endswith("pass") for line in lines[1:-1])


def _run(argv):
    return cli_main(["verify-derivations", *argv])


def test_command_json_keys_and_exit_code(monkeypatch, capsys):
    monkeypatch.setattr(V, "CHECKS", (V.check_column_identity, V.check_column_numeric))
    monkeypatch.setattr(V, "CATALOGUE_CHECKS", ())
    assert _run(["--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [set(d) for d in data] == [{"name", "equation", "max_abs_error", "passed"}] * 2
    assert all(d["passed"] for d in data)


def test_command_exits_1_when_a_check_fails(monkeypatch, capsys):
    def failing():
        return V._numeric("always wrong", "12", [1.0], 1e-9, "")

    monkeypatch.setattr(V, "CHECKS", (V.check_column_identity, failing))
    monkeypatch.setattr(V, "CATALOGUE_CHECKS", ())
    assert _run([]) == 1
    out = capsys.readouterr().out
    assert "FAIL" in out and "1 of 2 checks passed" in out


def test_baseline_poses_are_nested_and_reachable():
    from ftjam.model import example_manipulator

    P5 = V.baseline_poses(5)
    assert np.array_equal(V.baseline_poses(2), P5[:2])
    assert example_manipulator().reachable(P5).all()
    B, d = V.baseline_cases(P5[:3])
    assert B.shape == (6, 3) and d.shape == (6,) and (d > 0).all()


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: V.baseline_poses(0), "n must be a positive integer"),
        (lambda: V.baseline_cases(V.baseline_poses(1), branch=3), "branch = 3 is out of range"),
        (lambda: V.run_baseline(max_poses=0), "max_poses must be a positive integer"),
    ],
)
def test_baseline_error_paths(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_baseline_command_one_pose(tmp_path, capsys):
    out = tmp_path / "baseline.json"
    assert _run(["--baseline", "--max-poses", "1", "--timeout", "120", "--output", str(out)]) == 0
    text = capsys.readouterr().out
    assert text.splitlines()[0].split()[:3] == ["poses", "K", "status"]
    doc = json.loads(out.read_text())
    (row,) = doc["rows"]
    assert row["status"] == "ok" and row["cases"] == 2
    assert abs(row["lagrange_log_w"] - row["algebraic_log_w"]) <= 1e-5
    assert doc["command"].startswith("python -m ftjam verify-derivations --baseline")


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--max-poses", "0"], "argument --max-poses: must be a positive integer, got 0"),
        (["--timeout", "0"], "argument --timeout: must be a positive number, got 0"),
        (["--timeout", "nan"], "argument --timeout: must be a positive number, got nan"),
        (["--seed", "-1"], "argument --seed: must be a non-negative integer (a seed), got -1"),
        (["--output", "/nonexistent-folder/b.json"], "argument --output: cannot write"),
    ],
)
def test_baseline_command_rejects_bad_options(capsys, argv, message):
    with pytest.raises(SystemExit) as exc:
        _run(["--baseline", *argv])
    assert exc.value.code == 2
    assert message in capsys.readouterr().err


def test_stored_baseline_has_the_required_pose_counts():
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "notebooks" / "data" / "lagrange_baseline.json"
    doc = json.loads(path.read_text())
    rows = {r["poses"]: r for r in doc["rows"]}
    assert {1, 2, 3, 5} <= set(rows)
    assert all(r["status"] in ("ok", "timeout", "failed") for r in rows.values())
    assert all(r["lagrange_seconds"] >= 0 and r["algebraic_seconds"] >= 0 for r in rows.values())
    assert "verify-derivations --baseline" in doc["command"]


def test_the_lagrange_numeric_check_catches_a_wrong_maximizer(monkeypatch):
    """The minimizer -B/|B| satisfies the Lagrange conditions too; the brute force rejects it,
    even when the library's eq. (11) is wrong the same way."""
    import dataclasses

    right = V.sym.lagrange_single_case()
    wrong = dataclasses.replace(right, maximizer=-right.maximizer, maximum=-right.maximum)
    monkeypatch.setattr(V.sym, "lagrange_single_case", lambda: wrong)
    library = V.optimal_backup_axis
    monkeypatch.setattr(V, "optimal_backup_axis", lambda N, p: -library(N, p))
    r = V.check_lagrange_single_numeric(n=5, grid=2000)
    assert not r.passed and r.max_abs_error > 0.1


def test_pose_sampling_of_the_checks_gives_up_on_an_unreachable_geometry():
    """The checks' pose sampler has a cap: a model that reaches no pose near the example pose
    raises a ValueError instead of drawing for ever."""
    calls = []

    class Unreachable:
        name = "unreachable"

        def reachable(self, poses):
            calls.append(len(poses))
            assert len(calls) < 1000, "the sampler has no cap"
            return np.zeros(len(poses), dtype=bool)

    with pytest.raises(ValueError, match="reachable by unreachable"):
        V._sample_poses(Unreachable(), 3, np.random.default_rng(0))
    assert sum(calls) <= V.MAX_DRAWS_PER_POSE * 3
