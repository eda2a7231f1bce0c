"""The headless Chromium driver of the browser checks and the PDF (``scripts/devtools.py``).

Stand-in pages in a temporary directory; skips, saying why, when Chromium is missing.
"""

from __future__ import annotations

import os
import time

import psutil
import pytest
from devtools import OFFLINE, Browser, DevToolsError
from pypdf import PdfReader


def _page(tmp_path, body, script=""):
    page = tmp_path / "page.html"
    page.write_text(f"<html><head><script>{script}</script></head><body>{body}</body></html>")
    return page.as_uri()


def test_a_browser_that_exits_at_once_is_a_clear_error(tmp_path):
    fake = tmp_path / "fake-chromium"
    fake.write_text("#!/bin/sh\nexit 3\n")
    fake.chmod(0o755)
    t0 = time.monotonic()
    with pytest.raises(DevToolsError, match="Chromium closed its DevTools pipe"):
        Browser(str(fake), tmp_path / "profile")
    assert time.monotonic() - t0 < 60  # the pipe's end is noticed, not a deadline


@pytest.mark.browser
def test_a_page_is_waited_for_and_its_errors_are_recorded(chromium, tmp_path):
    script = (
        'console.error("from the page");'
        'window.addEventListener("load", function () {'
        '  setTimeout(function () { document.title = "ready"; }, 1500);'
        '  setTimeout(function () { throw new Error("late failure"); }, 100); });'
    )
    with Browser(chromium, tmp_path / "profile", flags=[OFFLINE]) as browser:
        assert browser.version.startswith(("Chrome/", "HeadlessChrome/"))
        page = browser.new_page()
        page.navigate(_page(tmp_path, "<p id='x'>text</p>", script))
        t0 = time.monotonic()
        assert page.wait_for("document.title === 'ready' && document.title", 60) == "ready"
        assert time.monotonic() - t0 >= 1.0
        assert page.evaluate("document.getElementById('x').textContent") == "text"
        assert page.evaluate("new Promise((r) => setTimeout(() => r(41 + 1), 200))") == 42
        assert page.wait_for("false", 0.5) is None
        with pytest.raises(DevToolsError, match="threw: ReferenceError"):
            page.evaluate("no_such_name")
        assert any("from the page" in e for e in page.errors), page.errors
        assert any("late failure" in e for e in page.errors), page.errors
        page.close()


@pytest.mark.browser
def test_print_pdf_writes_the_page(chromium, tmp_path):
    out = tmp_path / "page.pdf"
    with Browser(chromium, tmp_path / "profile", flags=[OFFLINE]) as browser:
        page = browser.new_page()
        page.navigate(_page(tmp_path, "<h1>Printed by the driver</h1>"))
        assert page.wait_for("document.readyState === 'complete'", 60)
        page.print_pdf(out)
    text = PdfReader(out).pages[0].extract_text()
    assert "Printed by the driver" in text


@pytest.mark.browser
def test_close_leaves_no_process_of_the_browser(chromium, tmp_path):
    browser = Browser(chromium, tmp_path / "profile", flags=[OFFLINE])
    browser.new_page().navigate(_page(tmp_path, "page"))
    group = [p for p in psutil.process_iter(["pid"]) if _group_of(p.info["pid"]) == browser.pid]
    assert group, "no process in the browser's group"
    browser.close()
    assert browser.poll() is not None
    left = [p for p in group if p.is_running() and p.status() != psutil.STATUS_ZOMBIE]
    assert left == []
    with pytest.raises(DevToolsError, match="closed its DevTools pipe"):
        browser.send("Browser.getVersion")


def _group_of(pid):
    try:
        return os.getpgid(pid)
    except OSError:
        return None
