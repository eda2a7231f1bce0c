"""Exercises, learning objectives, check-your-understanding and summaries of every chapter.

From the sources: every chapter of the Theory, Example, Derivations and Beyond parts has at
least three sphinx-exercise exercises, each labelled by difficulty and kind and with exactly one
folded solution; a third of them are by hand; code that belongs to a solution sits inside a
gated solution (``solution-start`` ... ``solution-end``). From the built book: no solution code
and no output of the exercise sections is visible outside a folded solution. And the build
without solutions (``FTJAM_HIDE_SOLUTIONS=1``) leaves every solution out, gated ones included.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from bs4 import BeautifulSoup

ROOT = Path(__file__).resolve().parents[1]

#: Parts whose chapters must have exercises.
EXERCISE_PARTS = ("Theory", "The paper's example", "Derivations", "Beyond the paper")
#: Parts whose chapters must have objectives, check-your-understanding and a summary.
TEACHING_PARTS = ("The problem", *EXERCISE_PARTS, "For the classroom")
#: Pages of the teaching parts that are not chapters for students.
NOT_CHAPTERS = {"book/instructor"}

#: The tag of an exercise's check cell (``scripts/make_exercise_keys.py``).
CHECK_TAG = "exercise-check"

TITLE = re.compile(r"^(★{1,3}) · (by hand|compute|prove|explore)$")
_EXERCISE = re.compile(r"^:::\{exercise\} (.*)\n:label: ([\w-]+)\n", re.M)
_SOLUTION = re.compile(r"^:::\{(solution|solution-start)\} ([\w-]+)\n((?::\w+:.*\n)*)", re.M)


def _chapters(parts):
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    captions = [p["caption"] for p in toc["parts"]]
    assert set(parts) <= set(captions), f"parts missing from _toc.yml: {set(parts) - set(captions)}"
    docs = [ch["file"] for p in toc["parts"] if p["caption"] in parts for ch in p["chapters"]]
    return [d for d in docs if d not in NOT_CHAPTERS]


def _path(doc):
    for suffix in (".md", ".ipynb"):
        if (ROOT / (doc + suffix)).exists():
            return ROOT / (doc + suffix)
    raise AssertionError(f"{doc} has no source")


def _blocks(doc):
    """The chapter as a list of ``(kind, text, tags)``: one per notebook cell, or for a MyST
    chapter one markdown block between code cells and one per code cell."""
    path = _path(doc)
    if path.suffix == ".ipynb":
        nb = json.loads(path.read_text())
        return [
            (c["cell_type"], "".join(c["source"]), c.get("metadata", {}).get("tags", []))
            for c in nb["cells"]
        ]
    text = path.read_text()
    out, pos = [], 0
    for m in re.finditer(r"^```\{code-cell\}[^\n]*\n(.*?)^```\n", text, re.M | re.S):
        out.append(("markdown", text[pos : m.start()], []))
        body = m.group(1)
        out.append(("code", body, _cell_tags(body)))
        pos = m.end()
    out.append(("markdown", text[pos:], []))
    return out


def _cell_tags(body):
    """The tags of a MyST code cell: its ``:tags: [...]`` line or its YAML front matter's."""
    if body.startswith("---\n"):
        front = yaml.safe_load(body[4 : body.index("\n---\n") + 1]) or {}
        return [str(t) for t in front.get("tags", [])]
    tags = re.match(r":tags: \[(.*?)\]\n", body)
    return [t.strip() for t in tags.group(1).split(",")] if tags else []


def _markdown(doc):
    return "\n".join(t for kind, t, _ in _blocks(doc) if kind == "markdown")


def _exercises(doc):
    return _EXERCISE.findall(_markdown(doc))


@pytest.mark.parametrize("doc", _chapters(EXERCISE_PARTS))
def test_chapter_has_three_labelled_exercises(doc):
    found = _exercises(doc)
    assert len(found) >= 3, f"{doc}: {len(found)} exercises"
    for title, label in found:
        assert TITLE.match(title), f"{doc}: exercise {label} title {title!r} gives no stars/kind"
        assert label.startswith("ex-"), label


