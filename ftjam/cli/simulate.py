"""``python -m ftjam simulate``: a joint jams along a path and the backup takes over."""

from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np

from ..plotting.animation import MAX_FRAMES
from ..recovery import RecoveryStatus, circle_path, line_path, simulate_jam
from ..study import read_poses
from ._args import DEFAULT_MODEL, manipulator, output_file, positive_float, positive_int

__all__ = ["register", "add_arguments", "path_from_args", "run_command", "main"]

#: The paths that ``--path`` generates (any other value is a poses file).
PATHS = {"line": line_path, "circle": circle_path}
#: Instants of a generated path when ``--instants`` is not given.
DEFAULT_INSTANTS = 200
#: Seconds of the path when ``--duration`` is not given.
DEFAULT_DURATION = 10.0
#: Frames of ``--animation`` when ``--frames`` is not given.
DEFAULT_FRAMES = 40


def register(subparsers):
    """Add the ``simulate`` command to a sub-parser set of :mod:`argparse`.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        From ``parser.add_subparsers()``.

    Returns
    -------
    argparse.ArgumentParser
        The sub-parser; its ``func`` default is :func:`run_command`.
    """
    p = subparsers.add_parser(
        "simulate",
        help="a joint jams along a path and the backup takes over",
        description=(
            "Simulate the jam of an active joint along a path of task poses: the jammed joint "
            "is frozen, the backup at a location is released (its axis: --axis, or the "
            "combined s_opt of eqs. (13)-(18) over the path), and the reconfigured branch "
            "follows the rest of the path by continuation; report the ratio of eq. (12) along "
            "the path, the instants it cannot follow and why, and optionally write an offline "
            "HTML animation."
        ),
    )
    add_arguments(p)
    p.set_defaults(func=run_command, command_parser=p)
    return p


def _index(text):
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be a non-negative integer (0-based), got {text}")
    return value


