"""`make pdf`: one PDF of the whole book, offline, with the math typeset.

Reuses the session's book build (conftest.py): the single-page build with the same
``--path-output`` reuses its executions, then headless Chromium prints it once MathJax has
typeset it (``scripts/build_pdf.py``). Skips, saying why, when Chromium is missing.
"""

from __future__ import annotations

import re
from pathlib import Path

import build_pdf  # scripts/ (the pytest configuration puts it on the path)
import pytest
from pypdf import PdfReader

ROOT = Path(__file__).resolve().parents[1]


def _title_of_chapter_with(label):
    """The H1 title of the chapter in book/ that defines the equation ``label``."""
    for path in sorted((ROOT / "book").glob("*.md")):
        text = path.read_text()
        if f":label: {label}\n" in text:
            return re.search(r"^# (.+)$", text, re.M).group(1).strip()
    raise AssertionError(f"no chapter defines {label}")


@pytest.fixture(scope="module")
def pdf(book_build, chromium, tmp_path_factory):
    page = build_pdf.build_singlehtml(book_build)
    out = tmp_path_factory.mktemp("pdf") / "book.pdf"
    return build_pdf.print_pdf(page, out, chromium=chromium)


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
    reader = PdfReader(pdf)
    assert len(reader.pages) > 40
    title = re.sub(r"\s+", " ", _title_of_chapter_with("eq-12"))
    # Text extraction is slow: read the pages up to the chapter of eq. (12) and the one after.
    texts, found = [], None
    for k, page in enumerate(reader.pages):
        texts.append(re.sub(r"\s+", " ", page.extract_text() or "").strip())
        if k >= 1 and _contains_title(texts[k - 1], texts[k], title):
            found = k - 1
            break
    assert found is not None, f"the title of eq. (12)'s chapter {title!r} is not in the PDF"
    text = " ".join(texts)
    # MathJax ran: no math delimiters are left as text; equations are numbered.
    for raw in ("\\(", "\\[", "\\begin{"):
        assert raw not in text, f"raw TeX {raw!r} left in the PDF"
    assert re.search(r"\(\d+\)", text)
    # Exercises are numbered: read on, page by page, until the first one (or the end).
    k = len(texts)
    while "Exercise 1 " not in text and k < len(reader.pages):
        text += " " + re.sub(r"\s+", " ", reader.pages[k].extract_text() or "").strip()
        k += 1
    assert "Exercise 1 " in text, "no numbered exercise in the PDF"
