"""``python -m ftjam models``: the manipulators of the catalogue."""

from __future__ import annotations

import sys

from ._args import add_json, print_json
from ._command import Command, program_name

__all__ = ["COMMAND", "register", "add_arguments", "run_command", "main"]


def add_arguments(p):
    """Add the options of ``models`` to a parser.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The ``models`` sub-parser, or a parser of its own (:func:`main`).
    """
    add_json(p, "print the list as JSON")


def run_command(args, parser=None):
    """The ``models`` command: the rows of :func:`ftjam.catalogue.catalogue_table`.

    The text ends with the command that describes one of them (``describe``).

    Parameters
    ----------
    args : argparse.Namespace
        The options of :func:`add_arguments`.
    parser : argparse.ArgumentParser, optional
        Unused (every command's function takes it).

    Returns
    -------
    int
        0.
    """
    from ..catalogue import catalogue_table

    rows = catalogue_table()
    if args.json:
        return print_json(rows)
    for r in rows:
        print(f"{r['name']:<14} {r['branches']:<10} active {r['active']:<3} "
              f"backups: {', '.join(r['backups'])}")  # fmt: skip
        print(f"    {r['description']}")
    prog = program_name()
    print(
        f"\n{prog} describe NAME shows one: its branches, joints and links with the indices the "
        f"commands take, and its backup locations; {prog} describe FILE.toml a description of "
        "your own"
    )
    return 0


#: The ``models`` command: its sub-parser (:func:`register`) or a parser of its own (:func:`main`).
COMMAND = Command(
    "models",
    run_command,
    help="list the manipulators of the catalogue",
    add_arguments=add_arguments,
)
register, main = COMMAND.register, COMMAND.main

if __name__ == "__main__":
    sys.exit(main())