def test_labels_are_unique_and_a_third_are_by_hand():
    found = [ex for doc in _chapters(EXERCISE_PARTS) for ex in _exercises(doc)]
    labels = [label for _, label in found]
    assert len(labels) == len(set(labels)), "duplicate exercise labels"
    by_hand = sum(TITLE.match(title).group(2) == "by hand" for title, _ in found)
    assert 3 * by_hand >= len(found), f"{by_hand} of {len(found)} exercises are by hand"
    kinds = {TITLE.match(title).group(2) for title, _ in found}
    assert kinds == {"by hand", "compute", "prove", "explore"}


@pytest.mark.parametrize("doc", _chapters(EXERCISE_PARTS))
def test_every_exercise_has_one_folded_solution(doc):
    text = _markdown(doc)
    solutions = _SOLUTION.findall(text)
    labels = [label for _, label in _exercises(doc)]
    assert sorted(label for _, label, _ in solutions) == sorted(labels), doc
    for _, label, options in solutions:
        assert ":class: dropdown" in options, f"{doc}: the solution to {label} is not folded"
    assert "{dropdown} Solution" not in text, f"{doc}: an old-style dropdown solution is left"


@pytest.mark.parametrize("doc", _chapters(EXERCISE_PARTS))
def test_solution_code_is_inside_a_gated_solution(doc):
    """After the exercises heading, every code cell that is shown belongs to a gated solution,
    and every gated solution's code cell is tagged ``solution`` (so the HTML check finds it)."""
    blocks = _blocks(doc)
    start = next(k for k, (kind, t, _) in enumerate(blocks) if "## Exercises" in t)
    inside = False
    n_code = 0
    for kind, text, tags in blocks[start:]:
        if kind == "markdown":
            for m in re.finditer(r"^:::\{(solution-start|solution-end)\}", text, re.M):
                opening = m.group(1) == "solution-start"
                assert inside != opening, f"{doc}: unbalanced gated solution"
                inside = opening
            continue
        if "remove-cell" in tags:
            continue
        if CHECK_TAG in tags:
            assert not inside, f"{doc}: a check cell inside a solution"
            continue
        assert inside, f"{doc}: a code cell of the exercise section is outside a solution"
        assert "solution" in tags, f"{doc}: a solution's code cell is not tagged 'solution'"
        n_code += 1
    assert not inside, f"{doc}: a gated solution is not closed"
    assert n_code >= 1, f"{doc}: no solution runs code"


@pytest.mark.parametrize("doc", _chapters(TEACHING_PARTS))
def test_chapter_has_objectives_checks_and_summary(doc):
    text = _markdown(doc).strip()
    h1 = re.search(r"^# .*\n", text, re.M)
    assert h1 is not None, doc
    after_title = text[h1.end() :].lstrip()
    assert after_title.startswith(":::{admonition} Learning objectives"), (
        f"{doc}: no learning objectives right after the title"
    )
    cyu = text.find("::::{admonition} Check your understanding")
    summary = text.rfind(":::{admonition} Summary")
    assert 0 < cyu < summary, f"{doc}: check-your-understanding must come before the summary"
    assert text[cyu:summary].count(":::{admonition} Answer\n   :class: dropdown") >= 3, (
        f"{doc}: fewer than 3 questions"
    )
    assert text.endswith(":::") and text[summary:].count(":::") == 2, f"{doc}: summary not last"


# --------------------------------------------------------------------------------------
# The built book.
# --------------------------------------------------------------------------------------


def _solution_code_cells(doc):
    return sum(
        1
        for kind, _, tags in _blocks(doc)
        if kind == "code" and "solution" in tags and "remove-cell" not in tags
    )


def _in_check_cell(element):
    return any(f"tag_{CHECK_TAG}" in (parent.get("class") or []) for parent in element.parents)


def _in_folded_solution(element):
    for parent in element.parents:
        classes = parent.get("class") or []
        if "solution" in classes and "admonition" in classes:
            return "dropdown" in classes
    return False


