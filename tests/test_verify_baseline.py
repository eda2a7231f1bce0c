"""Tests of ftjam.verify._baseline: the Ref. [4] baseline, its command and its stored run."""

from __future__ import annotations

import json

import pytest

from ftjam import verify as V
from ftjam.cli import main as cli_main


def _run(argv):
    return cli_main(["verify-derivations", *argv])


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
