"""``python -m ftjam models``: the manipulators of the catalogue."""

from __future__ import annotations

import argparse
import json
import sys

__all__ = ["register", "add_arguments", "run_command", "main"]


def register(subparsers):
    """Add the ``models`` command to a sub-parser set of :mod:`argparse`.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        From ``parser.add_subparsers()``.

    Returns
    -------
    argparse.ArgumentParser
        The sub-parser; its ``func`` default is :func:`run_command`.
    """
    p = subparsers.add_parser("models", help="list the manipulators of the catalogue")
    add_arguments(p)
    p.set_defaults(func=run_command, command_parser=p)
    return p


def add_arguments(p):
    """Add the options of ``models`` to a parser.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The ``models`` sub-parser, or a parser of its own (:func:`main`).
    """
    p.add_argument("--json", action="store_true", help="print the list as JSON")


def run_command(args, parser=None):
    """The ``models`` command: the rows of :func:`ftjam.catalogue.catalogue_table`.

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
        print(json.dumps(rows, indent=2))
        return 0
    for r in rows:
        print(f"{r['name']:<14} {r['branches']:<10} active {r['active']:<3} "
              f"backups: {', '.join(r['backups'])}")  # fmt: skip
        print(f"    {r['description']}")
    return 0


def main(argv=None):
    """Run the ``models`` command alone.

    Parameters
    ----------
    argv : list of str, optional
        The options, without the command name (``sys.argv[1:]`` if omitted).

    Returns
    -------
    int
        The exit code.
    """
    parser = argparse.ArgumentParser(prog="python -m ftjam models")
    add_arguments(parser)
    return run_command(parser.parse_args(argv), parser)


if __name__ == "__main__":
    sys.exit(main())
