"""``python -m ftjam simulate``: a joint jams along a path and the backup takes over."""

from __future__ import annotations

import math
import sys
from html import escape

import numpy as np

from ..plotting.animation import MAX_FRAMES
from ..recovery import (
    RecoveryStatus,
    circle_path,
    line_path,
    restoring_locations,
    simulate_jam,
)
from ._args import (
    add_count,
    add_json,
    add_model,
    add_no_progress,
    add_output,
    backup_locations,
    check_branch,
    check_instants,
    finite_float,
    first_unreachable,
    index,
    positive_float,
    print_json,
    read_poses_file,
    refused,
)
from ._command import Command

__all__ = [
    "COMMAND",
    "register",
    "add_arguments",
    "path_from_args",
    "describe_path",
    "run_command",
    "main",
]

#: The paths that ``--path`` generates (any other value is a poses file).
PATHS = {"line": line_path, "circle": circle_path}
#: Instants of a generated path when ``--instants`` is not given.
DEFAULT_INSTANTS = 200
#: Seconds of the path when ``--duration`` is not given.
DEFAULT_DURATION = 10.0
#: Frames of ``--animation`` when ``--frames`` is not given.
DEFAULT_FRAMES = 40


def add_arguments(p):
    """Add the options of ``simulate`` to a parser.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The ``simulate`` sub-parser, or a parser of its own (:func:`main`).
    """
    add_model(p)
    p.add_argument(
        "--path",
        required=True,
        metavar="FILE|line|circle",
        help="the path: 'line' or 'circle' through the model's workspace, or a CSV file of "
        "poses (theta_x,theta_y,theta_z in degrees, p_x,p_y,p_z in metres), one per instant",
    )
    add_count(p, "--instants", f"instants of a generated path (default {DEFAULT_INSTANTS})")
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
        type=index,
        required=True,
        metavar=("BRANCH", "JOINT"),
        help="the 0-based branch and active joint that jam",
    )
    p.add_argument(
        "--at", type=finite_float, required=True, metavar="T", help="the time of the jam, seconds"
    )
    p.add_argument(
        "--location", required=True, metavar="NAME", help="the backup location (by name)"
    )
    p.add_argument(
        "--axis",
        nargs=3,
        type=finite_float,
        default=None,
        metavar=("X", "Y", "Z"),
        help="the backup's axis in the world frame at the home pose (default: s_opt over the path)",
    )
    p.add_argument(
        "--second-jam",
        nargs=2,
        type=index,
        default=None,
        metavar=("BRANCH", "JOINT"),
        help="two jams: a second branch and active joint that jam (in the same branch or "
        "another), with --second-at and --second-location (and optionally --second-axis)",
    )
    p.add_argument(
        "--second-at",
        type=finite_float,
        default=None,
        metavar="T",
        help="the time of the second jam, seconds (the same as --at: both jam together)",
    )
    p.add_argument(
        "--second-location",
        default=None,
        metavar="NAME",
        help="the second backup's location (by name)",
    )
    p.add_argument(
        "--second-axis",
        nargs=3,
        type=finite_float,
        default=None,
        metavar=("X", "Y", "Z"),
        help="the second backup's axis in the world frame at the home pose (default: s_opt "
        "over the path, or the pair's combined axes for two jams in one branch)",
    )
    add_json(p)
    add_output(
        p,
        "--animation",
        "write an offline HTML animation to FILE (its folder must exist)",
        metavar="FILE",
    )
    add_count(
        p,
        "--frames",
        f"frames of the animation (default {DEFAULT_FRAMES}, at most {MAX_FRAMES})",
        default=DEFAULT_FRAMES,
    )
    add_no_progress(p)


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
        check_instants(parser, n)
        poses, times = PATHS[args.path](model, n=n, duration=args.duration)
    else:
        if args.instants is not None:
            parser.error(
                "argument --instants: only for a generated path (line or circle); a poses file "
                "gives its own instants"
            )
        poses = read_poses_file(parser, args.path, "--path")
        if poses.shape[0] < 2:
            parser.error(f"argument --path: {args.path!r} holds 1 pose; a path needs at least 2")
        times = np.linspace(0.0, args.duration, poses.shape[0])
    unreachable = first_unreachable(model, poses)
    if unreachable is not None:
        bad, reason = unreachable
        parser.error(
            f"argument --path: pose {bad} ({np.round(poses[bad], 6).tolist()}) cannot be "
            f"followed by the healthy {model.name}: {reason}"
        )
    return poses, times


