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
    "a manipulator of the catalogue (the models command lists them, describe shows one) or a "
    f"description file (TOML); default {DEFAULT_MODEL}, the paper's example"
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


# -- links: their indices, names and where they lie ----------------------------------------------


def _group(model, branch, joint):
    """The description's joint that a one-DOF joint belongs to: ``(type, its first index)``."""
    from ..description import JOINT_TYPES

    for kind, first in model.description.branches[branch].groups:
        if first <= joint < first + JOINT_TYPES[kind]:
            return kind, first
    raise ValueError(f"joint must be 0..{model.n_joints - 1}, got {joint!r}")  # pragma: no cover


def joint_part(model, branch, joint):
    """The description's joint that a one-DOF joint belongs to, e.g. ``"P"`` or ``"U, axis 1"``.

    Parameters
    ----------
    model : ftjam.kinematics.ParallelManipulator
    branch, joint : int
        0-based; ``joint`` counts the branch's one-DOF joints (0-5, a U is two, an S three).

    Returns
    -------
    str
    """
    kind, first = _group(model, branch, joint)
    return kind if kind in ("R", "P") else f"{kind}, axis {joint - first}"


def link_label(model, link):
    """A link's index with its names: ``"0 (base)"``, ``"3 (forearm)"``, ``"6 (platform)"``.

    Parameters
    ----------
    model : ftjam.kinematics.ParallelManipulator
    link : int
        0 the base, ``k`` the link between the one-DOF joints ``k - 1`` and ``k`` (0-based),
        ``model.n_joints`` the platform.

    Returns
    -------
    str
    """
    names = [n for n, (k, _, _) in model.link_frames.items() if k == link]
    if link == model.n_joints and "platform" not in names:
        names.append("platform")
    return f"{link} ({', '.join(names)})" if names else str(link)


def link_between(model, branch, link):
    """Where a link of a branch lies, in the joints' 0-based indices, str.

    ``"the base"``, ``"the platform"``, ``"between joint 1 (R) and joint 2 (U, axis 0)"`` or,
    inside a U or S joint (a link without extent), ``"inside the S joint, between its axes 0
    and 1"``.

    Parameters
    ----------
    model : ftjam.kinematics.ParallelManipulator
    branch, link : int
    """
    if link == 0:
        return "the base"
    if link == model.n_joints:
        return "the platform"
    (kind, first), (_, first_after) = _group(model, branch, link - 1), _group(model, branch, link)
    if first == first_after:
        a = link - 1 - first
        return f"inside the {kind} joint, between its axes {a} and {a + 1}"
    before, after = joint_part(model, branch, link - 1), joint_part(model, branch, link)
    return f"between joint {link - 1} ({before}) and joint {link} ({after})"


def region_links(model, branches):
    """The links with a region to search on every given branch (``ftjam.default_region``).

    Parameters
    ----------
    model : ftjam.kinematics.ParallelManipulator
    branches : sequence of int
        0-based branches.

    Returns
    -------
    list of int
        The link indices, 0 to ``model.n_joints``.
    """
    from ..regions import default_region

    links = []
    for k in range(model.n_joints + 1):
        try:
            for b in branches:
                default_region(model, k, b)
        except ValueError:
            continue
        links.append(k)
    return links


def search_link(parser, model, text, branches=None, option="--search-location"):
    """A link to search (an index or a link name) that has a region on every studied branch.

    A link that the model does not have, or that has no region on a studied branch (a link
    inside a U or S joint, a link after a prismatic first joint), is refused with exit 2, with
    the links that can be searched listed by index and name.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        Reports the error.
    model : ftjam.kinematics.ParallelManipulator
    text : str
        The option's value: a link index or a link name.
    branches : sequence of int, optional
        The studied branches (every branch if None); one that the model does not have is
        refused as ``--branches``' error.
    option : str, optional
        The option, for the message.

    Returns
    -------
    int or str
        The link, as :func:`ftjam.search_location` takes it.
    """
    from ..regions import default_region

    branches = range(model.n_branches) if branches is None else branches
    for b in branches:  # a branch the model does not have is refused as such, first
        check_branch(parser, model, b, "--branches")
    usable = region_links(model, branches)
    offer = (
        f"the links with a region on every studied branch are "
        f"{', '.join(link_label(model, k) for k in usable)}"
        if usable
        else "no link has a region on every studied branch (give a region in code: "
        "ftjam.search_location)"
    )
    link = int(text) if text.isdigit() else text
    try:
        k = model.link_index(link)
    except ValueError:
        every = ", ".join(link_label(model, k) for k in range(model.n_joints + 1))
        parser.error(
            f"argument {option}: {text!r} is not a link of {model.name}; its links are {every} "
            f"(0 the base, k the link between joints k - 1 and k, {model.n_joints} the platform); "
            f"{offer}"
        )
    for b in branches:
        try:
            default_region(model, link, b)
        except ValueError as exc:
            parser.error(
                f"argument {option}: link {link_label(model, k)} of branch {b} of {model.name}, "
                f"{link_between(model, b, k)}, has no region to search ({exc}); {offer}"
            )
    return link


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


