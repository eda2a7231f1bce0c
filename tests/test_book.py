"""The book: its sources, a full build, offline math, and a check of the pages in a browser.

The build runs once per test session (a session-scoped fixture of conftest.py) with the README's
command (``jupyter-book build . -W -n --keep-going``) into a temporary directory. The browser
test opens every built page in headless Chromium from the file system, with name resolution
disabled so that nothing can come from the network, and asserts that MathJax typeset the math
and that every image and other resource loaded. Chromium is driven through the DevTools
protocol (``scripts/devtools.py``): each page is waited for until it reports, with a generous
deadline in real time, so a loaded machine makes the check slower, never wrong. It skips, saying
why, when Chromium is missing.
"""

from __future__ import annotations

import html
import json
import re
import shutil
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
import yaml
from devtools import OFFLINE, Browser, DevToolsError

from ftjam.equations import EQUATIONS

ROOT = Path(__file__).resolve().parents[1]
BOOK = ROOT / "book"
MATHJAX = BOOK / "_extra" / "mathjax"
LABELS = [f"eq-{n:02d}" for n in range(1, 21)]

#: Browsers checking pages at once (one per core of a 2-core machine), a tab per page.
BROWSER_WORKERS = 2


def _toc_files():
    """The documents of ``_toc.yml`` in reading order (root first), as paths without suffix."""
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    files = [toc["root"]]
    for part in toc.get("parts", []):
        files += [ch["file"] for ch in part["chapters"]]
    return files


def _source_of(doc):
    for suffix in (".md", ".ipynb"):
        path = ROOT / (doc + suffix)
        if path.exists():
            return path
    return None


def _chapter_text():
    """The book/ chapters (MyST) in toc order, as ``(path, text)``."""
    out = []
    for doc in _toc_files():
        path = _source_of(doc)
        if path is not None and path.suffix == ".md" and path.parent == BOOK:
            out.append((path, path.read_text()))
    return out


# --------------------------------------------------------------------------------------
# Sources: no build needed.
# --------------------------------------------------------------------------------------

_MATH_LABEL = re.compile(r"```\{math\}\n:label: (eq-\d\d)\n")
_FUNC_ROLE = re.compile(r"\{(?:py:)?func\}`~?([\w.]+)`")


def test_every_equation_label_is_defined_once_in_toc_order():
    """eq-01..eq-20 each label one {math} block, in order; the book numbers them (1)..(20)."""
    found = [label for _, text in _chapter_text() for label in _MATH_LABEL.findall(text)]
    assert found == LABELS


def _public_module(obj):
    """The module a reader imports ``obj`` from: its own, or the package whose private room
    (``_name.py``) defines it (``ftjam.failure._case`` -> ``ftjam.failure``)."""
    parts = obj.__module__.split(".")
    cut = next((k for k, part in enumerate(parts) if part.startswith("_")), len(parts))
    return ".".join(parts[:cut])


def test_each_equation_names_exactly_its_registry_functions():
    """After each labelled equation, the '**In ftjam:**' line links the functions of EQUATIONS."""
    for path, text in _chapter_text():
        for match in _MATH_LABEL.finditer(text):
            n = int(match.group(1)[3:])
            rest = text[match.end() :]
            end_of_block = rest.index("```\n") + 4
            after = rest[end_of_block:].lstrip("\n")
            assert after.startswith("**In ftjam:**"), f"{path.name}: eq. ({n}) names no function"
            paragraph = after.split("\n\n", 1)[0]
            named = set(_FUNC_ROLE.findall(paragraph))
            expected = {f"{_public_module(f)}.{f.__name__}" for f in EQUATIONS[n]}
            assert named == expected, f"{path.name}: eq. ({n}) names {named}, registry {expected}"


def test_chapters_cite_every_equation():
    """Every label is also cited with {eq} somewhere in the chapters."""
    text = "".join(t for _, t in _chapter_text())
    for label in LABELS:
        assert f"{{eq}}`{label}`" in text, f"{label} is never cited"