def _check(args, parser, times):
    model = args.model
    branch, joint = args.jam
    check_branch(parser, model, branch, "--jam")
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
    names = list(backup_locations(model))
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


def _check_second(args, parser, times):
    """The second jam of ``--second-*``, checked as the first (None when not given)."""
    given = {
        "--second-at": args.second_at,
        "--second-location": args.second_location,
        "--second-axis": args.second_axis,
    }
    if args.second_jam is None:
        named = [k for k, v in given.items() if v is not None]
        if named:
            parser.error(f"argument {named[0]}: only with --second-jam")
        return None
    model = args.model
    branch, joint = args.second_jam
    check_branch(parser, model, branch, "--second-jam")
    if joint not in model.active[branch]:
        parser.error(
            f"argument --second-jam: joint {joint} of branch {branch} of {model.name} is not "
            f"active (active joints: {', '.join(map(str, model.active[branch]))})"
        )
    if (branch, joint) == tuple(args.jam):
        parser.error(f"argument --second-jam: joint {joint} of branch {branch} jams already")
    for name in ("--second-at", "--second-location"):
        if given[name] is None:
            parser.error(f"argument --second-jam: needs {name}")
    if args.animation:
        parser.error("argument --animation: only for one jam")
    if not times[0] <= args.second_at <= times[-1]:
        parser.error(
            f"argument --second-at: {args.second_at:g} is outside the path's times "
            f"({times[0]:g} to {times[-1]:g} s)"
        )
    names = list(backup_locations(model))
    if args.second_location not in names:
        parser.error(
            f"argument --second-location: unknown backup location {args.second_location!r} "
            f"of {model.name}; the candidates are {names}"
        )
    if args.second_axis is not None and float(np.linalg.norm(args.second_axis)) == 0.0:
        parser.error("argument --second-axis: must be a nonzero direction, got 0 0 0")
    return branch, joint


def _run_two(args, parser, poses, times, first, second):
    """``simulate`` with two jams: simulate, then print a summary or JSON."""
    jams = [
        (*first, args.at, args.location, args.axis),
        (*second, args.second_at, args.second_location, args.second_axis),
    ]
    try:
        sim = simulate_jam(args.model, poses, times, jams=jams, progress=not args.no_progress)
    except ValueError as exc:
        return refused("simulate", exc)
    summary = sim.to_dict(arrays=args.json)
    summary["path"] = args.path
    summary["path_description"] = describe_path(args.path, poses, times)
    if args.json:
        return print_json(summary)
    model = sim.model
    where = "one branch" if sim.same_branch else "two branches"
    print(f"two jams of {model.name} ({where}), path {args.path}: {summary['path_description']}")
    for n, j in enumerate(sim.jams):
        kind = "slider (prismatic)" if j.backup_type == "P" else "revolute"
        ratio = "not reached" if not math.isfinite(j.ratio) else _signed(j.ratio, 4)
        print(
            f"jam {n + 1}: joint {j.joint} of branch {j.branch} at t = {j.at:g} s (instant "
            f"{j.index}); backup at {j.location.name}: {kind}, axis {_vec(j.axis)} "
            f"({j.axis_source}); its own ratio at the jam N^T c_r / N^T c_j = {ratio}"
        )
    after = np.arange(sim.T) >= sim.jams[1].index
    n_after = int(np.count_nonzero(after))
    print(
        f"followed after the second jam: {int(np.count_nonzero(sim.followed & after))} of "
        f"{n_after} instants"
    )
    both = summary["det_ratio_after_both"]
    if both is not None:
        unit = "" if sim.exponent == 0 else f" (length^{sim.exponent})"
        print(f"det ratio after both jams: {both['min']:.4f} to {both['max']:.4f}{unit}")
    lost = sim.failures()
    if lost:
        k, t, status, why = lost[0]
        counts = {}
        for _, _, st, _ in lost:
            counts[st] = counts.get(st, 0) + 1
        parts = ", ".join(f"{c} {RecoveryStatus(st).name.lower()}" for st, c in counts.items())
        print(f"not followed: {len(lost)} instants ({parts}); first at instant {k}, t = {t:g} s:")
        print(f"  {why}")
    return 0


