"""The wiring of a command: its sub-parser of ``python -m ftjam``, or a parser of its own.

Each command module describes itself with one :class:`Command` (its name, its help, the
function that adds its options and the one that runs it); :func:`run` parses and runs, for
``python -m ftjam`` (:func:`ftjam.cli.main`) and for a command alone (:meth:`Command.main`).
"""

from __future__ import annotations

import argparse

#: The program name of the command line, the start of every usage line.
PROG = "python -m ftjam"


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
        return run(self._wire(argparse.ArgumentParser(prog=f"{PROG} {self.name}")), argv)