@pytest.mark.parametrize("doc", _chapters(EXERCISE_PARTS))
def test_no_solution_output_is_visible_outside_its_toggle(built_book, doc):
    page = BeautifulSoup((built_book / f"{doc}.html").read_text(), "html.parser")
    main = page.find("main") or page
    cells = main.select("div.cell.tag_solution")
    assert len(cells) == _solution_code_cells(doc), f"{doc}: solution cells missing in the page"
    for cell in cells:
        assert _in_folded_solution(cell), f"{doc}: solution code outside its folded solution"
    solutions = main.select("div.solution.admonition")
    assert len(solutions) == len(_exercises(doc))
    assert solutions and all("dropdown" in s["class"] for s in solutions), (
        f"{doc}: unfolded solution"
    )
    section = main.find("section", id="exercises")
    assert section is not None, f"{doc}: no Exercises section"
    outputs = section.select("div.cell_output")
    assert outputs, f"{doc}: no solution output at all"
    for output in outputs:
        if _in_check_cell(output):
            continue  # the check cell's "not answered yet"
        assert _in_folded_solution(output), f"{doc}: an output of the exercises is visible"
    # sphinx-togglebutton folds `.dropdown` admonitions in the browser.
    scripts = " ".join(s.get("src", "") for s in page.find_all("script"))
    assert "togglebutton" in scripts, f"{doc}: the toggle script is not loaded"


def test_instructor_and_reference_pages_are_linked_from_the_intro(built_book):
    intro = (built_book / "book" / "intro.html").read_text()
    for page in ("notation", "glossary", "algorithm", "instructor"):
        assert f'href="{page}.html' in intro, f"intro does not link {page}"


# --------------------------------------------------------------------------------------
# The build without solutions, on a small book with the same extensions.
# --------------------------------------------------------------------------------------

_MINI = """\
---
file_format: mystnb
kernelspec:
  name: python3
  display_name: Python 3
---
# Mini

:::{exercise} ★ · by hand
:label: ex-mini-1
One plus one?
:::

:::{solution-start} ex-mini-1
:class: dropdown
:::

GATED-TEXT

```{code-cell} ipython3
:tags: [solution]
print("GATED" + "-OUTPUT")
```

:::{solution-end}
:::

:::{exercise} ★★ · prove
:label: ex-mini-2
Why?
:::

:::{solution} ex-mini-2
:class: dropdown
PLAIN-SOLUTION
:::

AFTER-THE-EXERCISES
"""


