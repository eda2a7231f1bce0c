"""``python -m ftjam reproduce [--json] [--fit]``: the paper's Section 4, number by number."""

from __future__ import annotations

import sys

from ..model import EXAMPLE_POSE
from ..reproduction import (
    JSON_KEYS,
    TOLERANCE,
    _as_list,
    _degenerate_text,
    _fmt,
    example_quantities,
    fit_reading,
    format_fit,
    format_sensitivity,
    format_table,
    max_deviation,
    reproduction_table,
    sensitivity,
)
from ._args import add_json, print_json
from ._command import Command

__all__ = ["COMMAND", "register", "add_arguments", "run", "main"]


def run(args, parser=None):
    """Run ``reproduce``: print the table (or JSON); exit code 1 if a deviation is too large.

    Parameters
    ----------
    args : argparse.Namespace
        With the flags ``json`` and ``fit``.
    parser : argparse.ArgumentParser, optional
        Unused (every command's function takes it).

    Returns
    -------
    int
        0 if every deviation is at most :data:`~ftjam.reproduction.TOLERANCE`, else 1.

    Examples
    --------
    >>> import argparse
    >>> code = run(argparse.Namespace(json=False, fit=False))  # doctest: +ELLIPSIS
    Section 4 of the paper: branch 1, backup at location A, example pose
    ...
    PASS
    >>> code
    0
    """
    q = example_quantities()
    rows = reproduction_table(q)
    worst = max_deviation(rows)
    if getattr(args, "json", False):
        payload = {k: (bool(q[k]) if k == "degenerate" else _as_list(q[k])) for k in JSON_KEYS}
        for k in ("f1", "f3"):
            payload[k] = payload[k][0]
        payload["max_deviation"] = worst
        print_json(payload, indent=None)
    else:
        print("Section 4 of the paper: branch 1, backup at location A, example pose")
        print(f"pose {list(EXAMPLE_POSE)} (degrees, metres)\n")
        print(format_table(rows))
        print(f"\nmax deviation {_fmt(worst)} (tolerance {TOLERANCE})")
        print(
            "eq. (12) by determinants: "
            f"{', '.join(_fmt(float(f)) for f in q['f_det'])} (identity: "
            f"{_fmt(float(q['f1']))}, {_fmt(float(q['f3']))})"
        )
        print(_degenerate_text(q))
        print(
            "\nFigure 2 of the paper is missing: the dimensions used here are a reconstruction "
            "fitted to the published numbers (see `reproduce --fit`)."
        )
        if getattr(args, "fit", False):
            print("\nLeast-squares fit of the uncertain dimensions:\n")
            print(format_fit(fit_reading()))
            print("\nSensitivity: each dimension changed by 1 mm:\n")
            print(format_sensitivity(sensitivity()))
        print("PASS" if worst <= TOLERANCE else "FAIL")
    return 0 if worst <= TOLERANCE else 1


def add_arguments(p):
    """Add the options of ``reproduce`` to a parser.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The ``reproduce`` sub-parser, or a parser of its own (:func:`main`).

    Examples
    --------
    >>> import argparse
    >>> parser = argparse.ArgumentParser(prog="ftjam")
    >>> _ = register(parser.add_subparsers())
    >>> parser.parse_args(["reproduce", "--json"]).json
    True
    """
    add_json(p, "print one JSON object instead")
    p.add_argument(
        "--fit",
        action="store_true",
        help="also fit the uncertain dimensions of Figure 2 and print the 1 mm sensitivity",
    )


#: The ``reproduce`` command: its sub-parser (:func:`register`) or a parser of its own
#: (:func:`main`).
COMMAND = Command(
    "reproduce",
    run,
    help="recompute every published number of the paper's example (Section 4)",
    add_arguments=add_arguments,
    description=(
        "Recompute the numbers of Section 4 from the model of the example manipulator and "
        f"compare them with the published values; exit 1 if any deviates by more than "
        f"{TOLERANCE}."
    ),
)
register, main = COMMAND.register, COMMAND.main

if __name__ == "__main__":
    sys.exit(main())