def test_api_page_documents_every_public_module():
    api = "".join(p.read_text() for p in sorted((BOOK / "api").glob("*.md")))
    documented = set(re.findall(r"automodule:: (ftjam[\w.]*)", api))
    # every public module and package (a package's private submodules, ``_name.py``, are
    # documented through the package that re-exports them)
    modules = set()
    for p in (ROOT / "ftjam").rglob("*.py"):
        parts = list(p.relative_to(ROOT).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        if not any(part.startswith("_") for part in parts):
            modules.add(".".join(parts))
    modules.discard("ftjam.manipulators")  # package data: the catalogue's descriptions
    assert {"ftjam", "ftjam.plotting", "ftjam.checks", "ftjam.combination"} <= modules
    assert modules - documented == set(), "modules without an API section"


def _figure_cell(path, name):
    """The caption and alt text of the figure ``name`` of a MyST chapter, whitespace joined."""
    text = path.read_text()
    start = text.index(f"name: {name}\n")
    block = text[text.rindex("```{code-cell}", 0, start) : text.index("\n---\n", start)]
    meta = yaml.safe_load(block.split("---\n", 1)[1])["mystnb"]
    caption = " ".join(meta["figure"]["caption"].split())
    alt = " ".join(meta["image"]["alt"].split())
    return caption, alt


def _quadrant(axis):
    """Where an axis line lands on the book's hemisphere map: "upper-left", "lower-right", ..."""
    from ftjam.plotting import lambert_project

    X, Y = lambert_project(axis)[0]
    return ("upper" if Y > 0 else "lower") + "-" + ("left" if X < 0 else "right")


def _lobe(axis, B):
    """The lobe of the map of ``prod_g |B_g . s|`` an axis line lies in: signs of ``B_g . u``
    for the upper representative ``u`` of the line."""
    from ftjam.plotting import fold_to_upper

    return tuple(np.sign(B @ fold_to_upper(axis)[0]).astype(int).tolist())


def test_example_product_map_caption_and_alt_text_match_the_computed_lobes():
    """Figure fig-example-product-map (many_cases): the caption and the alt text say where the
    star (s_opt) and the square (max-min axis) lie; the computed axes must lie there, in two
    mirror-image lobes, each twin in the other's lobe."""
    import ftjam
    from ftjam.methods import max_min_method

    p_r = np.array([0.300, 0.0, 0.416])
    N_1 = np.array([0, 0.044, 0, -0.973, 0, 0.225])
    N_3 = np.array([0.001, 0, 0.196, 0, -0.981, 0])
    B = np.array([ftjam.backup_row(N_1, p_r), ftjam.backup_row(N_3, p_r)])
    d = np.linalg.norm(B, axis=1) / np.array([1.294, 1.716])
    ex, mm = ftjam.combine(B, d), max_min_method(B, d)
    caption, alt = _figure_cell(BOOK / "many_cases.md", "fig-example-product-map")
    star = re.search(r"\$\\mathbf\{s\}_\{opt\}\$ \(star\) lies in the (\w+-\w+) lobe", caption)
    square = re.search(r"max-min axis \(square\) in the (\w+-\w+) one", caption)
    assert star and square, caption
    assert star.group(1) == _quadrant(ex.s_opt) and square.group(1) == _quadrant(mm.axis)
    alt_star = re.search(r"red star sits in the bright lobe in the (\w+) (\w+)", alt)
    alt_square = re.search(r"green square in the bright lobe in the (\w+) (\w+)", alt)
    assert alt_star and alt_square, alt
    assert "-".join(alt_star.groups()) == _quadrant(ex.s_opt)
    assert "-".join(alt_square.groups()) == _quadrant(mm.axis)
    # two different lobes, mirror images: each axis's twin lies in the other's lobe
    assert _lobe(ex.s_opt, B) != _lobe(mm.axis, B)
    assert _lobe(ex.alternatives[1], B) == _lobe(mm.axis, B)
    assert _lobe(mm.alternatives[1], B) == _lobe(ex.s_opt, B)
    assert "mirror" in caption and "mirror" in alt


def test_the_max_min_twins_are_named_by_one_rule_on_every_page():
    """many_cases computes the max-min pair from the printed null vectors, the example notebook
    from the reconstruction: the same rule picks the same twin, and the other is its mirror."""
    import ftjam
    from ftjam.methods import max_min_method
    from ftjam.model import ACTIVE, EXAMPLE_POSE, LOCATION_A, example_manipulator

    p_r = np.array([0.300, 0.0, 0.416])
    N = [np.array([0, 0.044, 0, -0.973, 0, 0.225]), np.array([0.001, 0, 0.196, 0, -0.981, 0])]
    B = np.array([ftjam.backup_row(n, p_r) for n in N])
    printed = max_min_method(B, np.linalg.norm(B, axis=1) / np.array([1.294, 1.716]))
    model = example_manipulator()
    J = model.branch_jacobians(EXAMPLE_POSE)[0]
    cases = [ftjam.failure_case(J, j, LOCATION_A.p_r(model, EXAMPLE_POSE)) for j in ACTIVE[0]]
    rebuilt = max_min_method([b for b, _ in cases], [dd for _, dd in cases])
    mirror = np.array([1.0, -1.0, 1.0])
    for mm in (printed, rebuilt):
        assert mm.tie and len(mm.alternatives) == 2
        np.testing.assert_allclose(mm.alternatives[1], mm.axis * mirror, atol=1e-6)
    assert np.array_equal(np.sign(printed.axis), np.sign(rebuilt.axis))
    assert np.abs(printed.axis - rebuilt.axis).max() < 2e-3
    notebook = (ROOT / "notebooks" / "example.ipynb").read_text()
    assert "maxmin.alternatives[1:]" in notebook and "tied twin" in notebook
    chapter = (BOOK / "many_cases.md").read_text()
    assert "mm.alternatives[1]" in chapter and "ex_maxmin_twin" in chapter


def test_own_manipulator_imports_location_table_in_a_visible_cell():
    nb = json.loads((ROOT / "notebooks" / "own_manipulator.ipynb").read_text())
    (cell,) = [
        c for c in nb["cells"] if c["cell_type"] == "code" and "location_table" in "".join(
            c["source"]) and "import" in "".join(c["source"])
    ]  # fmt: skip
    tags = cell["metadata"].get("tags", [])
    assert not [t for t in tags if t.startswith(("remove", "hide"))]


def test_mathjax_is_a_local_copy_with_its_licence():
    config = yaml.safe_load((ROOT / "_config.yml").read_text())["sphinx"]["config"]
    assert config["html_extra_path"] == ["book/_extra"]
    path = config["mathjax_path"]
    assert "//" not in path and path.startswith("../mathjax/")
    local = MATHJAX / path.removeprefix("../mathjax/")
    assert local.is_file() and local.stat().st_size > 500_000
    assert "Apache License" in (MATHJAX / "LICENSE").read_text()
    for sub in ("output/chtml/fonts/woff-v2", "input/tex/extensions"):
        assert any((MATHJAX / sub).iterdir()), sub


# --------------------------------------------------------------------------------------
# The build.
# --------------------------------------------------------------------------------------


# The build fixture `built_book` (one build per test session) is in conftest.py.


def _pages(html_dir):
    skip = {"_static", "_sources", "mathjax", "_images"}
    return sorted(
        p for p in html_dir.rglob("*.html") if not skip & set(p.relative_to(html_dir).parts)
    )


def test_build_has_every_equation_with_the_papers_number(built_book):
    text = "".join(p.read_text() for p in _pages(built_book))
    for n, label in enumerate(LABELS, start=1):
        assert f'id="equation-{label}"' in text, f"{label} missing from the built HTML"
        pattern = rf'<span class="eqno">\({n}\)<a class="headerlink" href="#equation-{label}"'
        assert re.search(pattern, text), f"{label} is not numbered ({n})"


def test_build_has_every_toc_document(built_book):
    for doc in _toc_files():
        assert (built_book / f"{doc}.html").is_file(), doc


_LOADED = re.compile(
    r"<(?:script|img|iframe|source|audio|video)\b[^>]*\bsrc=\"([^\"]+)\"|"
    r"<link\b[^>]*\bhref=\"([^\"]+)\"",
)


def test_no_page_loads_anything_from_the_network(built_book):
    """Scripts, styles, fonts and images all come from the build directory (no CDN)."""
    for page in _pages(built_book):
        text = page.read_text()
        for src, href in _LOADED.findall(text):
            url = html.unescape(src or href)
            assert not re.match(r"(https?:)?//", url), f"{page.name} loads {url}"
        assert "cdn.jsdelivr" not in text and "mathjax@" not in text, page.name
    assert (built_book / "mathjax" / "tex-mml-chtml.js").is_file()


def test_build_under_a_non_inline_backend_has_every_numbered_figure(built_book):
    """The session's build runs with ``MPLBACKEND=Agg`` in its environment (conftest.py): every
    figure of a chapter executed by the build is still there, an image in a numbered figure."""
    from conftest import BOOK_BUILD_MPLBACKEND

    assert BOOK_BUILD_MPLBACKEND == "Agg"
    for path, text in _chapter_text():
        names = re.findall(r"^\s+name: (fig-[\w-]+)$", text, re.M)
        if not names or "file_format: mystnb" not in text:
            continue
        page = (built_book / path.relative_to(ROOT)).with_suffix(".html").read_text()
        for name in names:
            figure = re.search(rf'<figure[^>]*id="{name}"[^>]*>(.*?)</figure>', page, re.S)
            assert figure, f"{path.name}: figure {name} is missing"
            assert "<img" in figure.group(1), f"{path.name}: figure {name} has no image"
            assert 'class="caption-number"' in figure.group(1), f"{name} is not numbered"


def test_no_page_shows_a_path_of_the_build_machine(built_book):
    """A documented value must not print where the package was built (a module's repr, say)."""
    for page in _pages(built_book):
        text = html.unescape(page.read_text())
        assert str(ROOT) not in text, f"{page.name} shows the build machine's path {ROOT}"
        assert "<module '" not in text, f"{page.name} shows a module's repr"


def test_the_session_build_draws_each_animation_at_its_frame_count(built_book):
    """The session's build sets ``FTJAM_BOOK_FRAMES`` (conftest.BOOK_BUILD_FRAMES) for the
    chapter's kernels: each animation of after_the_jam has that many frames, fewer than the
    book's own."""
    from conftest import BOOK_BUILD_FRAMES

    page = (built_book / "book" / "after_the_jam.html").read_text()
    blocks = page.split('<div class="ftjam-animation">')[1:]
    assert len(blocks) == 3
    assert [block.count("data:image/png;base64,") for block in blocks] == [BOOK_BUILD_FRAMES] * 3
    source = (ROOT / "book" / "after_the_jam.md").read_text()
    default = re.search(r'os\.environ\.get\("FTJAM_BOOK_FRAMES", "(\d+)"\)', source)
    assert default is not None and 10 <= BOOK_BUILD_FRAMES < int(default.group(1))


def test_text_notebook_chapters_were_executed(built_book):
    """The MyST-NB chapters store no outputs: outputs in their pages prove the build ran them."""
    chapters = [(p, t) for p, t in _chapter_text() if "file_format: mystnb" in t]
    assert chapters
    for path, _ in chapters:
        page = (built_book / path.relative_to(ROOT)).with_suffix(".html").read_text()
        assert 'class="cell_output' in page, f"{path.name} shows no executed output"


# --------------------------------------------------------------------------------------
# The browser.
# --------------------------------------------------------------------------------------

#: Injected first in <head>: records failed loads, then reports images, math and fonts as JSON.
_CHECK_SCRIPT = r"""<script>
(function () {
  var failed = [];
  window.addEventListener("error", function (e) {
    var t = e.target;
    if (t && t !== window && (t.src || t.href)) {
      failed.push(t.tagName + " " + (t.src || t.href));
    }
  }, true);
  var SKIP = {PRE: 1, CODE: 1, SCRIPT: 1, STYLE: 1, TEXTAREA: 1, "MJX-CONTAINER": 1};
  function rawTex() {
    var found = [], walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
    while (walker.nextNode()) {
      var node = walker.currentNode, el = node.parentElement, skip = false;
      for (; el; el = el.parentElement) { if (SKIP[el.tagName]) { skip = true; break; } }
      if (!skip && /\\\(|\\\[|\$\$/.test(node.nodeValue)) {
        found.push(node.nodeValue.slice(0, 80));
      }
    }
    return found;
  }
  function report() {
    var out = {failed: failed, images: [], math: 0, typeset: 0, raw: rawTex(), fonts: [],
               mathjax: !!(window.MathJax && window.MathJax.version)};
    document.querySelectorAll("img").forEach(function (img) {
      out.images.push({src: img.getAttribute("src"), ok: img.complete && img.naturalWidth > 0});
    });
    document.querySelectorAll(".math").forEach(function (m) {
      out.math += 1;
      if (m.querySelector("mjx-container")) { out.typeset += 1; }
    });
    document.fonts.forEach(function (f) {
      if (f.status === "error") { out.fonts.push(f.family); }
    });
    var pre = document.createElement("pre");
    pre.id = "ftjam-browser-check";
    pre.textContent = JSON.stringify(out);
    document.body.appendChild(pre);
  }
  window.addEventListener("load", function () {
    var mj = window.MathJax && window.MathJax.startup && window.MathJax.startup.promise;
    Promise.resolve(mj).then(function () { return document.fonts.ready; })
      .then(function () { setTimeout(report, 500); },
            function (err) { failed.push("MathJax: " + err); report(); });
  });
})();
</script>"""

#: Seconds a page may take to report (load, MathJax, fonts), in real time: generous, for a
#: loaded machine; a page that has not reported by then fails, saying what it was doing.
PAGE_TIMEOUT = 300

_REPORT_TEXT = """(() => {
  const el = document.getElementById("ftjam-browser-check");
  return el ? el.textContent : null;
})()"""

_STATE = """JSON.stringify({readyState: document.readyState,
  mathjax: !!(window.MathJax && window.MathJax.startup)})"""


def report_of(browser, page, timeout=PAGE_TIMEOUT):
    """Open the page file in a new tab of ``browser`` and wait for its report (real time).

    Returns the report (the JSON of the element ``#ftjam-browser-check`` that the page's check
    script adds), or ``{"error": reason}`` when none came within ``timeout`` seconds (with the
    document's state then) or the browser failed.
    """
    try:
        tab = browser.new_page()
    except DevToolsError as exc:
        return {"error": f"no tab: {exc}"}
    try:
        tab.navigate(Path(page).resolve().as_uri())
        text = tab.wait_for(_REPORT_TEXT, timeout)
        if text is None:
            return {"error": f"no report within {timeout} s (then: {tab.evaluate(_STATE)})"}
        return json.loads(text)
    except (DevToolsError, ValueError) as exc:
        return {"error": f"{type(exc).__name__}: {exc}"}
    finally:
        try:
            tab.close()
        except DevToolsError:
            pass


def check_page(chromium, page, profile, timeout=PAGE_TIMEOUT):
    """The report of one page file (:func:`report_of`), in a headless Chromium of its own."""
    with Browser(chromium, profile, flags=[OFFLINE]) as browser:
        return report_of(browser, page, timeout)


def check_pages(chromium, pages, profile, workers=BROWSER_WORKERS, timeout=PAGE_TIMEOUT):
    """The reports of many page files, in their order: ``workers`` browsers, one tab per page.

    A browser that died (its pages then report the error) is replaced for the pages after.
    """
    pages = list(pages)
    reports = [None] * len(pages)
    todo = iter(range(len(pages)))
    lock = threading.Lock()

    def work(w):
        browser, started = None, 0
        try:
            while True:
                with lock:
                    k = next(todo, None)
                if k is None:
                    return
                if browser is None or browser.poll() is not None:
                    if browser is not None:
                        browser.close()
                    started += 1
                    browser = Browser(chromium, Path(profile) / f"{w}-{started}", flags=[OFFLINE])
                reports[k] = report_of(browser, pages[k], timeout)
        finally:
            if browser is not None:
                browser.close()

    with ThreadPoolExecutor(max_workers=workers) as pool:
        list(pool.map(work, range(workers)))
    return reports


def page_problems(name, rep):
    """What is wrong with one page's report (a list of sentences; empty when nothing)."""
    if "error" in rep:
        return [f"page {name}: {rep['error']}"]
    problems = [f"{name}: failed to load {what}" for what in rep["failed"]]
    problems += [f"{name}: image did not load: {im['src']}" for im in rep["images"] if not im["ok"]]
    problems += [f"{name}: font failed: {family}" for family in rep["fonts"]]
    problems += [f"{name}: raw TeX left: {snippet!r}" for snippet in rep["raw"]]
    if rep["math"] and not rep["mathjax"]:
        problems.append(f"{name}: has math but MathJax did not load")
    if rep["typeset"] != rep["math"]:
        problems.append(f"{name}: {rep['math'] - rep['typeset']} of {rep['math']} math untypeset")
    return problems


def _site_with_check_script(built_book, site):
    """A copy of the built book whose every page runs :data:`_CHECK_SCRIPT` first; its pages."""
    shutil.copytree(built_book, site)
    pages = _pages(site)
    for page in pages:
        text = page.read_text()
        page.write_text(text.replace("<head>", "<head>\n" + _CHECK_SCRIPT, 1))
    return pages


@pytest.mark.parametrize("ci", [None, "true", "1", "yes"])
def test_browser_tests_skip_only_when_chromium_is_absent_whatever_ci(monkeypatch, ci):
    from conftest import CHROMIUM_MISSING, chromium_or_skip

    if ci is None:
        monkeypatch.delenv("CI", raising=False)
    else:
        monkeypatch.setenv("CI", ci)
    monkeypatch.setattr(shutil, "which", lambda name: None)
    with pytest.raises(pytest.skip.Exception, match="Chromium not found") as skipped:
        chromium_or_skip()
    assert str(skipped.value.msg) == CHROMIUM_MISSING
    monkeypatch.setattr(shutil, "which", lambda name: f"/opt/bin/{name}")
    assert chromium_or_skip() == "/opt/bin/chromium"


def _stand_in_page(tmp_path, delay_ms):
    """A page whose check script reports ``delay_ms`` after its load (never, for None)."""
    page = tmp_path / "stand-in.html"
    report = 'var p = document.createElement("pre"); p.id = "ftjam-browser-check";'
    report += " p.textContent = JSON.stringify({failed: [], late: true});"
    report += " document.body.appendChild(p);"
    script = "" if delay_ms is None else (
        f'window.addEventListener("load", function () {{ setTimeout(function () {{ {report} }},'
        f" {delay_ms}); }});"
    )  # fmt: skip
    page.write_text(f"<html><head><script>{script}</script></head><body>page</body></html>")
    return page


@pytest.mark.browser
def test_check_page_waits_for_a_late_report_in_real_time(chromium, tmp_path):
    """A page that reports 3 s after its load is waited for: the report comes, and no sooner
    than 3 s of real time (a virtual-time budget would have run the page's clock ahead)."""
    page = _stand_in_page(tmp_path, 3000)
    t0 = time.monotonic()
    rep = check_page(chromium, page, tmp_path / "profile", timeout=120)
    assert rep == {"failed": [], "late": True}
    assert time.monotonic() - t0 >= 3.0


def test_a_poll_that_meets_a_navigation_polls_again():
    """The book's root page redirects: an evaluation under way when the tab navigates is
    answered "Inspected target navigated or closed" (this failed the check of index.html on a
    loaded machine) or "Cannot find context"; the wait polls again. Other errors still end it."""
    from devtools import Page

    class _Browser:
        _dead = None

    def page_answering(*answers):
        page, todo = Page(_Browser(), "target", "session"), list(answers)

        def evaluate(expression, timeout):
            answer = todo.pop(0)
            if isinstance(answer, Exception):
                raise answer
            return answer

        page.evaluate = evaluate
        return page

    navigated = DevToolsError("Runtime.evaluate: Inspected target navigated or closed")
    lost = DevToolsError("Runtime.evaluate: Cannot find context with specified id")
    page = page_answering(None, navigated, lost, None, '{"report": 1}')
    assert page.wait_for("report()", 60, interval=0) == '{"report": 1}'
    with pytest.raises(DevToolsError, match="threw"):
        page_answering(DevToolsError("'report()' threw: boom")).wait_for("report()", 60)


@pytest.mark.browser
def test_check_page_follows_a_redirect_to_the_page_that_reports(chromium, tmp_path):
    """As the book's root index.html does: the page redirects while it is being polled; the
    report of the page it leads to comes back."""
    target = _stand_in_page(tmp_path, 1000)
    page = tmp_path / "index.html"
    redirect = f'setTimeout(function () {{ location.replace("{target.name}"); }}, 200);'
    page.write_text(
        f"<html><head><script>{redirect}</script></head><body>redirecting</body></html>"
    )
    rep = check_page(chromium, page, tmp_path / "profile", timeout=120)
    assert rep == {"failed": [], "late": True}


@pytest.mark.browser
def test_check_page_gives_up_at_its_deadline_and_says_why(chromium, tmp_path):
    page = _stand_in_page(tmp_path, None)
    rep = check_page(chromium, page, tmp_path / "profile", timeout=2)
    assert rep["error"].startswith("no report within 2 s (then: "), rep
    assert '"readyState":"complete"' in rep["error"]


@pytest.mark.browser
def test_pages_in_a_browser_typeset_math_and_load_every_image(built_book, chromium, tmp_path):
    """Every page, in BROWSER_WORKERS browsers (more Chromiums starve a loaded machine), each
    page waited for until it reports."""
    site = tmp_path / "html"
    pages = _site_with_check_script(built_book, site)
    reports = check_pages(chromium, pages, tmp_path / "profiles")
    problems = []
    n_math = n_images = 0
    for page, rep in zip(pages, reports, strict=True):
        problems += page_problems(page.relative_to(site).as_posix(), rep)
        if "error" not in rep:
            n_math += rep["math"]
            n_images += len(rep["images"])
    print(f"browser check: {len(pages)} pages, {n_math} math elements, {n_images} images")
    assert not problems, "\n".join(problems)
    assert n_math > 0


#: The API pages that gave no report under load when the check read a virtual-time budget.
FAILED_UNDER_LOAD = ("description", "reproduction")


def _heaviest_pages(site):
    """A few of the heaviest pages: the general and the module index, the search page, the API
    pages that failed under load (:data:`FAILED_UNDER_LOAD`) and the two largest, and the
    chapter with the most math. (Every page is checked by
    :func:`test_pages_in_a_browser_typeset_math_and_load_every_image`.)"""
    indexes = [site / name for name in ("genindex.html", "py-modindex.html", "search.html")]
    api = sorted((site / "book" / "api").glob("*.html"), key=lambda p: -p.stat().st_size)
    api = [p for p in api if p.stem in FAILED_UNDER_LOAD] + [
        p for p in api if p.stem not in FAILED_UNDER_LOAD
    ][:2]
    chapters = [p for p in _pages(site / "book") if "api" not in p.relative_to(site).parts]
    most_math = max(chapters, key=lambda p: p.read_text().count('class="math'))
    return indexes + api + [most_math]


@pytest.mark.browser
def test_the_heaviest_pages_report_with_every_core_busy(built_book, chromium, tmp_path):
    """Beside a CPU-bound process (with the check's browsers and, in ``make test``, the other
    parts, every core is busy), the heaviest pages still report and pass: the check waits for
    each page, not for a clock."""
    site = tmp_path / "html"
    _site_with_check_script(built_book, site)
    pages = _heaviest_pages(site)
    assert len(pages) == 8 and all(page.is_file() for page in pages), pages
    busy = [subprocess.Popen([sys.executable, "-c", "while True: pass"])]
    try:
        reports = check_pages(chromium, pages, tmp_path / "profiles")
    finally:
        for proc in busy:
            proc.kill()
            proc.wait()
    problems = [
        problem
        for page, rep in zip(pages, reports, strict=True)
        for problem in page_problems(page.relative_to(site).as_posix(), rep)
    ]
    assert not problems, "\n".join(problems)
    assert sum(rep["typeset"] for rep in reports) > 0
