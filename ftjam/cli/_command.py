"""The wiring of a command: its sub-parser of ``python -m ftjam``, or a parser of its own.

Each command module describes itself with one :class:`Command` (its name, its help, the
function that adds its options and the one that runs it); :func:`run` parses and runs, for
``python -m ftjam`` (:func:`ftjam.cli.main`) and for a command alone (:meth:`Command.main`).
"""

from __future__ import annotations

import argparse
import sys

#: The program name of the command line when it runs as ``python -m ftjam`` (or in-process).
PROG = "python -m ftjam"

#: The console script's name (``pip install`` writes it: ``ftjam study ...``).
SCRIPT = "ftjam"


def program_name(argv0=None):
    """The program's name as the user invoked it: ``ftjam`` or ``python -m ftjam``.

    Parameters
    ----------
    argv0 : str, optional
        The program path (``sys.argv[0]`` if omitted).

    Returns
    -------
    str
        :data:`SCRIPT` when the console script runs (``ftjam``, ``ftjam.exe``,
        ``ftjam-script.py``), else :data:`PROG` (``python -m ftjam``, which Python reports
        as ``.../ftjam/__main__.py``, and a call of :func:`ftjam.cli.main` in-process).

    Examples
    --------
    >>> program_name("/usr/local/bin/ftjam"), program_name("/src/ftjam/__main__.py")
    ('ftjam', 'python -m ftjam')
    """
    argv0 = sys.argv[0] if argv0 is None else argv0
    stem = (argv0 or "").replace("\\", "/").rsplit("/", 1)[-1]  # either separator
    for end in (".exe", "-script.py", "-script.pyw"):
        stem = stem.removesuffix(end)
    return SCRIPT if stem == SCRIPT else PROG


class Parser(argparse.ArgumentParser):
    """An argument parser whose error is two short lines, not the full usage.

    ``argparse`` prints a command's whole usage (four lines and more for ``study``) before
    every error; this parser prints one short usage line that says where the options are
    listed, then ``PROG COMMAND: error: MESSAGE``, and exits with status 2. The sub-parsers
    that :meth:`Command.register` adds are of the same class.
    """

    def error(self, message):
        """Print a short usage line and the error; exit with status 2.

        Parameters
        ----------
        message : str
            What is wrong, naming the argument.

        Raises
        ------
        SystemExit
            With status 2.
        """
        self.exit(
            2, f"usage: {self.prog} [options]   ({self.prog} --help lists them)\n"
            f"{self.prog}: error: {message}\n"
        )  # fmt: skip


def run(parser, argv=None):
    """Parse ``argv`` and run the command it names; return the exit code.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        A parser whose parsed arguments carry ``func`` (the command's function) and
        ``command_parser`` (the parser that reports its bad arguments), as
        :meth:`Command.register` and :meth:`Command.main` set them.
    argv : list of str, optional
        The arguments (``sys.argv[1:]`` if omitted).

    Returns
    -------
    int
        The command's exit code (0 when it returns None); bad arguments raise
        ``SystemExit(2)`` from :mod:`argparse`.
    """
    args = parser.parse_args(argv)
    return int(args.func(args, args.command_parser) or 0)


class Command:
    """One command of ``python -m ftjam``.

    Parameters
    ----------
    name : str
        The command's name, e.g. ``"study"``.
    run : callable
        ``run(args, parser)``: runs the command with the parsed arguments and the parser that
        reports bad ones; returns the exit code.
    help : str
        The one line that ``python -m ftjam --help`` shows for the command.
    add_arguments : callable, optional
        ``add_arguments(parser)``: adds the command's options (none if omitted).
    description : str, optional
        The text that ``python -m ftjam NAME --help`` shows above the options.
    """

    def __init__(self, name, run, help, add_arguments=None, description=None):
        self.name = name
        self.run = run
        self.help = help
        self.add_arguments = add_arguments
        self.description = description

    def __repr__(self):
        return f"Command({self.name!r})"

    def _wire(self, parser):
        if self.add_arguments is not None:
            self.add_arguments(parser)
        parser.set_defaults(func=self.run, command_parser=parser)
        return parser

    def register(self, subparsers):
        """Add the command to the sub-parsers of ``python -m ftjam``.

        Parameters
        ----------
        subparsers : argparse._SubParsersAction
            From ``parser.add_subparsers()``.

        Returns
        -------
        argparse.ArgumentParser
            The command's sub-parser; its ``func`` default is the command's function.
        """
        return self._wire(
            subparsers.add_parser(self.name, help=self.help, description=self.description)
        )

    def main(self, argv=None):
        """Run the command alone, with a parser of its own.

        Parameters
        ----------
        argv : list of str, optional
            The options, without the command name (``sys.argv[1:]`` if omitted).

        Returns
        -------
        int
            The exit code.
        """
        parser = Parser(prog=f"{program_name()} {self.name}", description=self.description)
        return run(self._wire(parser), argv)
