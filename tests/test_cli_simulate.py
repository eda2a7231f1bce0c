"""``python -m ftjam simulate``: every catalogue model, the outputs, and every bad argument."""

from __future__ import annotations

import html as html_module
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import ftjam
import ftjam.cli.simulate as simulate_cli
from ftjam.cli import main as cli_main
from ftjam.recovery import circle_path

#: The jam of branch 0 of each model: its active joint and a restorable location.
JAMS = {
    "paper-3rrrs": ("2", "A"),
    "gough-stewart": ("2", "base_out"),
    "6-rus": ("0", "A"),
}


def _run(capsys, *argv):
    code = cli_main(["simulate", "--no-progress", *argv])
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.mark.parametrize("name", list(JAMS))
@pytest.mark.parametrize("path", ["line", "circle"])
def test_simulate_runs_on_every_catalogue_model(capsys, name, path):
    joint, location = JAMS[name]
    argv = ["--model", name, "--path", path, "--instants", "60", "--jam", "0", joint, "--at", "5"]
    code, out, _ = _run(capsys, *argv, "--location", location, "--json")
    assert code == 0
    res = json.loads(out)
    assert res["model"] == name and res["instants"] == 60 and res["jam_index"] == 30
    assert res["followed_after_jam"] == 30 and res["not_followed"] == []
    assert res["axis_source"] == "s_opt" and len(res["det_ratio"]) == 60
    assert res["status"][29] == "healthy" and res["status"][30] == "followed"
    # the JSON is the library's result: the same numbers from the library directly
    model = (
        ftjam.example_manipulator() if name == "paper-3rrrs" else ftjam.builtin_manipulator(name)
    )
    poses, times = simulate_cli.PATHS[path](model, n=60)
    sim = ftjam.simulate_jam(
        model, poses, times, branch=0, joint=int(joint), at=5.0, location=location
    )
    assert res["jam_ratio"] == round(sim.jam_ratio, 6)
    # the class of the case at the jam by the study's rule, as the library gives it
    r = sim.restoration()
    assert res["restoration_at_jam"]["class"] == r["class"]
    assert res["restoration_at_jam"]["speed_ratio"] == pytest.approx(r["speed_ratio"])
    assert res["restoration_at_jam"]["torque_ratio"] == pytest.approx(r["torque_ratio"])
    assert res["restoration_at_jam"]["rule"] == r["rule"].describe()
    code, out, _ = _run(capsys, *argv, "--location", location)
    assert code == 0 and f"ratio at the jam (eq. 12): f = {sim.jam_ratio:+.4f}" in out
    assert f"the case at the jam by the study's rule: {r['class']} (backup rate " in out
    assert "followed after the jam: 30 of 30 instants" in out


def test_simulate_reads_a_poses_file_and_writes_an_animation(tmp_path, capsys):
    model = ftjam.example_manipulator()
    poses, _ = circle_path(model, n=21)
    f = tmp_path / "path.csv"
    f.write_text(
        "theta_x,theta_y,theta_z,p_x,p_y,p_z\n"
        + "\n".join(",".join(f"{x:.9f}" for x in p) for p in poses)
        + "\n"
    )
    html = tmp_path / "jam.html"
    argv = ["--path", str(f), "--duration", "4", "--jam", "1", "2", "--at", "2.0"]
    argv += ["--location", "base_mid", "--axis", "0", "1", "0", "--animation", str(html)]
    code, out, _ = _run(capsys, *argv, "--frames", "6")
    assert code == 0, out
    assert "axis [+0.000, +1.000, +0.000] (given)" in out
    assert f"animation: {html} (6 frames)" in out
    page = html.read_text()
    assert page.count("data:image/png;base64,") == 6
    assert not re.search(r"(?:src|href)=\"(?:https?:)?//", page) and "https://" not in page
    # its title names the model, the branch, the jammed joint, the location and the axis
    escaped = re.search(r"<title>(.*)</title>", page).group(1)
    title = html_module.unescape(escaped)
    assert title == (
        "paper-3rrrs: joint 2 of branch 1 (the paper's joint 3 of its branch 2) jams at t = 2 s; "
        "revolute backup at base_mid (link 0), axis [0, 1, 0] (given)"
    )
    assert f"<h1>{escaped}</h1>" in page and 'alt="An animation of the manipulator' in page
    code, out, _ = _run(capsys, *argv, "--frames", "6", "--json")
    res = json.loads(out)
    assert res["animation"] == str(html) and res["path"] == str(f) and res["times"][-1] == 4.0


