"""Tests of ftjam.verify._suite: every check passes, a failing check fails, the command's output."""

from __future__ import annotations

import io
import json
import math
from contextlib import redirect_stdout
from unittest import mock

import pytest

import ftjam.cli.verify as verify_cli
from ftjam import verify as V
from ftjam.cli import main as cli_main
from ftjam.verify import _results as VR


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
        return VR._numeric("always wrong", "12", [1.0], 1e-9, "")

    monkeypatch.setattr(V, "CHECKS", (V.check_column_identity, failing))
    monkeypatch.setattr(V, "CATALOGUE_CHECKS", ())
    assert _run([]) == 1
    out = capsys.readouterr().out
    assert "FAIL" in out and "1 of 2 checks passed" in out
