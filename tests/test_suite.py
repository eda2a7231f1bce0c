"""The test suite itself: no property test overrides the hypothesis profiles."""

import json
import os
import re
import subprocess
import sys
from pathlib import Path

TESTS = sorted(p for p in Path(__file__).parent.glob("test_*.py") if p.name != "test_suite.py")


def test_no_property_test_fixes_its_own_number_of_examples():
    """A local ``@settings(max_examples=...)`` would override the ``ci`` and ``dev`` profiles,
    so that a longer search (``FTJAM_HYPOTHESIS_PROFILE=dev``) never reached that property;
    slow properties use ``conftest.fewer_examples``, which scales the profile's count."""
    pattern = re.compile(r"settings\([^)]*max_examples\s*=")  # this file is left out
    offenders = [
        f"{path.name}:{n}"
        for path in TESTS
        for n, line in enumerate(path.read_text().splitlines(), start=1)
        if pattern.search(line)
    ]
    assert offenders == []


# -- the test command ---------------------------------------------------------------------------

ROOT = Path(__file__).resolve().parents[1]


def _dry_run(*targets):
    """What ``make -n`` prints for ``targets``: their commands, none run but ``$(MAKE)`` lines
    (the recursion, so that the parts of ``make test`` show)."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("MAKE")}
    cmd = ["make", "--no-print-directory", "-n", *targets]
    done = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_make_test_runs_the_book_the_rest_and_the_portable_check_and_says_its_wall_time():
    out = _dry_run("test")
    assert '-m pytest -m "book or notebook" --durations=12 notebooks tests\n' in out, out
    assert len(re.findall(r'-m pytest -m "not book" -q --durations=12 ', out)) == 2, out
    # one run with both settings changed at once (Makefile: why it checks no less than two)
    assert "numeric_variants.py --only no-top-simd+one-thread " in out, out
    assert "ruff check ." in out, out
    assert re.search(r"^make test: passed in \d+ s of wall time$", out, re.M), out


def _paths_of(line):
    return [p for p in line.split() if not p.startswith("-")]


def _files(paths):
    """The test paths named, the folder tests/ as its test files."""
    out = []
    for p in paths:
        tests = p.rstrip("/") == "tests"
        out += (
            [f"tests/{f.name}" for f in sorted((ROOT / "tests").glob("test_*.py"))]
            if tests
            else [p]
        )
    return out


def test_the_parts_of_make_test_run_every_test_path_once():
    """The book's part (the notebooks first) and the rest's two halves together run every test
    path of pyproject.toml that the whole suite runs, every test file of tests/ in exactly one
    half (a path named on the command line is collected even where ``--ignore`` names it, so
    the parts name their paths)."""
    line = re.search(r"^testpaths = \[(.*)\]$", (ROOT / "pyproject.toml").read_text(), re.M)
    testpaths = re.findall(r'"([^"]+)"', line.group(1))
    assert testpaths[0] == "notebooks" and "tests" in testpaths and len(testpaths) >= 4
    out = _dry_run("test")
    book = re.search(r'-m pytest -m "book or notebook" --durations=12 (.*)\n', out).group(1)
    assert _paths_of(book) == ["notebooks", "tests"]  # nbval first, the book's tests after
    halves = [
        _paths_of(p) for p in re.findall(r'-m pytest -m "not book" -q --durations=12 (.*)\n', out)
    ]
    assert len(halves) == 2 and all(halves)
    rest = [p for half in halves for p in _files(half)]
    others = [p for p in testpaths if p not in ("notebooks", "tests")]
    expected = sorted(others + _files(["tests"]))
    assert sorted(rest) == expected, (sorted(set(expected) - set(rest)), out)
    assert len(rest) == len(set(rest))
    rest_target = _dry_run("test-rest")
    assert '-m pytest -m "not book" notebooks --durations=12\n' in rest_target, rest_target


def test_the_book_part_selects_every_notebook_cell_and_no_other_test():
    """``-m "book or notebook"`` selects nbval's cells (marked ``notebook`` by the root
    conftest.py) and, of a file of tests without the book's fixtures, nothing: the notebooks are
    checked by the book's part and only there."""
    cmd = [sys.executable, "-m", "pytest", "--collect-only", "-q", "-p", "no:randomly"]
    cmd += ["-m", "book or notebook", "notebooks/one_failure.ipynb", "tests/test_screws.py"]
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, check=False)
    ids = [line for line in done.stdout.splitlines() if "::" in line]
    cells = json.loads((ROOT / "notebooks" / "one_failure.ipynb").read_text())["cells"]
    n_cells = sum(cell["cell_type"] == "code" for cell in cells)
    assert len(ids) == n_cells and all(
        i.startswith("notebooks/one_failure.ipynb::Cell") for i in ids
    ), done.stdout


def test_make_check_runs_every_notebook_and_verify_derivations_and_nothing_else():
    out = _dry_run("check")
    assert "-m pytest -q notebooks\n" in out, out
    assert "-m ftjam verify-derivations\n" in out, out
    for other in ("jupyter-book", "build_pdf", "jupyter lab", "numeric_variants", "tests"):
        assert other not in out, f"make check runs {other}"
    assert re.search(r"^make check: passed in \d+ s of wall time$", out, re.M), out


def test_the_portable_check_runs_the_portable_profile_unless_told_otherwise():
    from hypothesis import settings

    from conftest import PORTABLE_EXAMPLES

    out = _dry_run("test-portable")
    assert "FTJAM_HYPOTHESIS_PROFILE=${FTJAM_HYPOTHESIS_PROFILE:-portable}" in out, out
    portable, ci, dev = (settings.get_profile(n) for n in ("portable", "ci", "dev"))
    assert portable.max_examples == PORTABLE_EXAMPLES < ci.max_examples < dev.max_examples
    assert portable.derandomize and portable.database is None


class _Item:
    def __init__(self, *fixtures):
        self.fixturenames, self.markers = list(fixtures), []

    def add_marker(self, name):
        self.markers.append(name)


def test_every_test_of_the_book_build_is_marked_book_and_no_other():
    from conftest import BOOK_MARKER, pytest_collection_modifyitems

    items = [_Item("built_book", "tmp_path"), _Item("book_build"), _Item("tmp_path"), _Item()]
    items.append(type("Doctest", (), {"add_marker": _Item.add_marker, "markers": []})())
    pytest_collection_modifyitems(None, items)
    assert [item.markers for item in items] == [[BOOK_MARKER], [BOOK_MARKER], [], [], []]


def test_a_failed_book_build_shows_the_warning_that_failed_it():
    """A ``-W`` build's warning is printed when its page is read, far from the log's end: the
    failure message names it whatever follows it."""
    from types import SimpleNamespace

    from conftest import build_failure

    warning = "book/x.md:12: WARNING: undefined label: 'sec-nowhere'"
    log = "reading sources...\n" + warning + "\n" + "copying images... [ 50%] a.png\n" * 2000
    message = build_failure(SimpleNamespace(stdout=log, stderr=""))
    assert warning in message
    assert message.endswith("copying images... [ 50%] a.png\n")
    noise = SimpleNamespace(stdout="", stderr="[IPKernelApp] WARNING | Kernel is running over TCP")
    flagged = build_failure(noise).split("the log's tail:")[0]
    assert "Kernel is running over TCP" not in flagged  # the kernels' notice is no warning