def add_skip_unreachable(p):
    """Add the flag ``--skip-unreachable`` (for a command that reads a poses file) to a parser.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The command's parser.
    """
    p.add_argument(
        "--skip-unreachable",
        action="store_true",
        help="with --poses-file: leave out the poses that a branch cannot reach (they are "
        "counted and listed by their line in the file) instead of refusing the file",
    )


def read_reachable_poses(parser, model, path, option, skip=False, count=None, check=None):
    """The poses of a CSV file that the model reaches; an unreachable one exits with 2.

    Every pose of the file is checked (:func:`ftjam.poses.unreachable_poses`). Without
    ``skip``, an unreachable pose is refused with its line in the file, the failing branches
    and their reasons, the number of such poses and the option that skips them. With
    ``skip``, they are left out: the count and their lines are printed on stderr.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        Reports the error, naming ``option``.
    model : ftjam.kinematics.ParallelManipulator
    path : str
        The file.
    option : str
        The option that named it, e.g. ``"--poses-file"``.
    skip : bool, optional
        Leave the unreachable poses out (``--skip-unreachable``) instead of refusing the file.
    count : int, optional
        Read only the first ``count`` poses of the file (``--poses``); more than the file
        holds is refused.
    check : callable, optional
        ``check(n)``, called with the number of poses before any is solved (a memory check).

    Returns
    -------
    poses : numpy.ndarray, shape (N, 6)
        The poses studied.
    skipped : list of dict
        The poses left out (:meth:`ftjam.poses.UnreachablePose.to_dict`), empty without ``skip``.
    """
    from ..poses import read_poses, skip_unreachable, unreachable_poses

    try:
        poses, lines = read_poses(path, lines=True)
    except ValueError as exc:
        parser.error(f"argument {option}: {exc}")
    if count is not None:
        if count > poses.shape[0]:
            parser.error(
                f"argument --poses: {count} asks for more poses than {path!r} holds "
                f"({poses.shape[0]})"
            )
        poses, lines = poses[:count], lines[:count]
    if check is not None:
        check(poses.shape[0])
    name = Path(path).name
    if not skip:
        bad = unreachable_poses(model, poses, lines)
        if bad:
            first = bad[0]
            lines_text = _lines_text(bad)
            parser.error(
                f"argument {option}: {name}, line {first.line} (pose {first.index}, counting "
                f"from 0) {list(first.pose)} cannot be studied: {first.reason()}; "
                f"{len(bad)} of the file's {poses.shape[0]} poses cannot ({lines_text}); "
                "--skip-unreachable studies the others"
            )
        return poses, []
    try:
        kept, skipped = skip_unreachable(model, poses, lines)
    except ValueError as exc:
        parser.error(f"argument {option}: {name}: {exc}")
    if skipped:
        print(
            f"{parser.prog}: skipped {len(skipped)} of the {poses.shape[0]} poses of {name} "
            f"that {model.name} cannot reach ({_lines_text(skipped)}):",
            file=sys.stderr,
        )
        for s in skipped:
            print(f"  line {s.line}: {s.reason()}", file=sys.stderr)
    return kept, [s.to_dict() for s in skipped]


def _lines_text(bad, most=10):
    """``"lines 3, 7, 9"`` (the first ``most``, then how many more)."""
    shown = ", ".join(str(b.line) for b in bad[:most])
    more = f" and {len(bad) - most} more" if len(bad) > most else ""
    return f"line{'s' if len(bad) > 1 else ''} {shown}{more}"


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
    from ._command import program_name

    print(f"{program_name()} {command}: error: {exc}", file=sys.stderr)
    return 2
