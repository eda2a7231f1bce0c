"""Make the keys of the exercises' checks from their solutions (``ftjam/exercises/keys.json``).

Usage (from the repository root)::

    .venv/bin/python scripts/make_exercise_keys.py           # write the keys
    .venv/bin/python scripts/make_exercise_keys.py --check   # compare with the stored file
    .venv/bin/python scripts/make_exercise_keys.py notebooks/screws.ipynb   # one chapter's keys

Every chapter of ``book/`` and notebook of ``notebooks/`` with a gated solution
(``solution-start`` ... ``solution-end``) is executed, cell by cell as the book runs it, with
the ``python3`` kernel in its own folder. The solution of a checked exercise computes its answer
and assigns it to the name ``answer`` (a number, an array, or ``ftjam.exercises.Answer(value,
sense="free", rtol=...)``); after each gated solution the script reads that name, and
:func:`ftjam.exercises.make_key` turns it into the exercise's key. No key is typed by hand.
The check cells themselves (tagged ``exercise-check``) are not run here.

Every exercise with a check cell must have an answer, and every answer a check cell.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import nbclient
import nbformat

ROOT = Path(__file__).resolve().parents[1]
KEYS = ROOT / "ftjam" / "exercises" / "keys.json"

#: The tag of a check cell (shown in every copy of the book, its output hidden in the PDF).
CHECK_TAG = "exercise-check"
_MARKER = "@@ftjam-exercise-answer@@"
_DIRECTIVE = re.compile(r"^:::\{(solution-start|solution-end)\}[ \t]*([\w-]*)", re.M)
_CHECK_CALL = re.compile(r"""check\(\s*["'](ex-[\w-]+)["']""")

_RESET = "answer = None"
_RECORD = """\
if answer is not None:
    import json as _json
    import ftjam.exercises as _fx
    _a = _fx.as_answer(answer)
    print({marker!r} + _json.dumps({{"label": {label!r}, "value": _a.value.tolist(),
        "sense": _a.sense, "rtol": _a.rtol}}))
answer = None
"""


def sources(root=ROOT):
    """The chapters and notebooks with gated solutions, in a fixed order."""
    paths = sorted((root / "book").glob("*.md")) + sorted((root / "notebooks").glob("*.ipynb"))
    return [p for p in paths if "{solution-start}" in p.read_text(encoding="utf-8")]


def read_notebook(path):
    """A chapter (MyST text notebook, read by jupytext) or a notebook, as a notebook."""
    if path.suffix == ".md":
        import jupytext

        return jupytext.read(path, fmt="md:myst")
    return nbformat.read(path, as_version=4)


def _tags(cell):
    return list(cell.get("metadata", {}).get("tags", []))


def checked_labels(nb):
    """The labels that the check cells of a notebook check."""
    return [
        label
        for cell in nb.cells
        if cell.cell_type == "code" and CHECK_TAG in _tags(cell)
        for label in _CHECK_CALL.findall(cell.source)
    ]


def instrumented(nb):
    """The notebook without its check cells and with a cell after each gated solution that
    prints the solution's ``answer``."""
    out = nbformat.v4.new_notebook(metadata=nb.metadata)
    label = None
    for cell in nb.cells:
        if cell.cell_type == "code" and CHECK_TAG in _tags(cell):
            continue
        out.cells.append(cell)
        if cell.cell_type != "markdown":
            continue
        for kind, name in _DIRECTIVE.findall(cell.source):
            if kind == "solution-start":
                label = name
                out.cells.append(nbformat.v4.new_code_cell(_RESET))
            elif label is not None:
                code = _RECORD.format(marker=_MARKER, label=label)
                out.cells.append(nbformat.v4.new_code_cell(code))
                label = None
    return out


def _source_name(path):
    """The chapter's path from the repository's root (its name when it lies elsewhere)."""
    path = Path(path).resolve()
    return str(path.relative_to(ROOT)) if path.is_relative_to(ROOT) else path.name


def run_solutions(path, timeout=900):
    """Execute one chapter's cells and return ``{label: record}`` of its solutions' answers."""
    path = Path(path)
    nb = instrumented(read_notebook(path))
    client = nbclient.NotebookClient(
        nb,
        kernel_name="python3",
        timeout=timeout,
        resources={"metadata": {"path": str(path.parent)}},
    )
    client.execute()
    found = {}
    for cell in nb.cells:
        for output in cell.get("outputs", []):
            for line in output.get("text", "").splitlines():
                if line.startswith(_MARKER):
                    record = json.loads(line[len(_MARKER) :])
                    record["source"] = _source_name(path)
                    found[record.pop("label")] = record
    return found


def collect_answers(paths=None, jobs=2):
    """``{label: record}`` for every solution that computes an answer: ``value`` (a list),
    ``sense``, ``rtol`` and ``source`` (the chapter). Raises ``RuntimeError`` when a check cell
    has no answer or an answer no check cell."""
    paths = sources() if paths is None else list(paths)
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        results = list(pool.map(run_solutions, paths))
    answers = {}
    for found in results:
        answers.update(found)
    checked = {label for p in paths for label in checked_labels(read_notebook(p))}
    problems = [f"{label}: a check cell but no answer" for label in sorted(checked - set(answers))]
    problems += [
        f"{label}: an answer but no check cell" for label in sorted(set(answers) - checked)
    ]
    if problems:
        raise RuntimeError("exercise checks out of step:\n" + "\n".join(problems))
    return answers


def make_keys(answers):
    """The content of the keys file for ``answers`` (:func:`collect_answers`)."""
    sys.path.insert(0, str(ROOT))
    from ftjam.exercises import Answer, make_key

    exercises = {}
    for label in sorted(answers):
        record = answers[label]
        answer = Answer(record["value"], sense=record["sense"], rtol=record["rtol"])
        exercises[label] = {**make_key(label, answer), "source": record["source"]}
    return {
        "about": "Made by scripts/make_exercise_keys.py from the solutions; do not edit.",
        "format": 1,
        "exercises": exercises,
    }


def dumps(keys):
    """The keys file's text (sorted, one exercise a few lines)."""
    return json.dumps(keys, indent=1, sort_keys=True) + "\n"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare with the stored keys")
    parser.add_argument("--jobs", type=int, default=2, help="chapters executed at once")
    parser.add_argument(
        "sources", nargs="*", type=Path, help="only these chapters (the other keys are kept)"
    )
    args = parser.parse_args(argv)
    os.environ.setdefault("MPLBACKEND", "Agg")  # no figure is needed to make the keys
    paths = [p.resolve() for p in args.sources] or None
    keys = make_keys(collect_answers(paths, jobs=args.jobs))
    if paths is not None:
        names = {_source_name(p) for p in paths}
        stored = json.loads(KEYS.read_text(encoding="utf-8"))["exercises"]
        kept = {k: v for k, v in stored.items() if v["source"] not in names}
        keys["exercises"] = dict(sorted({**kept, **keys["exercises"]}.items()))
    text = dumps(keys)
    if args.check:
        stored = KEYS.read_text(encoding="utf-8") if KEYS.exists() else ""
        if stored != text:
            print(f"{KEYS.relative_to(ROOT)} is out of date: run {Path(__file__).name}")
            return 1
        print(f"{KEYS.relative_to(ROOT)} is up to date")
        return 0
    KEYS.write_text(text, encoding="utf-8")
    print(f"wrote {len(json.loads(text)['exercises'])} keys to {KEYS.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
