"""Build one PDF of the whole book, offline, with the math typeset.

Usage (from the repository root; ``make pdf`` runs it)::

    .venv/bin/python scripts/build_pdf.py --output _build/pdf/ftjam-book.pdf

Two steps:

1. ``jupyter-book build . --builder singlehtml -W -n --keep-going``: the whole book as one HTML
   page (into ``<path-output>/_build/singlehtml``, printed from ``ftjam-book.html`` there).
   Run after ``make book`` with the same ``--path-output``, Sphinx reuses the environment of
   that build and only writes the page.
2. Headless Chromium, driven through the DevTools protocol (``scripts/devtools.py``), opens the
   page from the file system, with name resolution disabled so that nothing comes from the
   network, waits until MathJax (the copy kept in the repository) has typeset the math, the
   fonts are loaded and every image is decoded, and prints the page to PDF
   (``Page.printToPDF``). The wait is for the page, with a generous deadline in real time,
   not for a clock. Figure and equation numbers are part of the HTML, so they survive.
"""

from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
import tempfile
from pathlib import Path

from devtools import OFFLINE, Browser, find_chromium

ROOT = Path(__file__).resolve().parents[1]

#: Seconds the page may take to load and typeset its math before the PDF fails (real time).
TYPESET_TIMEOUT = 600

#: True once the page is loaded, MathJax has typeset it, the fonts are in and every image is
#: decoded (MathJax's startup promise resolves after the first typesetting).
_READY_TO_PRINT = """(async () => {
  if (document.readyState !== "complete") { return false; }
  const mj = window.MathJax;
  if (!(mj && mj.startup && mj.startup.promise)) { return false; }
  await mj.startup.promise;
  await document.fonts.ready;
  return Array.from(document.images).every((img) => img.complete);
})()"""

_STATE = """JSON.stringify({readyState: document.readyState,
  mathjax: !!(window.MathJax && window.MathJax.startup),
  images: Array.from(document.images).filter((img) => !img.complete).length})"""


def build_singlehtml(path_output=ROOT):
    """Build the book as one HTML page; return the path of the page to print."""
    jupyter_book = Path(sys.executable).with_name("jupyter-book")
    cmd = [str(jupyter_book), "build", str(ROOT), "--builder", "singlehtml"]
    cmd += ["--path-output", str(path_output), "-W", "-n", "--keep-going"]
    result = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=1800)
    if result.returncode != 0:
        raise RuntimeError(
            f"the single-page build failed (exit {result.returncode}):\n"
            + (result.stdout + result.stderr)[-6000:]
        )
    site = Path(path_output) / "_build" / "singlehtml"
    # The root document is book/intro, so the single page is book/intro.html, but its links to
    # _static/, _images/ and mathjax/ are written relative to the output root: print a copy
    # placed there.
    page = site / "book" / "intro.html"
    if not page.is_file():
        raise RuntimeError(f"the single-page build wrote no {page}")
    printed = site / "ftjam-book.html"
    printed.write_text(_for_print(page.read_text(encoding="utf-8")), encoding="utf-8")
    return printed


#: Added before the MathJax script of the printed page: a PDF needs neither MathJax's menu nor
#: its hidden assistive MathML, and leaving them out about halves the time to typeset the book.
_MATHJAX_FOR_PRINT = (
    "<script>window.MathJax = window.MathJax || {}; window.MathJax.options = Object.assign("
    "window.MathJax.options || {}, {enableMenu: false, enableAssistiveMml: false});</script>\n"
)


def _for_print(html):
    """The single page with MathJax configured for printing (after the page's own config)."""
    match = re.search(r'<script[^>]*src="[^"]*mathjax/tex-mml-chtml\.js', html)
    if match is None:
        raise RuntimeError("the single page loads no local MathJax")
    return html[: match.start()] + _MATHJAX_FOR_PRINT + html[match.start() :]


def print_pdf(page, output, chromium=None, timeout=TYPESET_TIMEOUT):
    """Print an HTML page to PDF with headless Chromium once its math is typeset.

    Returns the PDF's path. Raises ``RuntimeError`` when Chromium is missing, or the page is
    not ready to print (loaded, typeset, fonts and images in) within ``timeout`` seconds.
    """
    chromium = chromium or find_chromium()
    if chromium is None:
        raise RuntimeError(
            "Chromium not found: the PDF is printed by headless Chromium "
            "(Debian: apt-get install chromium; `make browser-deps` installs it in CI)"
        )
    output = Path(output).resolve()
    output.parent.mkdir(parents=True, exist_ok=True)
    if output.exists():
        output.unlink()
    with tempfile.TemporaryDirectory() as profile:
        with Browser(chromium, profile, flags=[OFFLINE]) as browser:
            tab = browser.new_page()
            tab.navigate(Path(page).resolve().as_uri())
            if not tab.wait_for(_READY_TO_PRINT, timeout, interval=0.5):
                state = json.loads(tab.evaluate(_STATE))
                raise RuntimeError(f"the page was not ready to print within {timeout} s: {state}")
            tab.print_pdf(output, timeout=timeout)
    if not output.is_file() or output.stat().st_size == 0:
        raise RuntimeError("Chromium wrote no PDF")
    return output


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", type=Path, default=ROOT / "_build" / "pdf" / "ftjam-book.pdf")
    parser.add_argument(
        "--path-output",
        type=Path,
        default=ROOT,
        help="where the book's _build folder is (as jupyter-book build --path-output)",
    )
    parser.add_argument(
        "--timeout",
        type=float,
        default=TYPESET_TIMEOUT,
        help="seconds the page may take to typeset its math (real time)",
    )
    args = parser.parse_args(argv)
    page = build_singlehtml(args.path_output)
    pdf = print_pdf(page, args.output, timeout=args.timeout)
    print(pdf)


if __name__ == "__main__":
    main()