def test_simulate_reports_the_instants_it_cannot_follow(capsys):
    argv = ["--path", "circle", "--instants", "81", "--jam", "0", "0", "--at", "5", "--location"]
    argv += ["A", "--axis", "-0.791", "0.549", "0.271"]
    code, out, _ = _run(capsys, *argv)
    assert code == 0
    assert re.search(r"not followed: \d+ instants \(\d+ unreachable\); first at instant \d+", out)
    assert "unreachable: Newton's method finds no configuration" in out


def test_simulate_reports_a_location_without_a_restorable_case(capsys):
    """A leg whose force passes through A: no axis can help; it says so and names the locations
    that can, with or without an axis, instead of asking for one."""
    argv = ["--model", "gough-stewart", "--path", "line", "--instants", "11", "--jam", "0", "2"]
    code, _, err = _run(capsys, *argv, "--at", "5", "--location", "A")
    assert code == 2
    assert "simulate: error: location 'A': no axis can help there" in err
    assert "the locations of branch 0 that can: ['base_out']" in err and "give an axis" not in err
    code, out, _ = _run(capsys, *argv, "--at", "5", "--location", "A", "--axis", "0", "0", "1")
    assert code == 0
    assert "no axis can help at A" in out and "the locations that can: base_out" in out


HEXAGLIDE = str(Path(__file__).parent / "data" / "hexaglide-6pus.toml")


@pytest.mark.parametrize(
    ("location", "units"),
    [
        ("slide", ("slider (prismatic)", "m/s", "backup displacement:", " m\n")),
        ("base_out", ("revolute", "rad/s", "backup angle:", " deg\n")),
    ],
)
def test_simulate_prints_a_sliders_units_and_a_revolute_backups(capsys, location, units):
    """A description with a slider among its candidates: the slider in m, m/s and N, its ratio
    a pure number for a jammed slider; a revolute backup in rad/s, its ratio in metres."""
    argv = ["--model", HEXAGLIDE, "--path", "line", "--instants", "21", "--jam", "0", "0"]
    code, out, _ = _run(capsys, *argv, "--at", "5", "--location", location)
    assert code == 0, out
    kind, rate, value, suffix = units
    assert f"backup at {location}: {kind}" in out
    assert "the backup moves at " in out and f" {rate} and carries" in out
    assert value in out and out.split(value)[1].split("\n")[0].endswith(suffix.strip())
    ratio = re.search(r"ratio at the jam \(eq. 12\): f = [+-][0-9.]+(.*)\n", out).group(1)
    assert ratio == ("" if location == "slide" else " m")
    assert re.search(r"-0(?:\.0*)?(?![.\d])", out) is None, out  # no negative zero
    res = json.loads(_run(capsys, *argv, "--at", "5", "--location", location, "--json")[1])
    assert res["backup_type"] == ("P" if location == "slide" else "R")
    assert res["backup_units"]["rate"] == rate


def test_simulate_says_where_its_line_path_runs(capsys):
    model = ftjam.builtin_manipulator("6-rus")
    poses, _ = simulate_cli.PATHS["line"](model, n=30)
    argv = ["--model", "6-rus", "--path", "line", "--instants", "30", "--jam", "0", "0"]
    code, out, _ = _run(capsys, *argv, "--at", "5", "--location", "A")
    assert code == 0
    line = next(x for x in out.splitlines() if x.startswith("path line: "))
    start = "(" + ", ".join(simulate_cli._num(x) for x in poses[0, 3:]) + ")"
    end = "(" + ", ".join(simulate_cli._num(x) for x in poses[-1, 3:]) + ")"
    assert f"from {start} to {end} m" in line and "30 instants over 10 s" in line
    assert "theta_z from" in line


