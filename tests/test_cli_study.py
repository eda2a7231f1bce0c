"""``python -m ftjam study``: the JSON and printed output, poses and description files, nearly
singular poses, every catalogue model, and every bad argument refused before any work.

The module ``ftjam.cli.study``.
"""

import json
import re

import numpy as np
import pytest
from study_helpers import (
    MODEL,
    _nearly_singular_pose,
    description_toml,
    hexaglide_description,
    poses_fixture,  # noqa: F401 (the fixture ``poses``)
)

import ftjam
import ftjam.cli.study as study_cli
from ftjam.cli import main as cli_main
from ftjam.study import (
    POSE_COLUMNS,
    run_study,
    sample_poses,
    study_memory,
)


def _csv_row(pose):
    return ",".join(repr(float(x)) for x in pose)


def test_cli_json_keys(capsys):
    assert cli_main(["study", "--poses", "4", "--seed", "2", "--locations", "A", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["c_t"] == 4 and out["seed"] == 2
    assert [(r["branch"], r["location"]) for r in out["results"]] == [(0, "A"), (1, "A"), (2, "A")]
    for r in out["results"]:
        assert {"s_opt", "log_w_opt", "min_f_opt", "seconds", "worst_case", "K"} <= set(r)
        assert len(r["s_opt"]) == 3 and r["K"] == 8
        assert r["min_f_opt"] == pytest.approx(r["worst_case"]["f_opt"])
        assert len(r["worst_case"]["pose"]) == 6
    assert out["best_location"] == {"0": "A", "1": "A", "2": "A"}
    assert {"total", "jacobians", "cases_and_combine", "poses"} <= set(out["timing"])


def test_cli_reads_a_poses_file_and_reports_infeasible_locations(tmp_path, capsys, poses):
    f = tmp_path / "p.csv"
    f.write_text("\n".join(_csv_row(p) for p in poses))
    args = ["study", "--poses-file", str(f), "--poses", "3", "--branches", "0", "--json"]
    assert cli_main(args + ["--locations", "A", "forearm_mid"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["c_t"] == 3 and out["poses_file"] == str(f) and out["seed"] is None
    infeasible = [r for r in out["results"] if r["location"] == "forearm_mid"][0]
    assert infeasible["log_w_opt"] is None and infeasible["unrestorable_cases"] == 3
    assert cli_main(["study", "--poses", "3", "--branches", "0", "--locations", "A"]) == 0
    assert "best location: A (restores every case within the band)" in capsys.readouterr().out


def _refused(capsys, monkeypatch, *argv):
    """Run ``study`` with bad arguments: exit status 2 before any pose is sampled or studied."""

    def no_work(*args, **kwargs):
        raise AssertionError("the study started despite a bad argument")

    monkeypatch.setattr(study_cli, "sample_poses", no_work)
    monkeypatch.setattr(study_cli, "run_study", no_work)
    with pytest.raises(SystemExit) as exc:
        cli_main(["study", *argv])
    assert exc.value.code == 2
    return capsys.readouterr().err


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--locations", "Z"], "argument --locations: unknown backup location"),
        (["--locations", "A", "A"], "argument --locations: A is given more than once"),
        (["--poses", "0"], "argument --poses: must be a positive integer, got 0"),
        (["--poses", "many"], "argument --poses: must be an integer, got 'many'"),
        (["--seed", "-1"], "argument --seed: must be a non-negative integer (a seed), got -1"),
        (["--branches", "7"], "argument --branches: 7 is not a branch of paper-3rrrs (0 to 2)"),
        (["--branches", "0", "0"], "argument --branches: 0 is given more than once"),
        (["--poses-file", "missing.csv"], "argument --poses-file: poses file 'missing.csv' does"),
        (["--max-speed-ratio", "0"], "argument --max-speed-ratio: must be a positive number"),
        (["--max-speed-ratio", "nan"], "argument --max-speed-ratio: must be a positive number"),
        (["--max-torque-ratio", "-2"], "argument --max-torque-ratio: must be a positive number"),
        (["--max-torque-ratio", "ten"], "argument --max-torque-ratio: must be a positive number"),
    ],
)
def test_cli_errors(capsys, monkeypatch, args, message):
    assert message in _refused(capsys, monkeypatch, *args)


def test_cli_refuses_a_study_too_large_for_the_memory_up_front(capsys, monkeypatch):
    err = _refused(capsys, monkeypatch, "--poses", "1000000000")
    assert "argument --poses: 1000000000 poses need about" in err
    assert "GiB of memory" in err and "the largest count that fits is about" in err
    # the largest count quoted does fit: the estimate at that count is within the memory
    monkeypatch.setattr(study_cli, "_available_memory", lambda: 2**30)
    err = _refused(capsys, monkeypatch, "--poses", "1000000", "--branches", "0", "--locations", "A")
    largest = int(err.rsplit("about", 1)[1].split()[0])
    assert study_memory(largest, 1) <= 2**30 < study_memory(largest + 1, 1)


def test_cli_poses_file_errors_name_the_argument_and_the_file(tmp_path, capsys, monkeypatch):
    assert "is a directory, not a file" in _refused(
        capsys, monkeypatch, "--poses-file", str(tmp_path)
    )
    f = tmp_path / "latin1.csv"
    f.write_bytes(",".join(POSE_COLUMNS).encode() + b"\n0,0,0,0,0,0.416 # \xe9\n")
    err = _refused(capsys, monkeypatch, "--poses-file", str(f))
    assert "argument --poses-file:" in err and "latin1.csv" in err and "is not UTF-8" in err
    g = tmp_path / "p.csv"
    g.write_text("0,0,0,0,0,0.416\n0,0,0,0,0,2.0\n")
    assert "pose 1" in _refused(capsys, monkeypatch, "--poses-file", str(g))
    assert "asks for more poses" in _refused(
        capsys, monkeypatch, "--poses-file", str(g), "--poses", "3"
    )


def test_cli_counts_nearly_singular_poses(tmp_path, capsys, poses):
    bad, _ = _nearly_singular_pose(MODEL, 2e4)
    f = tmp_path / "p.csv"
    f.write_text("\n".join(_csv_row(p) for p in [*poses[:2], bad]))
    args = ["study", "--poses-file", str(f), "--branches", "0", "--locations", "A"]
    assert cli_main(args + ["--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["c_t"] == 2 and out["near_singular"]["excluded"] == 1
    assert cli_main(args + ["--json", "--keep-near-singular"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["c_t"] == 3 and out["near_singular"]["kept"]
    assert cli_main(args) == 0
    assert "1 nearly singular pose(s)" in capsys.readouterr().out


@pytest.mark.parametrize("name", ["paper-3rrrs", "gough-stewart", "6-rus"])
def test_cli_study_runs_on_every_catalogue_entry(capsys, name):
    model = ftjam.builtin_manipulator(name)
    assert cli_main(["study", "--model", name, "--poses", "3", "--seed", "1", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["model"] == name and out["c_t"] == 3
    pairs = [(r["branch"], r["location"]) for r in out["results"]]
    names = [loc.name for loc in model.backup_locations]
    assert pairs == [(b, n) for b in range(model.n_branches) for n in names]
    units = {"paper-3rrrs": "1", "gough-stewart": "m", "6-rus": "1"}[name]
    assert {r["unit"] for r in out["results"]} == {units}
    # the poses come from the description's workspace box
    low, high = model.workspace
    poses = np.array([r["worst_case"]["pose"] for r in out["results"]])
    assert np.all(poses >= low - 1e-12) and np.all(poses <= high + 1e-12)


def test_cli_study_reads_a_description_file(tmp_path, capsys):
    from importlib import resources

    text = resources.files("ftjam.manipulators").joinpath("6-rus.toml").read_text()
    f = tmp_path / "my-hexapod.toml"
    f.write_text(text.replace('name = "6-rus"', 'name = "my-hexapod"'))
    args = ["study", "--model", str(f), "--poses", "2", "--locations", "A", "--json"]
    assert cli_main(args) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["model"] == "my-hexapod" and len(out["results"]) == 6
    direct = run_study(
        sample_poses(2, seed=0, model=ftjam.load_manipulator(f)),
        ftjam.load_manipulator(f),
        locations=[ftjam.builtin_manipulator("6-rus").backup_locations[0]],
    )
    assert out["results"][0]["log_w_opt"] == pytest.approx(direct.results[0, "A"].log_w_opt)
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace('type = "R"', 'type = "Q"', 1))
    with pytest.raises(SystemExit) as exc:
        cli_main(["study", "--model", str(bad)])
    assert exc.value.code == 2
    assert "argument --model:" in capsys.readouterr().err


def test_cli_study_refuses_a_branch_the_model_lacks(capsys):
    with pytest.raises(SystemExit) as exc:
        cli_main(["study", "--model", "paper-3rrrs", "--branches", "5"])
    assert exc.value.code == 2
    assert "argument --branches: 5 is not a branch of paper-3rrrs" in capsys.readouterr().err


def test_cli_shows_the_cases_restored_and_a_branch_without_a_restoring_location(capsys):
    args = ["study", "--poses", "3", "--branches", "0", "--no-progress"]
    assert cli_main(args + ["--locations", "forearm_mid", "link1_end"]) == 0
    out = capsys.readouterr().out
    assert "the cases restored within the band" in out and " 3/6 " in out
    assert "no location restores every case of branch 0 within the band" in out
    assert cli_main(args + ["--locations", "A", "forearm_mid", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["restores_all"] == {"0": True}
    rows = {row["location"]: row for row in summary["results"]}
    assert (rows["A"]["n_restored"], rows["A"]["restores_all"]) == (6, True)
    assert (rows["forearm_mid"]["n_restored"], rows["forearm_mid"]["restores_all"]) == (3, False)


# -- the table that explains itself, the restoration rule, rankings across units ------------


@pytest.fixture(scope="module", name="hexaglide_file")
def hexaglide_file_fixture(tmp_path_factory):
    """A 6-PUS description written with six digits, with revolute and prismatic backups."""
    f = tmp_path_factory.mktemp("descriptions") / "hexaglide.toml"
    f.write_text(description_toml(hexaglide_description(6)))
    return f


def _numbers(text):
    return re.findall(r"[-+]?\d+\.?\d*(?:[eE][-+]?\d+)?", text)


@pytest.mark.parametrize("name", [*ftjam.builtin_manipulators(), "hexaglide"])
def test_no_negative_zero_in_the_study_output_of_any_model(capsys, name, hexaglide_file):
    model = str(hexaglide_file) if name == "hexaglide" else name
    args = ["study", "--model", model, "--poses", "3", "--seed", "2", "--no-progress"]
    assert cli_main(args + ["--search-location", "0"]) == 0
    text = capsys.readouterr().out
    assert cli_main(args + ["--search-location", "0", "--json"]) == 0
    raw = capsys.readouterr().out
    json.loads(raw)
    numbers = _numbers(text) + _numbers(raw)
    assert len(numbers) > 50
    negative_zeros = [x for x in numbers if x.startswith("-") and float(x) == 0.0]
    assert negative_zeros == []


def test_the_table_states_its_score_rule_and_ranking_with_aligned_rows(capsys, hexaglide_file):
    args = ["study", "--model", str(hexaglide_file), "--poses", "4", "--branches", "0", "1"]
    assert cli_main(args + ["--no-progress"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert any("higher is better" in line and "log w_opt / K" in line for line in lines)
    assert any(line.startswith("restored: f > 0 beyond the input's precision") for line in lines)
    rules = [line for line in lines if line.startswith("ranked by the cases restored")]
    assert len(rules) == 2 and all(
        "ratios in different units" in r and "L = 0.2" in r for r in rules
    )
    header = next(line for line in lines if line.startswith("rank "))
    rows = [line for line in lines if re.match(r"^\d+=?\s", line)]
    assert len(rows) == 10 and any("[none]" in row for row in rows)
    # every row's columns end where the header's do, [none] rows too
    for column in ("restored", "unrestorable", "log w_opt/K", "unit-free/K", "min f_opt"):
        end = header.index(column) + len(column)
        for row in rows:
            assert row[end - 1] != " " and (end == len(row) or row[end] == " "), (column, row)
    leg_mid = [row for row in rows if " leg_mid " in row]
    assert len(leg_mid) == 2 and all("0/4" in row and " R " in row for row in leg_mid)
    units = {row.split()[-3] for row in rows}  # the unit of every row
    assert units == {"1", "m"}


def test_the_band_options_set_the_classes(capsys, hexaglide_file):
    args = ["study", "--model", str(hexaglide_file), "--poses", "4", "--branches", "0", "--json"]
    assert cli_main(args) == 0
    wide = json.loads(capsys.readouterr().out)
    assert cli_main(args + ["--max-speed-ratio", "2", "--max-torque-ratio", "inf"]) == 0
    narrow = json.loads(capsys.readouterr().out)
    assert narrow["restoration"]["max_speed_ratio"] == 2.0
    assert narrow["restoration"]["max_torque_ratio"] is None  # no bound
    rows = {r["location"]: r for r in narrow["results"]}
    before = {r["location"]: r for r in wide["results"]}
    for name, r in rows.items():
        assert r["n_restored"] + r["n_marginal"] + r["n_unrestorable"] == r["K"]
        assert r["n_restored_paper"] == before[name]["n_restored_paper"]
    # slider_side's ratios are about 0.07 m: a rate 3 times the slider's, marginal at 2
    assert before["slider_side"]["n_restored"] == 4 and rows["slider_side"]["n_marginal"] == 4
    assert rows["leg_mid"]["n_unrestorable"] == 4 and rows["leg_mid"]["zero_rows"] == 4
    assert narrow["ranking_rule"]["0"].startswith("ranked by the cases restored within the band")


def test_the_location_search_ranks_a_revolute_point_and_a_slider_unit_free(capsys, hexaglide_file):
    """A slider's jam: the revolute point found on the base has ratios in metres, the
    prismatic candidates pure numbers; the best is the one with the larger unit-free score,
    and the output says by which rule and length."""
    args = ["study", "--model", str(hexaglide_file), "--poses", "6", "--branches", "0"]
    assert cli_main(args + ["--search-location", "0", "--json"]) == 0
    search = json.loads(capsys.readouterr().out)["location_search"][0]
    ranking = search["ranking"]
    slider = next(r for r in ranking if r["name"] == "slider_P")
    found = next(r for r in ranking if r["name"] == "search")
    assert found["unit"] == "m" and slider["unit"] == "1"
    assert found["unit_free"] > slider["unit_free"] and found["score"] < slider["score"]
    assert ranking[0]["name"] == "search" and ranking[0]["rank"] == "1"
    assert {r["rank"] for r in ranking if r["type"] == "P"} == {"2="}  # two names, one slider
    assert search["n_restored"] == search["K"] and search["restores_all"]
    assert cli_main(args + ["--search-location", "0", "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert (
        "then the unit-free score (the sum of log f over the cases with f > 0, each ratio "
        "divided by L^e, L = 0.2)"
    ) in out
    assert "  best: search" in out


@pytest.mark.parametrize("name", ["paper-3rrrs", "gough-stewart", "6-rus"])
def test_cli_study_of_pairs_of_jams_runs_on_every_catalogue_entry(capsys, name):
    from ftjam.study import joint_pairs

    model = ftjam.builtin_manipulator(name)
    names = [loc.name for loc in model.backup_locations[:2]]
    argv = ["study", "--model", name, "--poses", "2", "--seed", "1", "--jams", "2",
            "--locations", *names]  # fmt: skip
    assert cli_main([*argv, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["jams"] == 2 and out["c_t"] == 2
    assert [[tuple(j) for j in p["jams"]] for p in out["pairs"]] == [
        list(p) for p in joint_pairs(model)
    ]
    assert {"unrestored_pairs", "unrestorable_pairs", "results", "ranking"} <= set(out)
    assert cli_main(argv) == 0
    text = capsys.readouterr().out
    assert f"two jams at once: {len(out['pairs'])} pairs of active joints" in text
    assert ("no location pair restores every case within the band of" in text) == bool(
        out["unrestored_pairs"]
    )


def test_cli_study_with_one_jam_prints_what_it_printed_without_the_option(capsys):
    argv = ["study", "--poses", "3", "--seed", "4", "--locations", "A", "base_mid"]
    assert cli_main(argv) == 0
    plain = re.sub(r"wall time: .*", "", capsys.readouterr().out)
    assert cli_main([*argv, "--jams", "1"]) == 0
    assert re.sub(r"wall time: .*", "", capsys.readouterr().out) == plain
    assert "two jams at once" not in plain


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--jams", "3"], "argument --jams: invalid choice"),
        (["--jams", "2", "--search-location", "1"], "argument --search-location: only with"),
        (["--pair-max-cells", "100"], "argument --pair-max-cells: only with --jams 2"),
        (["--jams", "2", "--pair-max-cells", "0"], "argument --pair-max-cells: must be a positive"),
    ],
)
def test_cli_study_refuses_a_bad_count_of_jams(capsys, args, message):
    with pytest.raises(SystemExit) as exc:
        cli_main(["study", "--poses", "2", *args])
    assert exc.value.code == 2
    assert message in capsys.readouterr().err


def test_the_poses_help_says_a_poses_file_is_read_whole_by_default(capsys, tmp_path):
    """``--poses`` with ``--poses-file``: the first N poses; without it, every pose of the file
    (the default of sampled poses does not apply), as the help says."""
    with pytest.raises(SystemExit):
        cli_main(["study", "--help"])
    help_text = " ".join(capsys.readouterr().out.split())
    assert f"default {study_cli.DEFAULT_POSES})" in help_text
    assert "(default: every pose of the file)" in help_text
    poses = ftjam.study.sample_poses(study_cli.DEFAULT_POSES + 3, seed=1)
    path = tmp_path / "poses.csv"
    np.savetxt(path, poses, delimiter=",", header=",".join(ftjam.study.POSE_COLUMNS), comments="")
    args = ["study", "--poses-file", str(path), "--branches", "0", "--locations", "A", "--json"]
    assert cli_main(args) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["c_t"] == study_cli.DEFAULT_POSES + 3, {k: out[k] for k in out if "pose" in k}