def _number(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be a finite number, got {text}")
    return value


def add_arguments(p):
    """Add the options of ``simulate`` to a parser.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The ``simulate`` sub-parser, or a parser of its own (:func:`main`).
    """
    p.add_argument(
        "--model",
        type=manipulator,
        default=DEFAULT_MODEL,
        metavar="NAME_OR_FILE",
        help=f"a manipulator of the catalogue (python -m ftjam models) or a description file "
        f"(TOML); default {DEFAULT_MODEL}, the paper's example",
    )
    p.add_argument(
        "--path",
        required=True,
        metavar="FILE|line|circle",
        help="the path: 'line' or 'circle' through the model's workspace, or a CSV file of "
        "poses (theta_x,theta_y,theta_z in degrees, p_x,p_y,p_z in metres), one per instant",
    )
    p.add_argument(
        "--instants",
        type=positive_int,
        default=None,
        metavar="N",
        help=f"instants of a generated path (default {DEFAULT_INSTANTS})",
    )
    p.add_argument(
        "--duration",
        type=positive_float,
        default=DEFAULT_DURATION,
        metavar="D",
        help=f"seconds from the first instant to the last, equally spaced (default "
        f"{DEFAULT_DURATION:g})",
    )
    p.add_argument(
        "--jam",
        nargs=2,
        type=_index,
        required=True,
        metavar=("BRANCH", "JOINT"),
        help="the 0-based branch and active joint that jam",
    )
    p.add_argument(
        "--at", type=_number, required=True, metavar="T", help="the time of the jam, seconds"
    )
    p.add_argument(
        "--location", required=True, metavar="NAME", help="the backup location (by name)"
    )
    p.add_argument(
        "--axis",
        nargs=3,
        type=_number,
        default=None,
        metavar=("X", "Y", "Z"),
        help="the backup's axis in the world frame at the home pose (default: s_opt over the path)",
    )
    p.add_argument("--json", action="store_true", help="print the results as JSON")
    p.add_argument(
        "--animation",
        type=output_file,
        default=None,
        metavar="FILE",
        help="write an offline HTML animation to FILE (its folder must exist)",
    )
    p.add_argument(
        "--frames",
        type=positive_int,
        default=DEFAULT_FRAMES,
        metavar="N",
        help=f"frames of the animation (default {DEFAULT_FRAMES}, at most {MAX_FRAMES})",
    )
    p.add_argument("--no-progress", action="store_true", help="never show a progress bar")


def path_from_args(args, parser):
    """The poses and times of ``--path``, ``--instants`` and ``--duration``, checked.

    Parameters
    ----------
    args : argparse.Namespace
        The options of :func:`add_arguments`.
    parser : argparse.ArgumentParser
        Reports bad arguments (exit status 2).

    Returns
    -------
    poses : numpy.ndarray, shape (T, 6)
    times : numpy.ndarray, shape (T,)
    """
    model = args.model
    if args.path in PATHS:
        n = DEFAULT_INSTANTS if args.instants is None else args.instants
        if n < 2:
            parser.error(f"argument --instants: a path needs at least 2 instants, got {n}")
        poses, times = PATHS[args.path](model, n=n, duration=args.duration)
    else:
        if args.instants is not None:
            parser.error(
                "argument --instants: only for a generated path (line or circle); a poses file "
                "gives its own instants"
            )
        try:
            poses = read_poses(args.path)
        except ValueError as exc:
            parser.error(f"argument --path: {exc}")
        if poses.shape[0] < 2:
            parser.error(f"argument --path: {args.path!r} holds 1 pose; a path needs at least 2")
        times = np.linspace(0.0, args.duration, poses.shape[0])
    ok = model.reachable(poses)
    if not ok.all():
        bad = int(np.flatnonzero(~ok)[0])
        reasons = [r for r in model.branch_status(poses[bad]) if r]
        parser.error(
            f"argument --path: pose {bad} ({np.round(poses[bad], 6).tolist()}) cannot be "
            f"followed by the healthy {model.name}: {reasons[0]}"
        )
    return poses, times


def _check(args, parser, times):
    model = args.model
    branch, joint = args.jam
    if branch >= model.n_branches:
        parser.error(
            f"argument --jam: {branch} is not a branch of {model.name} "
            f"(0 to {model.n_branches - 1})"
        )
    if joint not in model.active[branch]:
        parser.error(
            f"argument --jam: joint {joint} of branch {branch} of {model.name} is not active "
            f"(active joints: {', '.join(map(str, model.active[branch]))})"
        )
    if not times[0] <= args.at <= times[-1]:
        parser.error(
            f"argument --at: {args.at:g} is outside the path's times ({times[0]:g} to "
            f"{times[-1]:g} s)"
        )
    names = [loc.name for loc in model.backup_locations]
    if args.location not in names:
        parser.error(
            f"argument --location: unknown backup location {args.location!r} of {model.name}; "
            f"the candidates are {names}"
        )
    if args.axis is not None and float(np.linalg.norm(args.axis)) == 0.0:
        parser.error("argument --axis: must be a nonzero direction, got 0 0 0")
    if args.frames > MAX_FRAMES:
        parser.error(f"argument --frames: must be at most {MAX_FRAMES}, got {args.frames}")
    return branch, joint


def _vec(v):
    return "[" + ", ".join(f"{x:+.3f}" for x in v) + "]"


def run_command(args, parser):
    """The ``simulate`` command: check, simulate, print a summary or JSON; return the exit code.

    Parameters
    ----------
    args : argparse.Namespace
        The options of :func:`add_arguments`.
    parser : argparse.ArgumentParser
        The parser that produced ``args`` (bad arguments exit with status 2 through it).

    Returns
    -------
    int
        0, or 2 if the library refuses the input.
    """
    poses, times = path_from_args(args, parser)
    branch, joint = _check(args, parser, times)
    model = args.model
    try:
        sim = simulate_jam(
            model,
            poses,
            times,
            branch=branch,
            joint=joint,
            at=args.at,
            location=args.location,
            axis=args.axis,
            progress=not args.no_progress,
        )
        html = None
        if args.animation:
            from ..plotting.animation import jam_animation_html

            html = jam_animation_html(sim, frames=args.frames)
    except ValueError as exc:
        print(f"simulate: error: {exc}", file=sys.stderr)
        return 2
    if html is not None:
        head = '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        title = f"<title>jam of joint {joint} of branch {branch}, {model.name}</title></head>"
        with open(args.animation, "w", encoding="utf-8") as fh:
            fh.write(f"{head}{title}\n<body>\n{html}</body></html>\n")
    summary = sim.to_dict(arrays=args.json)
    summary["path"] = args.path
    summary["animation"] = args.animation
    if args.json:
        print(json.dumps(summary, indent=2))
        return 0
    after = sim.T - sim.jam_index
    unit = "" if sim.unit == "1" else f" {sim.unit}"
    print(
        f"jam of joint {joint} of branch {branch} of {model.name} at t = {sim.jam_time:g} s "
        f"(instant {sim.jam_index} of {sim.T}), path {args.path}"
    )
    print(f"backup at {sim.location.name}, axis {_vec(sim.axis)} ({sim.axis_source})")
    print(f"ratio at the jam (eq. 12): f = {sim.jam_ratio:+.4f}{unit}")
    print(f"followed after the jam: {summary['followed_after_jam']} of {after} instants")
    if summary["det_ratio_min_after_jam"] is not None:
        print(
            f"det ratio after the jam: {summary['det_ratio_min_after_jam']:.4f} to "
            f"{summary['det_ratio_max_after_jam']:.4f}{unit}; largest condition number of J_a "
            f"{summary['condition_max_after_jam']:.1f} (before the jam "
            f"{summary['condition_max_before_jam'] or float('nan'):.1f})"
        )
        lo, hi = summary["backup_angle_min"], summary["backup_angle_max"]
        print(f"backup angle: {math.degrees(lo):+.2f} to {math.degrees(hi):+.2f} deg")
    lost = sim.failures()
    if lost:
        k, t, status, why = lost[0]
        counts = {}
        for _, _, s, _ in lost:
            counts[s] = counts.get(s, 0) + 1
        parts = ", ".join(f"{n} {RecoveryStatus(s).name.lower()}" for s, n in counts.items())
        print(f"not followed: {len(lost)} instants ({parts}); first at instant {k}, t = {t:g} s:")
        print(f"  {why}")
    if args.animation:
        print(f"animation: {args.animation} ({min(args.frames, sim.T)} frames)")
    return 0


def main(argv=None):
    """Run the ``simulate`` command alone.

    Parameters
    ----------
    argv : list of str, optional
        The options, without the command name (``sys.argv[1:]`` if omitted).

    Returns
    -------
    int
        The exit code.
    """
    parser = argparse.ArgumentParser(prog="python -m ftjam simulate")
    add_arguments(parser)
    return run_command(parser.parse_args(argv), parser)


if __name__ == "__main__":
    sys.exit(main())