def test_simulate_shows_a_progress_bar_on_a_terminal():
    # tqdm writes to standard error; without a terminal (here) it stays silent
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "ftjam",
            "simulate",
            "--path",
            "line",
            "--instants",
            "30",
            "--jam",
            "0",
            "0",
            "--at",
            "5",
            "--location",
            "A",
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert "simulate:" not in done.stderr and "followed after the jam" in done.stdout


def _refused(capsys, monkeypatch, *argv):
    """Run ``simulate`` with bad arguments: exit status 2 before any simulation starts."""

    def no_work(*args, **kwargs):
        raise AssertionError("the simulation started despite a bad argument")

    monkeypatch.setattr(simulate_cli, "simulate_jam", no_work)
    with pytest.raises(SystemExit) as exc:
        cli_main(["simulate", *argv])
    assert exc.value.code == 2
    return capsys.readouterr().err


_GOOD = {"--path": ["circle"], "--jam": ["0", "0"], "--at": ["5"], "--location": ["A"]}


def _argv(**changes):
    opts = dict(_GOOD)
    for key, value in changes.items():
        opts[f"--{key.replace('_', '-')}"] = value
    return [x for k, v in opts.items() if v is not None for x in (k, *v)]


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"jam": ["7", "0"]}, "argument --jam: 7 is not a branch of paper-3rrrs (0 to 2)"),
        (
            {"jam": ["0", "1"]},
            "argument --jam: joint 1 of branch 0 of paper-3rrrs is not active "
            "(active joints: 0, 2)",
        ),
        ({"jam": ["0", "-1"]}, "argument --jam: must be a non-negative integer (0-based), got -1"),
        ({"jam": ["0", "x"]}, "argument --jam: must be an integer, got 'x'"),
        ({"jam": ["0"]}, "argument --jam: expected 2 arguments"),
        ({"at": ["12"]}, "argument --at: 12 is outside the path's times (0 to 10 s)"),
        ({"at": ["-0.5"]}, "argument --at: -0.5 is outside the path's times"),
        ({"at": ["nan"]}, "argument --at: must be a finite number, got nan"),
        ({"at": ["soon"]}, "argument --at: must be a number, got 'soon'"),
        ({"location": ["Z"]}, "argument --location: unknown backup location 'Z' of paper-3rrrs"),
        ({"axis": ["0", "0", "0"]}, "argument --axis: must be a nonzero direction"),
        ({"axis": ["1", "0"]}, "argument --axis: expected 3 arguments"),
        ({"path": ["missing.csv"]}, "argument --path: poses file 'missing.csv' does not exist"),
        ({"instants": ["1"]}, "argument --instants: a path needs at least 2 instants, got 1"),
        ({"instants": ["0"]}, "argument --instants: must be a positive integer, got 0"),
        ({"duration": ["0"]}, "argument --duration: must be a positive number, got 0"),
        ({"frames": ["500"]}, "argument --frames: must be at most 80, got 500"),
        ({"model": ["robot-x"]}, "argument --model: 'robot-x' is neither a manipulator of"),
        ({"animation": ["no/such/dir/a.html"]}, "argument --animation: cannot write"),
        ({"path": None}, "the following arguments are required: --path"),
        ({"jam": None}, "the following arguments are required: --jam"),
        ({"at": None}, "the following arguments are required: --at"),
        ({"location": None}, "the following arguments are required: --location"),
    ],
    ids=lambda x: x if isinstance(x, str) else ",".join(f"{k}={v}" for k, v in x.items()),
)
def test_simulate_refuses_bad_arguments_naming_them(capsys, monkeypatch, changes, message):
    assert message in _refused(capsys, monkeypatch, *_argv(**changes))


