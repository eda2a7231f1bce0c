"""What the commands share: argument types, the options several commands take, their checks.

An ``argparse`` type function that raises :class:`argparse.ArgumentTypeError` makes the parser
print ``argument --NAME: <message>`` and exit with status 2, before any work is done; a check
that needs more than one argument (a branch of the chosen model) calls ``parser.error`` with a
message that names the argument, which exits with status 2 too.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path

import numpy as np

#: The model of ``--model`` when it is not given: the paper's example.
DEFAULT_MODEL = "paper-3rrrs"

#: The help of ``--model`` for a command that loads the model while it parses.
MODEL_HELP = (
    "a manipulator of the catalogue (python -m ftjam models) or a description file (TOML); "
    f"default {DEFAULT_MODEL}, the paper's example"
)


# -- argument types ----------------------------------------------------------------------------


def _int(text):
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer, got {text!r}") from None


def _float(text):
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None


def _checked(name, convert, ok, what, doc):
    """An argument type: ``convert`` the text, then refuse a value that is not ``ok``."""

    def check(text):
        value = convert(text)
        if not ok(value):
            raise argparse.ArgumentTypeError(f"must be {what}, got {text}")
        return value

    check.__name__ = check.__qualname__ = name
    check.__doc__ = doc
    return check


positive_int = _checked(
    "positive_int",
    _int,
    lambda v: v >= 1,
    "a positive integer",
    "An integer of at least 1 (a count of poses, a number of poses of a baseline).",
)
seed = _checked(
    "seed",
    _int,
    lambda v: v >= 0,
    "a non-negative integer (a seed)",
    "A seed of ``numpy.random.default_rng``: an integer of at least 0.",
)
index = _checked(
    "index",
    _int,
    lambda v: v >= 0,
    "a non-negative integer (0-based)",
    "A 0-based index (a branch, a joint): an integer of at least 0.",
)
positive_float = _checked(
    "positive_float",
    _float,
    lambda v: 0 < v < math.inf,
    "a positive number",
    "A finite number above 0 (a time-out in seconds).",
)
finite_float = _checked(
    "finite_float",
    _float,
    math.isfinite,
    "a finite number",
    "A finite number (a time, a component of a direction).",
)


def output_file(text):
    """A file that can be written: its folder exists and is writable, and it is no folder."""
    path = Path(text)
    folder = path.parent if str(path.parent) else Path(".")
    if path.is_dir():
        raise argparse.ArgumentTypeError(f"{text!r} is a directory, not a file")
    if not folder.is_dir():
        raise argparse.ArgumentTypeError(
            f"cannot write {text!r}: folder {str(folder)!r} does not exist"
        )
    if not os.access(folder, os.W_OK) or (path.exists() and not os.access(path, os.W_OK)):
        raise argparse.ArgumentTypeError(f"cannot write {text!r}: permission denied")
    return text


def manipulator(text):
    """A manipulator: a catalogue name (``python -m ftjam models``) or a description file.

    Returns the loaded :class:`~ftjam.kinematics.ParallelManipulator`; a name that is neither,
    or a description that does not load, is refused with the loader's message.
    """
    from ..catalogue import builtin_manipulator, builtin_manipulators, load_manipulator

    if text == DEFAULT_MODEL:  # the paper's example, with its reconstructed Figure 2 geometry
        from ..model import example_manipulator

        return example_manipulator()
    if text in builtin_manipulators():
        return builtin_manipulator(text)
    path = Path(text)
    if not path.is_file():
        raise argparse.ArgumentTypeError(
            f"{text!r} is neither a manipulator of the catalogue "
            f"({', '.join(builtin_manipulators())}) nor a description file"
        )
    try:
        return load_manipulator(path)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


# -- options that several commands take --------------------------------------------------------


def add_model(p, help=MODEL_HELP, load=True):
    """Add ``--model NAME_OR_FILE`` (default :data:`DEFAULT_MODEL`) to a parser.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The command's parser.
    help : str, optional
        The option's help (default :data:`MODEL_HELP`).
    load : bool, optional
        True (default): the parser loads the model (:func:`manipulator`), ``args.model`` is a
        :class:`~ftjam.kinematics.ParallelManipulator`. False: ``args.model`` is the text, for
        a command that needs the name itself and loads it later.
    """
    p.add_argument(
        "--model",
        type=manipulator if load else None,
        default=DEFAULT_MODEL,
        metavar="NAME_OR_FILE",
        help=help,
    )


def add_count(p, option, help, default=None, metavar="N", **kwargs):
    """Add an option that takes a positive integer (:func:`positive_int`) to a parser.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The command's parser.
    option : str
        The option, e.g. ``"--poses"``.
    help : str
        The option's help.
    default : int, optional
        The value when the option is not given (None if omitted).
    metavar : str or None, optional
        The value's name in the help (default ``N``; None: the option's name).
    **kwargs
        Further keywords of :meth:`argparse.ArgumentParser.add_argument`, e.g. ``nargs``.
    """
    p.add_argument(option, type=positive_int, default=default, metavar=metavar, help=help, **kwargs)


def add_seed(p, help, default=0, metavar="S"):
    """Add ``--seed`` (:func:`seed`) to a parser.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The command's parser.
    help : str
        The option's help: what the seed draws.
    default : int, optional
        The seed when the option is not given (default 0).
    metavar : str or None, optional
        The value's name in the help (default ``S``; None: ``SEED``).
    """
    p.add_argument("--seed", type=seed, default=default, metavar=metavar, help=help)


def add_output(p, option, help, metavar=None):
    """Add an option that names a file to write (:func:`output_file`, default None).

    Parameters
    ----------
    p : argparse.ArgumentParser
        The command's parser.
    option : str
        The option, e.g. ``"--output"``.
    help : str
        The option's help: what is written.
    metavar : str, optional
        The value's name in the help (default: the option's name).
    """
    p.add_argument(option, type=output_file, default=None, metavar=metavar, help=help)


def add_json(p, help="print the results as JSON"):
    """Add the flag ``--json`` to a parser.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The command's parser.
    help : str, optional
        The flag's help: what is printed as JSON.
    """
    p.add_argument("--json", action="store_true", help=help)


def add_no_progress(p):
    """Add the flag ``--no-progress`` to a parser.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The command's parser.
    """
    p.add_argument("--no-progress", action="store_true", help="never show a progress bar")


# -- checks that need the model or more than one argument ----------------------------------------


def distinct(parser, values, option):
    """Refuse a repeated value of a ``nargs="+"`` option (``--branches 0 0``) with exit 2."""
    if values is None:
        return None
    seen = set()
    for v in values:
        if v in seen:
            parser.error(f"argument {option}: {v} is given more than once")
        seen.add(v)
    return values


def check_branch(parser, model, branch, option):
    """Refuse, with exit 2, a branch index that the model does not have.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        Reports the error.
    model : ftjam.kinematics.ParallelManipulator
        The chosen model.
    branch : int
        A 0-based branch index.
    option : str
        The option that gave it, e.g. ``"--branches"``.
    """
    if not 0 <= branch < model.n_branches:
        parser.error(
            f"argument {option}: {branch} is not a branch of {model.name} "
            f"(0 to {model.n_branches - 1})"
        )


def check_instants(parser, n):
    """Refuse, with exit 2, a path of fewer than two instants (``--instants``).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        Reports the error.
    n : int
        The number of instants.
    """
    if n < 2:
        parser.error(f"argument --instants: a path needs at least 2 instants, got {n}")


def backup_locations(model):
    """The candidate backup locations of a model by name, in the model's order.

    Parameters
    ----------
    model : ftjam.kinematics.ParallelManipulator

    Returns
    -------
    dict of str to ftjam.backups.BackupLocation
    """
    return {loc.name: loc for loc in model.backup_locations}


def read_poses_file(parser, path, option):
    """The poses of a CSV file (:func:`ftjam.study.read_poses`); a bad file exits with 2.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        Reports the error, naming ``option``.
    path : str
        The file.
    option : str
        The option that named it, e.g. ``"--poses-file"``.

    Returns
    -------
    numpy.ndarray, shape (N, 6)
    """
    from ..study import read_poses

    try:
        return read_poses(path)
    except ValueError as exc:
        parser.error(f"argument {option}: {exc}")


def first_unreachable(model, poses):
    """The first pose that the healthy model cannot reach, and why.

    Parameters
    ----------
    model : ftjam.kinematics.ParallelManipulator
    poses : numpy.ndarray, shape (N, 6)

    Returns
    -------
    tuple of (int, str) or None
        The pose's index and the reason of its first failing branch; None if every pose is
        reachable.
    """
    ok = model.reachable(poses)
    if ok.all():
        return None
    bad = int(np.flatnonzero(~ok)[0])
    return bad, next(r for r in model.branch_status(poses[bad]) if r)


# -- the end of a command ----------------------------------------------------------------------


def print_json(doc, indent=2):
    """Print a JSON document (the output of ``--json``); return the exit code 0.

    Parameters
    ----------
    doc : object
        What :func:`json.dumps` writes.
    indent : int or None, optional
        The indent of :func:`json.dumps` (default 2; None: one line).

    Returns
    -------
    int
        0.
    """
    print(json.dumps(doc, indent=indent))
    return 0


def write_json(path, doc, indent=2):
    """Write a JSON document to a file, with a final newline.

    Parameters
    ----------
    path : str
        The file (checked by :func:`output_file`).
    doc : object
        What :func:`json.dump` writes.
    indent : int, optional
        The indent of :func:`json.dump` (default 2).
    """
    with open(path, "w", encoding="utf-8") as fh:
        json.dump(doc, fh, indent=indent)
        fh.write("\n")


def refused(command, exc):
    """Report an input that the library refuses after parsing; return the exit code 2.

    Parameters
    ----------
    command : str
        The command's name, e.g. ``"study"``.
    exc : Exception
        The library's error.

    Returns
    -------
    int
        2.
    """
    print(f"{command}: error: {exc}", file=sys.stderr)
    return 2
