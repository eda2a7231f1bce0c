"""The command-line package: the only place that parses arguments and prints."""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

import pytest

import ftjam
import ftjam.cli

PACKAGE = Path(ftjam.cli.__file__).resolve().parents[1]


def _library_modules():
    return sorted(p for p in PACKAGE.rglob("*.py") if "cli" not in p.relative_to(PACKAGE).parts)


@pytest.mark.parametrize("path", _library_modules(), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_library_modules_hold_no_argparse_and_no_printing(path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import | ast.ImportFrom):
            names = [a.name for a in node.names] + [getattr(node, "module", None) or ""]
            assert "argparse" not in names, f"{path.name}:{node.lineno} imports argparse"
        if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "print":
            raise AssertionError(f"{path.name}:{node.lineno} prints")


def test_the_check_finds_argparse_where_it_is():
    # the test above can fail: the command-line package itself imports argparse
    for path in (PACKAGE / "cli" / "study.py", PACKAGE / "cli" / "_command.py"):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        names = {a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
        assert "argparse" in names
    assert {p.name for p in _library_modules()} >= {"design.py", "poses.py", "_combine.py"}


def test_every_command_is_registered_in_its_own_module():
    parser = ftjam.cli.build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    assert list(sub.choices) == [
        "reproduce",
        "verify-derivations",
        "study",
        "simulate",
        "bench",
        "models",
        "describe",
    ]
    for module in ftjam.cli.COMMANDS:
        assert module.__name__.startswith("ftjam.cli.")


def test_the_documented_commands_show_no_file_path():
    """The API page documents COMMANDS by Sphinx's description of it: names, no paths."""
    from sphinx.util.inspect import object_description

    root = str(Path(ftjam.__file__).resolve().parents[1])
    for text in (repr(ftjam.cli.COMMANDS), object_description(ftjam.cli.COMMANDS)):
        assert root not in text and "<module" not in text
        assert "ftjam.cli.reproduce" in text and "ftjam.cli.models" in text


def test_the_console_script_runs_a_command():
    script = Path(sys.executable).with_name("ftjam")
    assert script.is_file(), "the ftjam console script is not installed"
    done = subprocess.run(
        [str(script), "study", "--poses", "0"], capture_output=True, text=True, check=False
    )
    assert done.returncode == 2
    assert "argument --poses: must be a positive integer, got 0" in done.stderr
    # named as it was invoked, after one short usage line
    assert done.stderr.splitlines() == [
        "usage: ftjam study [options]   (ftjam study --help lists them)",
        "ftjam study: error: argument --poses: must be a positive integer, got 0",
    ]


def test_python_m_ftjam_names_itself_so():
    done = subprocess.run(
        [sys.executable, "-m", "ftjam", "describe", "no-such-model"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 2 and done.stderr.count("usage:") == 1
    assert done.stderr.splitlines()[-1].startswith(
        "python -m ftjam describe: error: argument MODEL_OR_FILE: 'no-such-model' is neither"
    )


def test_one_numbering_in_the_command_line_and_the_figures(capsys):
    """A branch is 0-based in the command line's input and output and in a figure's title;
    for the paper's example both add the paper's 1-based number."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ftjam.cli import main
    from ftjam.plotting.study import RANKING_TITLE, branch_label, plot_location_ranking
    from ftjam.study import run_study, sample_poses

    assert main(["study", "--poses", "3", "--branches", "1", "--locations", "A", "base_mid",
                 "--no-progress"]) == 0  # fmt: skip
    out = capsys.readouterr().out
    label = branch_label(1, "paper-3rrrs")
    assert label == "branch 1 (the paper's branch 2)"
    assert f"\n{label}\n" in out  # the heading of the branch given as --branches 1
    result = run_study(sample_poses(3, seed=0), branches=[1])
    ax = plot_location_ranking(result, 1)
    assert ax.get_title() == f"paper-3rrrs, {label}:\n{RANKING_TITLE}"
    plt.close("all")
    assert main(["describe", "paper-3rrrs", "--branches", "1"]) == 0
    assert f"\n{label} (RRRS" in capsys.readouterr().out


@pytest.mark.parametrize("name", ftjam.builtin_manipulators())
def test_study_searches_a_location_on_every_catalogue_model(name, capsys):
    from ftjam.cli import main

    code = main(["study", "--model", name, "--poses", "4", "--branches", "0", "--json",
                 "--search-location", "0", "--no-progress"])  # fmt: skip
    assert code == 0
    out = json.loads(capsys.readouterr().out)
    (search,) = out["location_search"]
    assert search["branch"] == 0 and search["link"] == 0 and search["score"] is not None
    assert search["score"] >= search["sample_best"] - 1e-6 * abs(search["sample_best"])
    assert out["length"] > 0 and "log_w_opt_unit_free" in out["results"][0]


def test_study_refuses_an_unknown_search_link(capsys):
    from ftjam.cli import main

    with pytest.raises(SystemExit) as exc:
        main(["study", "--poses", "2", "--search-location", "elbow"])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "argument --search-location: 'elbow' is not a link of paper-3rrrs; its links are " in err
    assert "0 (base), 1 (link1), 2, 3 (forearm), 4, 5, 6 (platform)" in err


@pytest.mark.parametrize(("link", "message"), [
    ("7", "'7' is not a link of 6-rus; its links are 0 (base), 1, 2, 3, 4, 5, 6 (platform)"),
    ("2", "link 2 of branch 0 of 6-rus, inside the U joint, between its axes 0 and 1, has no "
     "region to search"),
])  # fmt: skip
def test_study_names_the_links_it_can_search(link, message, capsys):
    from ftjam.cli import main

    with pytest.raises(SystemExit) as exc:
        main(["study", "--model", "6-rus", "--poses", "2", "--search-location", link])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert message in err and "out of range for 7 joints" not in err
    assert "the links with a region on every studied branch are 0 (base), 1, 3, 6 (platform)" in err


def test_a_bad_branch_is_refused_before_the_link_to_search(capsys):
    from ftjam.cli import main

    with pytest.raises(SystemExit) as exc:
        main(["study", "--poses", "2", "--branches", "7", "--search-location", "0"])
    assert exc.value.code == 2
    assert "argument --branches: 7 is not a branch of paper-3rrrs (0 to 2)" in (
        capsys.readouterr().err
    )


def test_study_skips_the_unreachable_poses_of_a_file_when_asked(tmp_path, capsys):
    from ftjam.cli import main

    path = tmp_path / "poses.csv"
    path.write_text("theta_x,theta_y,theta_z,p_x,p_y,p_z\n0,0,0,0,0,0.416\n0,0,0,0,0,2.0\n"
                    "2,0,0,0,0,0.416\n0,0,0,0,0,3.0\n")  # fmt: skip
    argv = ["study", "--poses-file", str(path), "--branches", "0", "--locations", "A"]
    with pytest.raises(SystemExit) as exc:
        main([*argv, "--no-progress"])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "poses.csv, line 3 (pose 1, counting from 0)" in err and "branches 0, 1, 2" in err
    assert "2 of the file's 4 poses cannot (lines 3, 5); --skip-unreachable studies the" in err
    assert main([*argv, "--skip-unreachable", "--json", "--no-progress"]) == 0
    captured = capsys.readouterr()
    out = json.loads(captured.out)
    assert out["c_t"] == 2
    assert [s["line"] for s in out["skipped_unreachable"]] == [3, 5]
    assert "skipped 2 of the 4 poses of poses.csv that paper-3rrrs cannot reach (lines 3, 5)" in (
        captured.err
    )
    with pytest.raises(SystemExit) as exc:  # sampled poses are all reachable: nothing to skip
        main(["study", "--poses", "2", "--skip-unreachable"])
    assert exc.value.code == 2
    assert "argument --skip-unreachable: only with --poses-file" in capsys.readouterr().err


def test_the_cli_page_prints_the_options_of_study():
    """The API page of the command line shows `study --help` from the parser itself, so every
    option is listed and none is typed by hand."""
    from pathlib import Path

    page = (Path(__file__).resolve().parents[1] / "book" / "api" / "cli.md").read_text()
    study = page[page.index("## `ftjam.cli.study`") :]
    assert "from ftjam.cli.study import add_arguments" in study
    assert "print(parser.format_help())" in study
    assert page.startswith("---\nfile_format: mystnb\n")  # executed by the build


def test_models_points_to_describe_under_the_programs_name(capsys, monkeypatch):
    from ftjam.cli import main

    monkeypatch.setattr("sys.argv", ["/usr/bin/ftjam", "models"])
    assert main(["models"]) == 0
    last = capsys.readouterr().out.splitlines()[-1]
    assert last.startswith("ftjam describe NAME shows one: its branches, joints and links")
    for name in ftjam.builtin_manipulators():  # what it points to works on every entry
        assert main(["describe", name, "--json"]) == 0
        assert json.loads(capsys.readouterr().out)["name"] == name
