"""The README serves a user: its first screen, its description file and its quoted outputs.

The README's code examples (``>>>``) are doctests that pytest runs on ``README.md`` itself;
these tests check what a doctest cannot: that the first 60 lines hold what a new user needs,
that the description file it shows loads, that each line of output it quotes is what the
command prints, and that its picture is the one the script draws.
"""

from __future__ import annotations

import importlib.util
import re
import shlex
from pathlib import Path

import numpy as np
import pytest

import ftjam
from ftjam.cli import main

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")
FIRST_SCREEN = "\n".join(README.splitlines()[:60])


def _block(language, text=README):
    """The first fenced block of a language, without its fences."""
    match = re.search(rf"^```{language}\n(.*?)^```$", text, re.M | re.S)
    assert match is not None, f"no ```{language} block"
    return match.group(1)


def _words(line):
    return " ".join(line.split())


def test_the_first_screen_holds_what_a_new_user_needs():
    for piece in (
        "make venv && source .venv/bin/activate",  # the two set-up commands
        "make check",  # the student check
        "$ ftjam reproduce",
        "$ ftjam study --poses",
        "--search-location",
        "$ ftjam simulate",
        "$ ftjam describe",
        "U two, S three",  # how joints are counted
        "0 the base, k between joints k - 1 and k, 6 the platform",  # and links
        "the paper's joint 1 of branch 1 is `--jam 0 0`",
        "**Higher is better**",  # what log w_opt means, per case, with its unit
        "`log w_opt / K`",
        "metres",
    ):
        assert _words(piece) in _words(FIRST_SCREEN), piece
    # the picture, and the whole description file, are on the first screen too
    (picture,) = re.findall(r"!\[[^\]]+\]\(([^)]+\.png)\)", FIRST_SCREEN)
    assert (ROOT / picture).is_file()
    assert FIRST_SCREEN.count("```toml") == 1 and FIRST_SCREEN.rstrip().endswith("```")
    assert _block("toml", FIRST_SCREEN + "\n") == _block("toml")


def test_the_readme_description_file_loads(tmp_path):
    path = tmp_path / "my-3rprs.toml"
    path.write_text(_block("toml"))
    model = ftjam.load_manipulator(path)
    assert model.name == "my-3rprs" and model.n_branches == 3
    assert model.active == ((0, 1),) * 3 and model.joint_types[0] == ("R", "P", "R", "R", "R", "R")
    assert [loc.name for loc in model.backup_locations] == ["out"]
    assert model.reachable(model.sample_poses(5, seed=0)).all()
    # the commands the README names after it run on it
    assert main(["describe", str(path), "--json"]) == 0
    assert main(["study", "--model", str(path), "--poses", "5", "--search-location", "3",
                 "--json", "--no-progress"]) == 0  # fmt: skip


def _console():
    """The README's first console block: (command, the output line quoted after it)."""
    lines = _block("console").splitlines()
    pairs = []
    for k, line in enumerate(lines):
        if line.startswith("$ ftjam "):
            command = shlex.split(line[2:], comments=True)
            pairs.append((command[1:], lines[k + 1]))
    return pairs


def test_the_five_commands_are_quoted():
    assert [argv[0] for argv, _ in _console()] == [
        "reproduce", "study", "study", "simulate", "describe"
    ]  # fmt: skip


@pytest.mark.parametrize(("argv", "quoted"), _console(), ids=lambda x: " ".join(x)[:40])
def test_each_quoted_output_line_is_what_the_command_prints(argv, quoted, capsys):
    extra = ["--no-progress"] if argv[0] in ("study", "simulate") else []
    assert main([*argv, *extra]) == 0
    printed = [_words(line) for line in capsys.readouterr().out.splitlines()]
    assert _words(quoted) in printed, f"{' '.join(argv)} no longer prints {quoted!r}"


def test_the_home_pose_is_described_as_the_catalogue_writes_it():
    assert "every joint value is zero" not in README
    assert "home_joint_values" in README
    gough = ftjam.builtin_manipulator("gough-stewart")
    legs = np.round(gough.description.branches[0].home_joint_values, 6).tolist()
    assert "`[0, 0, 0.600156, 0, 0, 0]`" in README and legs == [0, 0, 0.600156, 0, 0, 0]


def test_the_readme_has_a_place_for_what_restored_means():
    assert '\n## What "restored" means\n' in README


def test_testing_and_portability_moved_to_contributing():
    contributing = (ROOT / "CONTRIBUTING.md").read_text(encoding="utf-8")
    for topic in ("make test-portable", "NPY_DISABLE_CPU_FEATURES", "FTJAM_HYPOTHESIS_PROFILE"):
        assert topic in contributing and topic not in README
    assert "[CONTRIBUTING.md](CONTRIBUTING.md)" in README


def test_the_picture_is_the_one_the_script_draws(tmp_path, monkeypatch):
    import matplotlib.image

    spec = importlib.util.spec_from_file_location("make_readme_figure", ROOT / "scripts" /
                                                  "make_readme_figure.py")  # fmt: skip
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    monkeypatch.setattr(script, "OUT", tmp_path / "picture.png")
    script.main()
    drawn = matplotlib.image.imread(tmp_path / "picture.png")
    committed = matplotlib.image.imread(ROOT / "docs" / "location_ranking.png")
    assert drawn.shape == committed.shape
    # the same figure; a different font rasterizer may move a few pixels of text
    assert np.mean(np.abs(drawn - committed)) < 0.01


def test_the_numbering_rule_is_stated_in_the_readme_and_the_notation_page():
    notation = (ROOT / "book" / "notation.md").read_text(encoding="utf-8")
    for text in (FIRST_SCREEN, notation):
        words = _words(text)
        assert "count from 0" in words or "counts from 0" in words
        assert "a U joint two" in words or "U two" in words
        assert "the paper's joint 1 of branch 1 is" in words and "`--jam 0 0`" in words
        assert "branch 0 (the paper's branch 1)" in words
