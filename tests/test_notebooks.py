"""Stored notebook outputs hold nothing that changes from run to run or machine to machine."""

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

NOTEBOOKS = sorted((Path(__file__).parents[1] / "notebooks").glob("*.ipynb"))

#: What may not appear in a stored output: memory addresses, absolute paths, timings.
FORBIDDEN = {
    "memory address": re.compile(r"\b0x[0-9a-fA-F]{6,}\b"),
    "absolute path": re.compile(r"(?<![\w.])/(?:home|root|tmp|work|Users|var)/"),
    "timing": re.compile(r"\b\d+(?:\.\d+)?\s?(?:ms|µs|us)\b|\bwall time\b|\belapsed\b", re.I),
}


def _outputs(nb):
    for k, cell in enumerate(nb["cells"]):
        for out in cell.get("outputs", []):
            text = "".join(out.get("text", ""))
            for mime, value in out.get("data", {}).items():
                if mime.startswith("text/"):
                    text += "".join(value)
            yield k, text


def test_there_are_notebooks():
    assert len(NOTEBOOKS) >= 6


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_stored_outputs_are_reproducible(path):
    nb = json.loads(path.read_text(encoding="utf-8"))
    assert nb["metadata"]["kernelspec"]["name"] == "python3"
    for k, cell in enumerate(nb["cells"]):
        assert "execution" not in cell.get("metadata", {}), f"cell {k} stores execution times"
        kinds = [(o.get("output_type"), o.get("name")) for o in cell.get("outputs", [])]
        assert not any(
            a == b and a[0] == "stream" for a, b in zip(kinds[:-1], kinds[1:], strict=True)
        ), f"cell {k} stores its printing in pieces (timing decides how many): coalesce them"
        if cell["cell_type"] == "code":
            assert cell.get("execution_count") is not None or not cell.get("outputs"), (
                f"cell {k} has outputs but was not executed"
            )
    for k, text in _outputs(nb):
        for what, pattern in FORBIDDEN.items():
            match = pattern.search(text)
            assert match is None, f"cell {k} output holds a {what}: {match.group(0)!r}"
    assert not any(
        out.get("output_type") == "error" for c in nb["cells"] for out in c.get("outputs", [])
    ), "a stored output is an error"


def test_nbval_of_a_notebook_alone_passes_with_a_non_inline_backend_in_the_environment():
    """CI images and dotfiles often set MPLBACKEND=Agg; the notebooks' kernels must still draw
    inline, also when nbval runs on the notebooks alone (``pytest notebooks/x.ipynb``, which
    does not load ``tests/conftest.py``): the root ``conftest.py`` removes the variable before
    any kernel starts. Without it the figure cells give no ``text/plain`` output and nbval
    fails. (``make test-portable`` runs every notebook this way, under other numeric
    environments.)"""
    root = Path(__file__).parents[1]
    env = {**os.environ, "MPLBACKEND": "Agg"}
    done = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "notebooks/interactive.ipynb"],
        cwd=root, env=env, capture_output=True, text=True, timeout=600, check=False,
    )  # fmt: skip
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-2000:]
    assert "passed" in done.stdout and "failed" not in done.stdout
    assert "MPLBACKEND" not in os.environ  # removed from this process too, before any kernel
