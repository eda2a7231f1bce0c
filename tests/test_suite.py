"""The test suite itself: no property test overrides the hypothesis profiles."""

import os
import re
import subprocess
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
    assert "-m pytest -m book" in out, out
    assert '-m pytest -m "not book" --durations=12 ftjam tests README.md\n' in out, out
    assert '-m pytest -m "not book" notebooks --durations=12\n' in out, out
    # one run with both settings changed at once (Makefile: why it checks no less than two)
    assert "numeric_variants.py --only no-top-simd+one-thread " in out, out
    assert "ruff check ." in out, out
    assert re.search(r"^make test: passed in \d+ s of wall time$", out, re.M), out


def test_the_rests_two_parts_are_the_test_paths_each_once():
    """test-rest-tests and test-notebooks together run every test path of pyproject.toml that
    the whole suite runs, and none twice (a path named on the command line is collected even
    where ``--ignore`` names it, so the parts name their paths)."""
    line = re.search(r"^testpaths = \[(.*)\]$", (ROOT / "pyproject.toml").read_text(), re.M)
    testpaths = re.findall(r'"([^"]+)"', line.group(1))
    assert "notebooks" in testpaths and len(testpaths) >= 3
    out = _dry_run("test-rest")
    parts = re.findall(r'-m pytest -m "not book" (.*)\n', out)
    paths = [p for part in parts for p in part.split() if not p.startswith("--")]
    assert len(parts) == 2 and sorted(paths) == sorted(testpaths), out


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
