"""`make pdf`: one PDF of the whole book, offline, with the math typeset.

Reuses the session's book build (conftest.py): the single-page build with the same
``--path-output`` reuses its executions, then headless Chromium prints it once MathJax has
typeset it (``scripts/build_pdf.py``), in the background while the other tests of the book run.
Skips, saying why, when Chromium is missing.
"""

from __future__ import annotations

import re
from pathlib import Path

import build_pdf  # scripts/ (the pytest configuration puts it on the path)
import pytest
from pypdf import PdfReader

from conftest import pdf_page_texts

ROOT = Path(__file__).resolve().parents[1]


def _title_of_chapter_with(label):
    """The H1 title of the chapter in book/ that defines the equation ``label``."""
    for path in sorted((ROOT / "book").glob("*.md")):
        text = path.read_text()
        if f":label: {label}\n" in text:
            return re.search(r"^# (.+)$", text, re.M).group(1).strip()
    raise AssertionError(f"no chapter defines {label}")


@pytest.fixture(scope="module")
def pdf(book_pdf):
    """The PDF of the session's book build (conftest.book_pdf: ``build_pdf`` on it)."""
    return book_pdf


def _contains_title(page_text, next_text, title):
    """Whether the title is on this page, or begins on it and ends on the next one."""
    if title in page_text:
        return True
    words = title.split(" ")
    return any(
        " ".join(words[:k]) in page_text and next_text.startswith(" ".join(words[k:]))
        for k in range(1, len(words))
    )


@pytest.mark.browser
def test_pdf_has_the_whole_book_with_typeset_math(pdf):
    texts = pdf_page_texts(pdf)
    assert len(texts) == len(PdfReader(pdf).pages) > 40
    title = re.sub(r"\s+", " ", _title_of_chapter_with("eq-12"))
    # the pages up to the chapter of eq. (12) and the one after
    found = next(
        (k - 1 for k in range(1, len(texts)) if _contains_title(texts[k - 1], texts[k], title)),
        None,
    )
    assert found is not None, f"the title of eq. (12)'s chapter {title!r} is not in the PDF"
    text = " ".join(texts[: found + 2])
    # MathJax ran: no math delimiters are left as text on any page; equations are numbered.
    for raw in ("\\(", "\\[", "\\begin{"):
        left = [k + 1 for k, page in enumerate(texts) if raw in page]
        assert not left, f"raw TeX {raw!r} left in the PDF, pages {left[:10]}"
    assert re.search(r"\(\d+\)", text)
    # Exercises are numbered: read on, page by page, until the first one (or the end).
    k = found + 2
    while "Exercise 1 " not in text and k < len(texts):
        text += " " + texts[k]
        k += 1
    assert "Exercise 1 " in text, "no numbered exercise in the PDF"


@pytest.mark.browser
def test_a_page_whose_math_never_typesets_is_not_printed(chromium, tmp_path):
    """The PDF waits for MathJax's typesetting (not for a clock): a page without MathJax is a
    clear error at the deadline, saying what the page was doing, and no PDF is written."""
    page = tmp_path / "page.html"
    page.write_text("<html><body><p>\\(x\\) and no MathJax</p></body></html>")
    out = tmp_path / "page.pdf"
    with pytest.raises(RuntimeError, match=r"not ready to print within 2 s: .*'mathjax': False"):
        build_pdf.print_pdf(page, out, chromium=chromium, timeout=2)
    assert not out.exists()