def test_simulate_refuses_bad_poses_files(tmp_path, capsys, monkeypatch):
    assert "is a directory" in _refused(capsys, monkeypatch, *_argv(path=[str(tmp_path)]))
    one = tmp_path / "one.csv"
    one.write_text("0,0,0,0,0,0.416\n")
    err = _refused(capsys, monkeypatch, *_argv(path=[str(one)]))
    assert "argument --path: " in err and "holds 1 pose; a path needs at least 2" in err
    far = tmp_path / "far.csv"
    far.write_text("0,0,0,0,0,0.416\n0,0,0,0,0,2.0\n")
    err = _refused(capsys, monkeypatch, *_argv(path=[str(far)]))
    assert "argument --path: pose 1 ([0.0, 0.0, 0.0, 0.0, 0.0, 2.0]) cannot be followed" in err
    bad = tmp_path / "bad.csv"
    bad.write_text("0,0,0,0,0\n")
    assert "bad.csv, line 1: a pose needs 6 fields" in _refused(
        capsys, monkeypatch, *_argv(path=[str(bad)])
    )
    err = _refused(capsys, monkeypatch, *_argv(path=[str(one)], instants=["5"]))
    assert "argument --instants: only for a generated path" in err


def test_the_generated_paths_fit_in_the_documented_workspaces():
    for name in JAMS:
        model = ftjam.builtin_manipulator(name)
        low, high = model.workspace
        for make in simulate_cli.PATHS.values():
            poses, times = make(model, n=50)
            assert np.all(poses >= low - 1e-12) and np.all(poses <= high + 1e-12)
            assert times[0] == 0.0 and times[-1] == simulate_cli.DEFAULT_DURATION


def test_two_jams_in_two_branches_text_and_json(capsys):
    argv = ["--path", "circle", "--instants", "11", "--jam", "0", "2", "--at", "3",
            "--location", "A", "--second-jam", "1", "0", "--second-at", "6",
            "--second-location", "A"]  # fmt: skip
    code, out, _ = _run(capsys, *argv)
    assert code == 0
    assert "two jams of paper-3rrrs (two branches)" in out
    assert "jam 1: joint 2 of branch 0 at t = 3 s (instant 3)" in out
    assert "jam 2: joint 0 of branch 1 at t = 6 s (instant 6)" in out
    assert "followed after the second jam: 5 of 5 instants" in out
    code, out, _ = _run(capsys, *argv, "--json")
    data = json.loads(out)
    assert [(j["branch"], j["joint"], j["index"]) for j in data["jams"]] == [(0, 2, 3), (1, 0, 6)]
    assert len(data["det_ratio"]) == 11 and data["same_branch"] is False


def test_two_jams_together_in_one_branch(capsys):
    argv = ["--path", "circle", "--instants", "11", "--jam", "0", "0", "--at", "4",
            "--location", "A", "--second-jam", "0", "2", "--second-at", "4",
            "--second-location", "link1_mid", "--json"]  # fmt: skip
    code, out, _ = _run(capsys, *argv)
    assert code == 0
    data = json.loads(out)
    assert data["same_branch"] is True
    assert [j["axis_source"] for j in data["jams"]] == ["pair", "pair"]
    assert data["jams"][0]["index"] == data["jams"][1]["index"] == 4


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--second-at", "4"], "argument --second-at: only with --second-jam"),
        (["--second-jam", "1", "0", "--second-location", "A"], "needs --second-at"),
        (["--second-jam", "1", "0", "--second-at", "4"], "needs --second-location"),
        (["--second-jam", "0", "2", "--second-at", "4", "--second-location", "A"],
         "jams already"),
        (["--second-jam", "1", "1", "--second-at", "4", "--second-location", "A"],
         "argument --second-jam: joint 1 of branch 1"),
        (["--second-jam", "1", "0", "--second-at", "40", "--second-location", "A"],
         "argument --second-at: 40 is outside"),
        (["--second-jam", "1", "0", "--second-at", "4", "--second-location", "Z"],
         "argument --second-location: unknown backup location 'Z'"),
        (["--second-jam", "1", "0", "--second-at", "4", "--second-location", "A",
          "--second-axis", "0", "0", "0"], "argument --second-axis: must be a nonzero"),
    ],
)  # fmt: skip
def test_a_bad_second_jam_is_refused_naming_the_argument(capsys, args, message):
    base = ["--path", "circle", "--instants", "11", "--jam", "0", "2", "--at", "3",
            "--location", "A"]  # fmt: skip
    with pytest.raises(SystemExit) as exc:
        _run(capsys, *base, *args)
    assert exc.value.code == 2
    assert message in capsys.readouterr().err