def _signed(x, digits):
    """``x`` with a sign and ``digits`` decimals, never a negative zero."""
    return f"{round(float(x), digits) + 0.0:+.{digits}f}"


def _vec(v):
    return "[" + ", ".join(_signed(x, 3) for x in v) + "]"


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
    second = _check_second(args, parser, times)
    if second is not None:
        return _run_two(args, parser, poses, times, (branch, joint), second)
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
        return refused("simulate", exc)
    if html is not None:
        from ..plotting.animation import jam_title

        head = '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        title = f"<title>{escape(jam_title(sim))}</title></head>"
        with open(args.animation, "w", encoding="utf-8") as fh:
            fh.write(f"{head}{title}\n<body>\n<h1>{escape(jam_title(sim))}</h1>\n{html}")
            fh.write("</body></html>\n")
    summary = sim.to_dict(arrays=args.json)
    restoration = sim.restoration()
    summary["restoration_at_jam"] = {
        "class": restoration["class"],
        "speed_ratio": _finite(restoration["speed_ratio"]),
        "torque_ratio": _finite(restoration["torque_ratio"]),
        "rule": restoration["rule"].describe(),
    }
    summary["path"] = args.path
    summary["path_description"] = describe_path(args.path, poses, times)
    summary["animation"] = args.animation
    if args.json:
        return print_json(summary)
    _print_summary(sim, summary, args)
    return 0


def describe_path(name, poses, times):
    """Where the path runs, as text: its kind, its ends (or centre and extent) and its duration.

    Parameters
    ----------
    name : str
        ``"line"``, ``"circle"`` or the poses file's name.
    poses : numpy.ndarray, shape (T, 6)
    times : numpy.ndarray, shape (T,)

    Returns
    -------
    str
    """
    T, duration = poses.shape[0], float(times[-1] - times[0])
    if name == "line":
        what = (
            f"a straight line of the platform point from {_pt(poses[0, 3:])} to "
            f"{_pt(poses[-1, 3:])} m, theta_z from {_num(poses[0, 2])} to "
            f"{_num(poses[-1, 2])} deg, at rest at both ends"
        )
    elif name == "circle":
        centre = 0.5 * (poses[:, 3:].max(axis=0) + poses[:, 3:].min(axis=0))
        half = 0.5 * (poses[:, 3:].max(axis=0) - poses[:, 3:].min(axis=0))
        what = (
            f"a closed path of the platform point round the ellipse about {_pt(centre)} m with "
            f"half-axes {_num(half[0])} m (x) and {_num(half[1])} m (y), the platform tilting "
            "with it"
        )
    else:
        what = f"the poses of {name}, from {_pt(poses[0, 3:])} to {_pt(poses[-1, 3:])} m"
    return f"{what}; {T} instants over {_num(duration)} s"


def _num(x):
    """A number with four significant digits, never a negative zero."""
    text = f"{float(x):.4g}"
    return text[1:] if text.startswith("-") and float(text) == 0.0 else text


def _finite(x):
    """``x`` as a float for the JSON, or None when it is infinite (no rate can take over)."""
    return float(x) if math.isfinite(x) else None


def _pt(v):
    return "(" + ", ".join(_num(round(float(x), 9)) for x in v) + ")"