def _build_mini(tmp_path, hide):
    src = tmp_path / ("hidden" if hide else "shown")
    (src / "_ext").mkdir(parents=True)
    shutil.copy(ROOT / "book" / "_ext" / "ftjam_sphinx.py", src / "_ext")
    config = yaml.safe_load((ROOT / "_config.yml").read_text())
    mini = {
        "title": "mini",
        "execute": {"execute_notebooks": "force"},
        "parse": config["parse"],
        "sphinx": {
            "extra_extensions": config["sphinx"]["extra_extensions"],
            "local_extensions": {"ftjam_sphinx": "_ext"},
        },
    }
    (src / "_config.yml").write_text(yaml.safe_dump(mini))
    (src / "_toc.yml").write_text("format: jb-book\nroot: index\n")
    (src / "index.md").write_text(_MINI)
    env = dict(os.environ)
    env.pop("FTJAM_HIDE_SOLUTIONS", None)
    if hide:
        env["FTJAM_HIDE_SOLUTIONS"] = "1"
    jupyter_book = Path(sys.executable).with_name("jupyter-book")
    cmd = [str(jupyter_book), "build", str(src), "-W", "-n", "--keep-going"]
    result = subprocess.run(cmd, cwd=src, env=env, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, (result.stdout + result.stderr)[-4000:]
    return (src / "_build" / "html" / "index.html").read_text()


def test_build_without_solutions_leaves_every_solution_out(tmp_path):
    shown = _build_mini(tmp_path, hide=False)
    hidden = _build_mini(tmp_path, hide=True)
    for text in ("GATED-TEXT", "GATED-OUTPUT", "PLAIN-SOLUTION"):
        assert text in shown and text not in hidden, text
    for text in ("One plus one?", "Why?", "AFTER-THE-EXERCISES"):
        assert text in shown and text in hidden, text


def test_interactive_notebook_shows_the_default_figure(built_book):
    """The widget needs a kernel; the book shows the figure and numbers for the defaults."""
    page = BeautifulSoup((built_book / "notebooks" / "interactive.html").read_text(), "html.parser")
    images = [img for img in page.select("div.cell_output img") if img.get("src", "")]
    assert len(images) == 1, "the default figure is missing"
    assert "f     =" in page.get_text(), "the default numbers are missing"
    assert "widget-view" not in str(page) and "require.js" not in str(page)


# --------------------------------------------------------------------------------------
# The checks of the exercises (ftjam.exercises, scripts/make_exercise_keys.py).
# --------------------------------------------------------------------------------------

#: How many exercises must carry a check (issue: at least 40 of the 63).
MIN_CHECKED = 40
_CHECK_SOURCE = re.compile(
    r'from ftjam\.exercises import check\n\ncheck\("(ex-[\w-]+)", \.\.\.\)  '
    r"# your answer in place of \.\.\.\n?"
)


def _check_cells(doc):
    """``[(label, index of the cell's block)]`` of the check cells of a chapter."""
    out = []
    for k, (kind, text, tags) in enumerate(_blocks(doc)):
        if kind == "code" and CHECK_TAG in tags:
            body = re.sub(r"^:tags: \[.*?\]\n", "", text) if _path(doc).suffix == ".md" else text
            m = _CHECK_SOURCE.fullmatch(body)
            assert m, f"{doc}: a check cell is not the one-line call with ...: {text!r}"
            out.append((m.group(1), k))
    return out


def _stored_keys():
    return json.loads((ROOT / "ftjam" / "exercises" / "keys.json").read_text())["exercises"]


@pytest.mark.parametrize("doc", _chapters(EXERCISE_PARTS))
def test_check_cells_sit_between_their_exercise_and_its_solution(doc):
    blocks = _blocks(doc)
    for label, k in _check_cells(doc):
        before = "\n".join(t for kind, t, _ in blocks[:k] if kind == "markdown")
        after = "\n".join(t for kind, t, _ in blocks[k:] if kind == "markdown")
        assert label in [name for _, name in _EXERCISE.findall(before)], (
            f"{doc}: the check of {label} comes before its exercise"
        )
        nxt = re.search(r"^:::\{(solution-start|solution)\}.*$", after, re.M)
        assert nxt and nxt.group(0) == f":::{{solution-start}} {label}", (
            f"{doc}: the check of {label} is not followed by its solution"
        )


def test_at_least_forty_exercises_carry_a_check_and_every_check_has_a_key():
    checked = [label for doc in _chapters(EXERCISE_PARTS) for label, _ in _check_cells(doc)]
    assert len(checked) == len(set(checked)), "an exercise with two check cells"
    assert len(checked) >= MIN_CHECKED, f"{len(checked)} exercises carry a check"
    assert sorted(checked) == sorted(_stored_keys()), "keys.json out of step with the check cells"


@pytest.fixture(scope="module")
def solution_answers(book_build):
    """Every solution's computed answer: the chapters' from the session's book build (its
    kernels record them: the answers of the executions the book shows), the notebooks' (which
    the build does not execute) from their nbval run in this session when there was one (its
    kernels record them too), else from one run of each.

    The three tests that use it are marked ``book`` (they run in test-book, with the build).
    """
    import make_exercise_keys

    from conftest import BOOK_ANSWER_LOG

    log = book_build / BOOK_ANSWER_LOG
    paths = make_exercise_keys.sources()
    chapters = [p for p in paths if p.suffix == ".md"]
    recorded = {p: make_exercise_keys.recorded_answers(p, log) for p in chapters}
    missing = [p.name for p, found in recorded.items() if found is None]
    assert not missing, f"the book build recorded no complete run of {missing}"
    # the notebooks' answers as nbval's kernels recorded them in this run (the root conftest.py),
    # when nbval ran them before (``make test`` runs them first); the others are executed
    nbval_log = os.environ[make_exercise_keys.ANSWER_LOG_ENV]
    for p in paths:
        if p.suffix == ".ipynb":
            found = make_exercise_keys.recorded_answers(p, nbval_log)
            if found is not None:
                recorded[p] = found
    return make_exercise_keys.collect_answers(recorded=recorded)


@pytest.mark.book
@pytest.mark.slow
def test_the_stored_keys_are_made_from_the_solutions(solution_answers):
    """Regenerated from the solutions the keys equal the stored file, so none is typed by hand."""
    import make_exercise_keys

    stored = (ROOT / "ftjam" / "exercises" / "keys.json").read_text()
    assert make_exercise_keys.dumps(make_exercise_keys.make_keys(solution_answers)) == stored


@pytest.mark.book
@pytest.mark.slow
def test_every_solution_passes_its_own_check_and_a_perturbed_value_does_not(solution_answers):
    from ftjam.checks import EXERCISE_CLOSE
    from ftjam.exercises import check

    assert len(solution_answers) >= MIN_CHECKED
    for label, record in solution_answers.items():
        value = np.asarray(record["value"])
        assert check(label, value).verdict == "correct", label
        assert check(label, value.tolist()).verdict == "correct", label
        # a slip of the last digits: three steps of the exercise's tolerance
        slip = (1.0 + record["rtol"]) ** 3.5
        assert check(label, value * slip).verdict == "close", label
        # a wrong value: three steps of the close level
        wrong = (1.0 + EXERCISE_CLOSE * record["rtol"]) ** 3.5
        assert check(label, value * wrong).verdict == "not yet", label
        # the wrong sign: a classic slip for rates and signed lengths, no slip for an axis
        expected = "correct" if record["sense"] == "free" else "wrong sign"
        assert check(label, -value).verdict == expected, label


def _renderings(value):
    """The ways a number is printed with 3 to 6 significant digits (its magnitude)."""
    v = abs(float(value))
    return {f"{v:#.{digits}g}" for digits in range(3, 7)}


def _appears(text, value):
    return any(
        re.search(r"(?<![\d.])" + re.escape(s) + r"(?!\d)", text) for s in _renderings(value)
    )


def _leaks(text, values):
    """Whether ``text`` gives the answer away: every nonzero component of it printed there,
    at some rounding level (the data an exercise gives may be one component of its answer)."""
    nonzero = [v for v in values if abs(v) > 1e-12]
    return bool(nonzero) and all(_appears(text, v) for v in nonzero)


def test_the_leak_search_finds_a_printed_answer_at_any_rounding_level():
    assert _leaks("the axis is (0.972, 0, -0.234)", [0.97213, 0.0, -0.2343])
    assert (
        _leaks("f = 2.000", [2.0]) and _leaks("f = 2.00", [2.0]) and _leaks("1.23457", [1.234567])
    )
    assert not _leaks("f = 2", [2.0]) and not _leaks("12.00 and 2.005", [2.0])
    assert not _leaks("(0, 1, 0.416)", [1.0, 0.416])  # one component given as data only


@pytest.fixture(scope="module")
def built_without_solutions(tmp_path_factory, book_build):
    """The HTML of the whole book built without solutions (``make book-nosolutions``).

    Built with the session's settings, from the session build's execution cache: leaving the
    solutions out happens in Sphinx, after execution, so the chapters' cells are the same and
    each chapter's stored execution is reused instead of being run a second time.
    """
    from conftest import BOOK_BUILD_FRAMES, BOOK_BUILD_MPLBACKEND

    out = tmp_path_factory.mktemp("nosolutions")
    cache = book_build / "_build" / ".jupyter_cache"
    assert cache.is_dir(), "the session build left no execution cache"
    shutil.copytree(cache, out / "_build" / ".jupyter_cache")
    jupyter_book = Path(sys.executable).with_name("jupyter-book")
    cmd = [str(jupyter_book), "build", str(ROOT), "--path-output", str(out), "-W", "-n"]
    env = {**os.environ, "FTJAM_HIDE_SOLUTIONS": "1", "MPLBACKEND": BOOK_BUILD_MPLBACKEND}
    env["FTJAM_BOOK_FRAMES"] = str(BOOK_BUILD_FRAMES)
    result = subprocess.run(
        cmd + ["--keep-going"], cwd=ROOT, env=env, capture_output=True, text=True, timeout=1800
    )
    assert result.returncode == 0, (result.stdout + result.stderr)[-4000:]
    return out / "_build" / "html"


@pytest.mark.book
@pytest.mark.slow
def test_no_expected_value_appears_in_the_book_without_solutions(
    built_without_solutions, solution_answers
):
    """The checks stay, the solutions go, and no answer is printed in an exercises section."""
    by_doc = {}
    for label, record in solution_answers.items():
        by_doc.setdefault(Path(record["source"]).with_suffix("").as_posix(), []).append(
            (label, record["value"])
        )
    for doc, found in by_doc.items():
        page = BeautifulSoup((built_without_solutions / f"{doc}.html").read_text(), "html.parser")
        section = page.find("section", id="exercises")
        assert not section.select("div.solution"), f"{doc}: a solution is left"
        checks = section.select(f"div.cell.tag_{CHECK_TAG}")
        assert len(checks) == len(found), f"{doc}: check cells missing"
        for cell in checks:
            assert "not answered yet" in cell.select_one("div.cell_output").get_text()
        text = section.get_text(" ")
        for label, values in found:
            assert not _leaks(text, values), f"{doc}: the answer to {label} is printed"


def test_check_outputs_are_hidden_in_print():
    """The PDF (printed by Chromium, print media) shows a check's call without its output."""
    css = (ROOT / "book" / "_ext" / "static" / "ftjam-print.css").read_text()
    rule = re.search(r"@media print\s*\{(.*)\}", css, re.S).group(1)
    assert re.search(
        rf"div\.cell\.tag_{CHECK_TAG}\s+div\.cell_output\s*\{{\s*display:\s*none", rule
    )


@pytest.mark.browser
def test_print_media_hides_a_check_cells_output(chromium, tmp_path):
    """Chromium prints (as ``scripts/build_pdf.py`` does) a page with the book's print style:
    the check's call is in the PDF, its output is not, and without the style it is."""
    from devtools import OFFLINE, Browser
    from pypdf import PdfReader

    css = ROOT / "book" / "_ext" / "static" / "ftjam-print.css"
    cell = (
        f'<div class="cell tag_{CHECK_TAG} docutils container">'
        '<div class="cell_input"><pre>check("ex-sc-ratio", ...)  # CALL-TEXT</pre></div>'
        '<div class="cell_output"><pre>OUTPUT-TEXT: not answered yet</pre></div></div>'
    )
    texts = {}
    for styled in (True, False):
        link = f'<link rel="stylesheet" href="{css.as_uri()}">' if styled else ""
        page = tmp_path / f"page-{styled}.html"
        page.write_text(f"<html><head>{link}</head><body>{cell}</body></html>")
        with Browser(chromium, str(tmp_path / f"profile-{styled}"), flags=[OFFLINE]) as browser:
            tab = browser.new_page()
            tab.navigate(page.as_uri())
            assert tab.wait_for('document.readyState === "complete"', 60)
            tab.print_pdf(tmp_path / f"page-{styled}.pdf")
        reader = PdfReader(tmp_path / f"page-{styled}.pdf")
        texts[styled] = " ".join(p.extract_text() or "" for p in reader.pages)
    assert "CALL-TEXT" in texts[True] and "OUTPUT-TEXT" not in texts[True]
    assert "CALL-TEXT" in texts[False] and "OUTPUT-TEXT" in texts[False]


def test_check_cells_show_not_answered_yet_in_the_book(built_book):
    for doc in _chapters(EXERCISE_PARTS):
        cells = _check_cells(doc)
        page = BeautifulSoup((built_book / f"{doc}.html").read_text(), "html.parser")
        shown = page.select(f"div.cell.tag_{CHECK_TAG}")
        assert len(shown) == len(cells), doc
        for cell in shown:
            assert not _in_folded_solution(cell), f"{doc}: a check cell inside a solution"
            assert "not answered yet" in cell.select_one("div.cell_output").get_text(), doc
        css = [link.get("href", "") for link in page.find_all("link")]
        assert any("ftjam-print.css" in href for href in css), f"{doc}: no print style"


@pytest.mark.browser
def test_the_pdf_shows_the_check_calls_without_their_output(book_pdf):
    from conftest import pdf_page_texts

    text = " ".join(pdf_page_texts(book_pdf))
    checked = sum(len(_check_cells(doc)) for doc in _chapters(EXERCISE_PARTS))
    assert text.count("your answer in place of") >= checked
    assert "not answered yet: replace" not in text  # the output of a check cell
