"""``python -m ftjam study``: the design study over many poses, every branch and location."""

from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

from ..design import search_location
from ..regions import LENGTH_KINDS, characteristic_length, unit_free_log_w
from ..study import COND_MAX, run_study, sample_poses, study_memory
from ._args import (
    DEFAULT_MODEL,
    add_count,
    add_json,
    add_model,
    add_no_progress,
    add_seed,
    add_skip_unreachable,
    backup_locations,
    check_branch,
    distinct,
    print_json,
    read_reachable_poses,
    refused,
    search_link,
)
from ._command import Command

__all__ = ["COMMAND", "register", "add_arguments", "study_from_args", "run_command", "main"]

#: Poses sampled when neither ``--poses`` nor ``--poses-file`` is given.
DEFAULT_POSES = 100


def add_arguments(p):
    """Add the options of ``study`` to a parser.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The ``study`` sub-parser, or a parser of its own (:func:`main`).
    """
    add_model(p)
    add_count(
        p,
        "--poses",
        f"number of task poses c_t (sampled; default {DEFAULT_POSES}; with --poses-file: "
        "the first N)",
    )
    add_seed(p, "seed of the pose sampling")
    p.add_argument(
        "--poses-file",
        default=None,
        metavar="F",
        help="CSV file of poses (theta_x,theta_y,theta_z in degrees, p_x,p_y,p_z in metres)",
    )
    add_skip_unreachable(p)
    p.add_argument(
        "--locations",
        nargs="+",
        default=None,
        metavar="L",
        help="backup locations by name (default: every candidate of the model; A is the paper's)",
    )
    p.add_argument(
        "--branches",
        nargs="+",
        type=int,
        default=None,
        metavar="I",
        help="0-based branches to study (default: every branch of the model)",
    )
    p.add_argument(
        "--keep-near-singular",
        action="store_true",
        help=f"also study the poses whose condition number exceeds {COND_MAX:g} (counted anyway)",
    )
    p.add_argument(
        "--search-location",
        default=None,
        metavar="LINK",
        help="also search the best backup point over the description's region of this link "
        "(an index, 0 the base, or a link name) with its axis, per studied branch",
    )
    p.add_argument(
        "--objective",
        choices=("product", "paper"),
        default="product",
        help="objective of --search-location: sum log f at the best axis (product, default) "
        "or the paper's log w_opt at s_opt",
    )
    p.add_argument(
        "--length",
        type=_length,
        default="platform",
        metavar="L",
        help="characteristic length of the unit-free scores: platform (default), workspace, "
        "size or a positive number of metres",
    )
    p.add_argument(
        "--workers",
        type=_workers,
        default=None,
        metavar="N",
        help="processes that build and combine the (branch, location) pairs at once (default: "
        "one per processor for a large study, else 1); the results do not depend on it",
    )
    add_json(p)
    add_no_progress(p)


def _workers(text):
    """``--workers``: a positive integer."""
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text!r}")
    return value


def _length(text):
    """``--length``: a kind of :func:`ftjam.regions.characteristic_length` or metres."""
    if text in LENGTH_KINDS:
        return text
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(
            f"must be one of {', '.join(LENGTH_KINDS)} or a positive number, got {text!r}"
        )
    return value


def _search_link(parser, text, model, branches=None):
    """``--search-location``: a link index or a link name of the model."""
    return search_link(parser, model, text, branches)


