"""Execute notebooks in place and store their outputs, with no timings in the file.

Usage (from the repository root)::

    .venv/bin/python scripts/execute_notebooks.py notebooks/example.ipynb [...]
    .venv/bin/python scripts/execute_notebooks.py --strip notebooks/*.ipynb   # metadata only

Each notebook runs in its own folder (so ``data/...`` paths resolve) with the ``python3``
kernel. Execution timestamps are neither recorded nor kept, so a re-run changes a notebook only
where its outputs change. Then check it with ``pytest notebooks/<name>.ipynb`` (nbval).
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

import nbclient
import nbformat


def strip_timings(nb):
    """Remove per-cell execution timestamps; return the number of cells changed."""
    changed = 0
    for cell in nb.cells:
        if "execution" in cell.get("metadata", {}):
            del cell.metadata["execution"]
            changed += 1
    return changed


def coalesce_streams(nb):
    """Merge consecutive stream outputs of one name (stdout, stderr) into one.

    A kernel flushes a cell's printing in pieces whose number depends on timing; stored as one
    output each, the same printing would differ from run to run.
    """
    for cell in nb.cells:
        merged = []
        for out in cell.get("outputs", []):
            if (
                merged
                and out.get("output_type") == "stream"
                and merged[-1].get("output_type") == "stream"
                and merged[-1].get("name") == out.get("name")
            ):
                merged[-1]["text"] = merged[-1]["text"] + out["text"]
            else:
                merged.append(out)
        if "outputs" in cell:
            cell["outputs"] = merged


def strip_widgets(nb):
    """Drop stored widget state and widget views (they carry random model ids).

    A stored widget state would make the built book load the widget manager from a CDN, and
    the sliders of the interactive notebook need a running kernel anyway; the text form of a
    widget output is kept.
    """
    nb.metadata.pop("widgets", None)
    for cell in nb.cells:
        for out in cell.get("outputs", []):
            out.get("data", {}).pop("application/vnd.jupyter.widget-view+json", None)


def execute(path):
    """Run the notebook at ``path`` top to bottom and write it back with its outputs.

    ``MPLBACKEND`` is removed from the environment first (the kernel inherits it): the stored
    figures must come from the inline backend, as nbval and the book expect.
    """
    os.environ.pop("MPLBACKEND", None)
    nb = nbformat.read(path, as_version=4)
    client = nbclient.NotebookClient(
        nb,
        timeout=600,
        kernel_name="python3",
        record_timing=False,
        resources={"metadata": {"path": str(Path(path).parent)}},
    )
    client.execute()
    coalesce_streams(nb)
    strip_timings(nb)
    strip_widgets(nb)
    nbformat.write(nb, path)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("notebooks", nargs="+", type=Path)
    parser.add_argument("--strip", action="store_true", help="only remove stored timings")
    args = parser.parse_args(argv)
    for path in args.notebooks:
        if args.strip:
            nb = nbformat.read(path, as_version=4)
            if strip_timings(nb):
                nbformat.write(nb, path)
        else:
            execute(path)
        print(path)


if __name__ == "__main__":
    main()
