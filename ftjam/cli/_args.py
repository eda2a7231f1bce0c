"""Argument types of the command line: each refuses bad input up front, naming the argument.

An ``argparse`` type function that raises :class:`argparse.ArgumentTypeError` makes the parser
print ``argument --NAME: <message>`` and exit with status 2, before any work is done.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path


def positive_int(text):
    """An integer of at least 1 (a count of poses, a number of poses of a baseline)."""
    value = _int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text}")
    return value


def seed(text):
    """A seed of ``numpy.random.default_rng``: an integer of at least 0."""
    value = _int(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be a non-negative integer (a seed), got {text}")
    return value


def positive_float(text):
    """A finite number above 0 (a time-out in seconds)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not (value > 0 and value != float("inf")):
        raise argparse.ArgumentTypeError(f"must be a positive number, got {text}")
    return value


def _int(text):
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer, got {text!r}") from None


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


#: The model of ``--model`` when it is not given: the paper's example.
DEFAULT_MODEL = "paper-3rrrs"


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