def _print_summary(sim, summary, args):
    model, joint, branch = sim.model, sim.joint, sim.branch
    after = sim.T - sim.jam_index
    unit = "" if sim.unit == "1" else f" {sim.unit}"
    value_u, rate_u, effort_u = sim.backup_units
    jam_u = sim.jammed_units
    kind = "slider (prismatic)" if sim.backup_type == "P" else "revolute"
    print(
        f"jam of joint {joint} of branch {branch} of {model.name} at t = {sim.jam_time:g} s "
        f"(instant {sim.jam_index} of {sim.T})"
    )
    print(f"path {args.path}: {summary['path_description']}")
    print(
        f"backup at {sim.location.name}: {kind}, axis {_vec(sim.axis)} ({sim.axis_source}), "
        "in the world frame at the home pose"
    )
    print(f"ratio at the jam (eq. 12): f = {_signed(sim.jam_ratio, 4)}{unit}")
    r = summary["restoration_at_jam"]
    rates = (
        "no backup rate can take over"
        if r["speed_ratio"] is None
        else f"backup rate {_num(r['speed_ratio'])} x and torque {_num(r['torque_ratio'])} x "
        "the jammed joint's, unit-free"
    )
    print(f"the case at the jam by the study's rule: {r['class']} ({rates})")
    print(f"  {r['rule']}")
    k = sim.jam_index
    if sim.followed[k] and k >= 1:
        print(
            f"at the jam: the jammed joint moved at {sim.healthy_active_rates[k, sim.slot]:+.5g} "
            f"{jam_u[1]}; the backup moves at {sim.backup_rate[k]:+.5g} {rate_u} and carries "
            f"{sim.jam_ratio:+.4g}{unit} times the jammed joint's share of the load (in "
            f"{effort_u} per {jam_u[2]}){_coupled(sim)}"
        )
    print(f"followed after the jam: {summary['followed_after_jam']} of {after} instants")
    if summary["det_ratio_min_after_jam"] is not None:
        print(
            f"det ratio after the jam: {summary['det_ratio_min_after_jam']:.4f} to "
            f"{summary['det_ratio_max_after_jam']:.4f}{unit}; largest condition number of J_a "
            f"(unit-free, L = {model.length_scale:.4g} m) "
            f"{summary['condition_max_after_jam']:.1f} (before the jam "
            f"{summary['condition_max_before_jam'] or float('nan'):.1f})"
        )
        lo, hi = summary["backup_value_min"], summary["backup_value_max"]
        if sim.backup_type == "P":
            print(f"backup displacement: {_num(lo)} to {_num(hi)} {value_u}")
        else:
            lo, hi = _signed(math.degrees(lo), 2), _signed(math.degrees(hi), 2)
            print(f"backup angle: {lo} to {hi} deg")
    lost = sim.failures()
    if lost:
        k, t, status, why = lost[0]
        counts = {}
        for _, _, s, _ in lost:
            counts[s] = counts.get(s, 0) + 1
        parts = ", ".join(f"{n} {RecoveryStatus(s).name.lower()}" for s, n in counts.items())
        print(f"not followed: {len(lost)} instants ({parts}); first at instant {k}, t = {t:g} s:")
        print(f"  {why}")
        if status == RecoveryStatus.SINGULAR_RECONFIGURATION:
            helping = restoring_locations(model, sim.poses, branch)
            if sim.location.name not in helping:
                others = ", ".join(helping) if helping else "none"
                print(
                    f"  no axis can help at {sim.location.name}: every failure case of branch "
                    f"{branch} along the path has a zero row B there; the locations that can: "
                    f"{others}"
                )
    if args.animation:
        print(f"animation: {args.animation} ({min(args.frames, sim.T)} frames)")


def _coupled(sim):
    """The torque note for a branch with a second active joint (eq. 23 of the chapter)."""
    if len(sim.model.active[sim.branch]) < 2:
        return ""
    return "; plus a share of the branch's other active joint's torque (a second active joint)"


#: The ``simulate`` command: its sub-parser (:func:`register`) or a parser of its own
#: (:func:`main`).
COMMAND = Command(
    "simulate",
    run_command,
    help="a joint jams along a path and the backup takes over",
    add_arguments=add_arguments,
    description=(
        "Simulate the jam of an active joint along a path of task poses: the jammed joint "
        "is frozen, the backup at a location is released (its axis: --axis, or the "
        "combined s_opt of eqs. (13)-(18) over the path), and the reconfigured branch "
        "follows the rest of the path by continuation; report the ratio of eq. (12) along "
        "the path, the instants it cannot follow and why, and optionally write an offline "
        "HTML animation. Two jams (--second-jam BRANCH JOINT --second-at T --second-location "
        "NAME [--second-axis X Y Z]): a second joint jams, in the same branch or another, at "
        "another instant or together with the first; each branch's new chain (in one branch, "
        "the second built from the first) follows the path by continuation with the same "
        "statuses, and the ratio of determinants after both is reported (at a jam taken "
        "together: the product of the single ratios across branches, the ratio of 2 x 2 "
        "determinants in one branch)."
    ),
)
register, main = COMMAND.register, COMMAND.main

if __name__ == "__main__":
    sys.exit(main())