def _available_memory():
    """Bytes of memory available to a new allocation (Linux ``MemAvailable``), or None."""
    try:
        with open("/proc/meminfo", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return None


def _check_memory(parser, c_t, n_pairs, available=None):
    """Refuse a study that cannot fit in memory before any work, with the largest count."""
    available = _available_memory() if available is None else available
    need = study_memory(c_t, n_pairs)
    if available is not None and need > available:
        largest = available // study_memory(1, n_pairs)
        parser.error(
            f"argument --poses: {c_t} poses need about {need / 2**30:.1f} GiB of memory "
            f"(estimated, {n_pairs} branch/location pairs) but {available / 2**30:.1f} GiB are "
            f"available; the largest count that fits is about {largest}"
        )


def _select_locations(parser, names, model):
    candidates = backup_locations(model)
    if names is None:
        return list(candidates.values())
    distinct(parser, names, "--locations")
    unknown = [n for n in names if n not in candidates]
    if unknown:
        parser.error(
            f"argument --locations: unknown backup location(s) {unknown}; the candidates are "
            f"{list(candidates)}"
        )
    return [candidates[n] for n in names]


def study_from_args(args, parser):
    """Run the study that parsed command-line arguments describe.

    Arguments are checked first (exit 2 through ``parser.error``): repeated branches or
    locations, unknown locations, a study too large for the memory, a poses file that cannot
    be read or holds an unreachable pose (unless ``--skip-unreachable``: then the others are
    studied and the skipped ones listed, ``ftjam.cli._args.read_reachable_poses``).

    Parameters
    ----------
    args : argparse.Namespace
        The options of :func:`add_arguments`.
    parser : argparse.ArgumentParser
        The parser that produced ``args``, to report bad arguments.

    Returns
    -------
    ftjam.study.StudyResult
    """
    t0 = time.perf_counter()
    model = args.model
    distinct(parser, args.branches, "--branches")
    for b in args.branches or ():
        check_branch(parser, model, b, "--branches")
    locations = _select_locations(parser, args.locations, model)
    branches = tuple(range(model.n_branches)) if args.branches is None else tuple(args.branches)
    n_pairs = len(branches) * len(locations)
    if args.poses_file is not None:
        poses, args.skipped_unreachable = read_reachable_poses(
            parser, model, args.poses_file, "--poses-file",
            getattr(args, "skip_unreachable", False), args.poses,
            check=lambda n: _check_memory(parser, n, n_pairs),
        )  # fmt: skip
    else:
        if getattr(args, "skip_unreachable", False):
            parser.error("argument --skip-unreachable: only with --poses-file (sampled poses "
                         "are reachable by construction)")  # fmt: skip
        c_t = DEFAULT_POSES if args.poses is None else args.poses
        _check_memory(parser, c_t, n_pairs)
        poses = sample_poses(c_t, args.seed, model)
    t1 = time.perf_counter()
    result = run_study(
        poses,
        model,
        branches,
        locations,
        progress=not getattr(args, "no_progress", False),
        keep_near_singular=getattr(args, "keep_near_singular", False),
        workers=getattr(args, "workers", None),
    )
    result.timing["poses"] = t1 - t0
    result.timing["total"] += t1 - t0
    return result


def run_command(args, parser):
    """The ``study`` command: run, then print a table or JSON; return the exit code.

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
    link = None
    if getattr(args, "search_location", None) is not None:
        link = _search_link(parser, args.search_location, args.model, args.branches)
    try:
        result = study_from_args(args, parser)
        length = characteristic_length(args.model, getattr(args, "length", "platform"))
        searches = []
        if link is not None:
            for b in result.branches:
                searches.append(
                    search_location(
                        args.model, result.poses, b, link, objective=args.objective, length=length
                    )  # fmt: skip
                )
    except ValueError as exc:  # e.g. a workspace box that is almost nowhere reachable
        return refused("study", exc)
    summary = result.to_dict()
    summary["length"] = length
    for row in summary["results"]:
        r = result.results[row["branch"], row["location"]]
        free = unit_free_log_w(r.log_w_opt, r.cases.unit, length)
        row["log_w_opt_unit_free"] = free if np.isfinite(free) else None
    if link is not None:
        summary["location_search"] = [s.to_dict() for s in searches]
    summary["seed"] = None if args.poses_file else args.seed
    summary["poses_file"] = args.poses_file
    summary["skipped_unreachable"] = getattr(args, "skipped_unreachable", [])
    if args.json:
        return print_json(summary)
    print(
        f"design study of {result.model_name}: c_t = {result.c_t} poses, "
        f"{len(result.results)} branch/location pairs"
    )
    n_near = result.near_singular.size
    if n_near:
        what = "kept" if result.kept_near_singular else "excluded"
        print(
            f"{n_near} nearly singular pose(s) (condition number above {result.cond_max:g}) {what}"
        )
    for b in result.branches:
        paper = f" (the paper's branch {b + 1})" if result.model_name == DEFAULT_MODEL else ""
        units = {result.results[b, n].unit for n in result.ranking(b)}
        unit = units.pop() if len(units) == 1 else "mixed"
        print(
            f"\nbranch {b}{paper}: location, s_opt, cases restored, log w_opt, min f_opt "
            f"(ratio unit: {unit})"
        )
        for name in result.ranking(b):
            r = result.results[b, name]
            s = "none" if r.s_opt is None else ", ".join(f"{x:+.3f}" for x in r.s_opt)
            note = f"  ({r.n_unrestorable} cases unrestorable)" if r.n_unrestorable else ""
            restored = f"{r.n_restored}/{r.cases.K}"
            print(
                f"  {name:16s} [{s}]  {restored:>11s}  {r.log_w_opt:12.3f}  {r.min_f_opt:8.4f}"
                f"{note}"
            )
        if result.restores_all(b):
            print(f"  best location by eq. (20): {result.best_location(b)}")
        else:
            print(
                f"  no location restores every case; the best, by the number of cases "
                f"restored: {result.best_location(b)}"
            )
        free = {n: unit_free_log_w(result.results[b, n].log_w_opt, result.results[b, n].cases.unit,
                                   length) for n in result.ranking(b)}  # fmt: skip
        if unit != "1":
            print(f"  unit-free log w_opt (L = {length:.4g} m): "
                  + ", ".join(f"{n} {v:.3f}" for n, v in free.items()))  # fmt: skip
    for s in searches:
        _print_search(s)
    print(f"\nwall time: {result.timing['total']:.2f} s")
    return 0


def _print_search(s):
    """The text report of one location search."""
    what = "sum log f at its best axis" if s.objective == "product" else "log w_opt at s_opt"
    print(
        f"\nlocation search, branch {s.cases.branch}, link {s.cases.link!r} ({s.region.kind} "
        f"region, {s.cases.K} cases, objective: {what})"
    )
    if s.axis is None:
        print("  no point of the region restores every case (every score is -inf)")
    else:
        point = ", ".join(f"{x + 0.0:+.4f}" for x in np.round(s.point, 4))
        axis = ", ".join(f"{x + 0.0:+.3f}" for x in np.round(s.axis, 3))
        print(f"  best point (link frame) [{point}] m, axis [{axis}]")
        print(
            f"  score {s.score:.3f} (per case {s.score / s.cases.K:+.4f}; unit {s.unit}; "
            f"unit-free {s.unit_free_score:.3f}); paper's log w_opt there {s.paper_score:.3f}"
        )
        gap = "" if s.axis_gap is None else f"; axis certified within {s.axis_gap:.1e}"
        print(
            f"  best of the dense sample {s.sample_best:.3f}; {s.n_at_best} of {s.n_starts} "
            f"local starts reached the best{gap}"
            + ("; tied optima: " + str(len(s.alternatives)) if s.tie else "")  # fmt: skip
        )
    for c in s.candidates:
        score = "-inf" if not np.isfinite(c["score"]) else f"{c['score']:.3f}"
        free = "-inf" if not np.isfinite(c["unit_free"]) else f"{c['unit_free']:.3f}"
        print(f"    {c['name']:18s} {c['type']}  {score:>10s} ({c['unit']})  unit-free {free:>10s}")


#: The ``study`` command: its sub-parser (:func:`register`) or a parser of its own (:func:`main`).
COMMAND = Command(
    "study",
    run_command,
    help="the design study over many poses, every branch and backup location",
    add_arguments=add_arguments,
    description=(
        "Run the paper's method over c_t task poses of a manipulator (the paper's example "
        "by default) for every branch, active joint and backup location; report s_opt, "
        "f_opt, the cases restored and log w_opt per location and rank the locations per "
        "branch: those that restore every case first, by eq. (20)."
    ),
)
register, main = COMMAND.register, COMMAND.main

if __name__ == "__main__":
    sys.exit(main())
