"""Command line: ``python -m ftjam <command>`` (also installed as the ``ftjam`` script).

One module per command, each described by one ``COMMAND`` (its name, help, options and the
function that runs it): its ``register(subparsers)`` adds the command's
sub-parser and sets ``func`` to the callable that runs it and returns the exit code (called
with the parsed arguments and the sub-parser, which reports bad arguments):
:mod:`ftjam.cli.reproduce` (``reproduce``), :mod:`ftjam.cli.verify`
(``verify-derivations``), :mod:`ftjam.cli.study` (``study``), :mod:`ftjam.cli.simulate`
(``simulate``), :mod:`ftjam.cli.bench` (``bench``), :mod:`ftjam.cli.models` (``models``) and
``ftjam.cli.describe`` (``describe``).
The library modules (:mod:`ftjam.reproduction`, :mod:`ftjam.verify`, :mod:`ftjam.study`,
:mod:`ftjam.recovery`, :mod:`ftjam.bench`)
compute and format; only these modules parse arguments and print. Bad arguments are refused
before any work, with a message naming the argument and exit status 2, after one short usage
line (``ftjam.cli._command.Parser``), under the program's name as it was invoked
(``ftjam`` or ``python -m ftjam``, ``ftjam.cli._command.program_name``). What several commands
share is written once: the argument types, options and checks in ``ftjam.cli._args``, the
wiring of a command (``register``, and ``main`` to run it alone) in ``ftjam.cli._command``.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence

from . import bench, describe, models, reproduce, simulate, study, verify
from ._command import Parser, program_name, run

__all__ = ["COMMANDS", "build_parser", "main"]


class _Modules(Sequence):
    """A sequence of modules shown by their names (no file paths in a printed or documented value).

    Not a tuple: Sphinx documents a tuple by the reprs of its items, a module's repr holds its
    file's path.
    """

    def __init__(self, modules):
        self._modules = tuple(modules)

    def __getitem__(self, index):
        return self._modules[index]

    def __len__(self):
        return len(self._modules)

    def __repr__(self):
        return "(" + ", ".join(m.__name__ for m in self._modules) + ")"


#: The command modules, in the order ``--help`` lists them.
COMMANDS = _Modules((reproduce, verify, study, simulate, bench, models, describe))


def build_parser():
    """The argument parser of ``python -m ftjam`` with every command's sub-parser.

    Returns
    -------
    argparse.ArgumentParser
    """
    parser = Parser(
        prog=program_name(),
        description=(
            "Fault tolerance to joint jam: reproduce, verify, study, simulate and benchmark; "
            "list and describe the manipulators."
        ),
    )
    sub = parser.add_subparsers(dest="command", required=True)
    for module in COMMANDS:
        module.COMMAND.register(sub)
    return parser


def main(argv=None):
    """Run the command named in ``argv``; return its exit code.

    Parameters
    ----------
    argv : list of str, optional
        The arguments after the program name (``sys.argv[1:]`` if omitted), e.g.
        ``["reproduce", "--json"]``.

    Returns
    -------
    int
        0 on success, 1 when a check fails (``reproduce``, ``verify-derivations``), 2 for bad
        input (argument errors raise ``SystemExit(2)`` from :mod:`argparse`).
    """
    return run(build_parser(), argv)


if __name__ == "__main__":
    sys.exit(main())
