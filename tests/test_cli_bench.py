"""``python -m ftjam bench``: the JSON and printed output, another model, and every bad argument
refused before any work.

The module ``ftjam.cli.bench``.
"""

import json

import pytest

import ftjam.cli.bench as bench_cli
from ftjam.cli.bench import main


def test_cli_json_keys(capsys, tmp_path):
    out_file = tmp_path / "bench.json"
    argv = ["--poses", "20", "--no-study", "--no-simulate", "--scaling", "30", "50", "--json"]
    argv += ["--kinds", "300", "--isotropic", "200"]
    assert main([*argv, "--output", str(out_file)]) == 0
    fig = json.loads(capsys.readouterr().out)
    keys = {"speedup_vs_literal", "max_disagreement", "identity_seconds"}
    keys |= {"literal_seconds_extrapolated", "K", "c_t", "scaling", "kinds", "targets_met"}
    assert keys <= set(fig)
    assert [r["K"] for r in fig["scaling"]] == [30, 50]
    assert [(r["kind"], r["K"]) for r in fig["kinds"]] == [
        ("real", 300),
        ("copies", 300),
        ("isotropic", 200),
    ]
    assert json.loads(out_file.read_text()) == fig
    # the time targets judged on the processor times too, with the machine's load beside them
    assert set(fig["targets_met_quiet"]) == set(fig["targets_met"])
    assert fig["machine"]["processors"] >= 1 and fig["machine"]["load_average"] >= 0
    argv = ["--poses", "20", "--no-study", "--no-simulate", "--scaling", "40", "--no-kinds"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "speed-up over literal" in out and "pruned" in out and "targets:" in out
    assert "targets (quiet-machine estimate):" in out and "load average" in out
    assert "three kinds of case sets" not in out
    assert "floor" not in out
    argv = ["--poses", "20", "--no-study", "--no-simulate", "--no-scaling", "--no-ik"]
    assert main([*argv, "--no-kinds"]) == 0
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
        (["--kinds", "0"], "argument --kinds: must be a positive integer, got 0"),
        (["--isotropic", "x"], "argument --isotropic: must be an integer"),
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
        "--no-kinds",
    ]
    assert main([*argv, "--json"]) == 0
    fig = json.loads(capsys.readouterr().out)
    assert fig["model"] == "6-rus" and fig["location"] == "A" and fig["K"] == 20
    assert fig["max_disagreement"] < 1e-9
