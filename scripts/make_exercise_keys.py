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

A run that executes the chapters anyway records their answers instead
(:func:`recording_environment`: an IPython startup file that every kernel of the run loads):
the test suite reads the answers of the book build's and of nbval's own executions
(:func:`recorded_answers`) and executes here only what no kernel of the run executed.
"""

from __future__ import annotations

import argparse
import hashlib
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


# -- the answers of a run that executed the chapters anyway (the book build, nbval) -----------

#: The environment variable naming the folder where the kernels of a recording run write what
#: they executed (:func:`recording_environment`).
ANSWER_LOG_ENV = "FTJAM_ANSWER_LOG"

#: IPython startup code of a recording run: after every cell, one line of JSON in the kernel's
#: own file: the hash of the cell's code and, when the cell assigns the name ``answer``, the
#: answer (:func:`ftjam.exercises.as_answer`). It prints nothing and never raises, so the
#: outputs of the run are the same as without it.
RECORDER = """\
def _ftjam_record_answers():
    import ast, hashlib, json, os

    ip = get_ipython()
    log = os.path.join(os.environ[{env!r}], "kernel-%d.jsonl" % os.getpid())

    def assigns_answer(code):
        try:
            tree = ast.parse(ip.transform_cell(code))
        except Exception:
            return False
        return any(isinstance(n, ast.Name) and n.id == "answer" and isinstance(n.ctx, ast.Store)
                   for n in ast.walk(tree))

    def record(result):
        try:
            code = result.info.raw_cell if result.info is not None else ""
            entry = {{"cell": hashlib.sha256(code.strip().encode()).hexdigest()}}
            if assigns_answer(code) and ip.user_ns.get("answer") is not None:
                try:
                    import ftjam.exercises as fx
                    a = fx.as_answer(ip.user_ns["answer"])
                    entry["answer"] = {{"value": a.value.tolist(), "sense": a.sense,
                                       "rtol": a.rtol}}
                except Exception as exc:
                    entry["answer"] = {{"error": repr(exc)}}
            with open(log, "a", encoding="utf-8") as f:
                f.write(json.dumps(entry) + "\\n")
        except Exception:
            pass

    ip.events.register("post_run_cell", record)


_ftjam_record_answers()
del _ftjam_record_answers
"""


def recording_environment(log):
    """The environment variables under which every IPython kernel records its cells and answers
    in the folder ``log`` (created, with an IPython directory whose startup file is
    :data:`RECORDER`). A run that executes the chapters anyway (the book build) gives their
    answers to :func:`recorded_answers` instead of a second execution."""
    log = Path(log)
    startup = log / "ipython" / "profile_default" / "startup"
    startup.mkdir(parents=True, exist_ok=True)
    (startup / "00-ftjam-answers.py").write_text(RECORDER.format(env=ANSWER_LOG_ENV))
    return {ANSWER_LOG_ENV: str(log), "IPYTHONDIR": str(log / "ipython")}


def _cell_hash(source):
    return hashlib.sha256(source.strip().encode()).hexdigest()


def solution_cells(nb):
    """``{label: [k, ...]}``: the indices among the code cells of ``nb`` of each gated
    solution's cells (the check cells, before the solutions, in none)."""
    blocks, label, k = {}, None, 0
    for cell in nb.cells:
        if cell.cell_type == "code":
            if label is not None:
                blocks[label].append(k)
            k += 1
            continue
        if cell.cell_type != "markdown":
            continue
        for kind, name in _DIRECTIVE.findall(cell.source):
            if kind == "solution-start":
                label = name
                blocks[label] = []
            else:
                label = None
    return blocks


def recorded_answers(path, log):
    """``{label: record}`` of one chapter's solutions, as :func:`run_solutions` gives them, from
    a recording run (:func:`recording_environment`) in ``log`` that executed every code cell of
    the chapter in one kernel, in order; ``None`` when no kernel there did.

    A solution's answer is the value of ``answer`` after the last of its cells that assigns it
    (the script's own run resets ``answer`` before each solution and reads it after it)."""
    path = Path(path)
    nb = read_notebook(path)
    hashes = [_cell_hash(c.source) for c in nb.cells if c.cell_type == "code"]
    for kernel in sorted(Path(log).glob("kernel-*.jsonl")):
        entries = [json.loads(line) for line in kernel.read_text(encoding="utf-8").splitlines()]
        if [e["cell"] for e in entries] != hashes:
            continue
        found = {}
        for label, cells in solution_cells(nb).items():
            given = [entries[k]["answer"] for k in cells if "answer" in entries[k]]
            if not given:
                continue
            if "error" in given[-1]:
                raise RuntimeError(f"{label}: the answer is not an answer: {given[-1]['error']}")
            found[label] = {**given[-1], "source": _source_name(path)}
        return found
    return None


def collect_answers(paths=None, jobs=2, recorded=None):
    """``{label: record}`` for every solution that computes an answer: ``value`` (a list),
    ``sense``, ``rtol`` and ``source`` (the chapter). Raises ``RuntimeError`` when a check cell
    has no answer or an answer no check cell.

    ``recorded`` maps chapters (paths among ``paths``) to their answers already found by
    :func:`recorded_answers`; only the other chapters are executed."""
    paths = sources() if paths is None else list(paths)
    recorded = {Path(p).resolve(): found for p, found in (recorded or {}).items()}
    todo = [p for p in paths if Path(p).resolve() not in recorded]
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        results = list(recorded.values()) + list(pool.map(run_solutions, todo))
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
