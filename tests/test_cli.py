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
    for path in (PACKAGE / "cli" / "study.py", PACKAGE / "cli" / "__init__.py"):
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
    assert "--search-location" in capsys.readouterr().err


def test_the_cli_page_prints_the_options_of_study():
    """The API page of the command line shows `study --help` from the parser itself, so every
    option is listed and none is typed by hand."""
    from pathlib import Path

    page = (Path(__file__).resolve().parents[1] / "book" / "api" / "cli.md").read_text()
    study = page[page.index("## `ftjam.cli.study`") :]
    assert "from ftjam.cli.study import add_arguments" in study
    assert "print(parser.format_help())" in study
    assert page.startswith("---\nfile_format: mystnb\n")  # executed by the build
