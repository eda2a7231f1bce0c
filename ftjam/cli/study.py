"""``python -m ftjam study``: the design study over many poses, every branch and location."""

from __future__ import annotations

import argparse
import functools
import os
import sys
import time

from ..checks import MAX_SPEED_RATIO, MAX_TORQUE_RATIO
from ..design import search_location
from ..plotting.study import branch_label  # the one rule of branch numbers
from ..regions import LENGTH_KINDS
from ..study import (
    COND_MAX,
    JAM_COUNTS,
    PAIR_MAX_CELLS,
    SCORE_HEADER,
    format_number,
    location_table,
    pair_table,
    run_pair_study,
    run_study,
    sample_poses,
    study_memory,
)
from ._args import (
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
        f"number of task poses c_t (sampled; default {DEFAULT_POSES}); with --poses-file: "
        "the first N poses of the file (default: every pose of the file)",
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
        help="the length that makes ratios unit-free, for the ranking, the actuator band and the "
        "scores: platform (default, the platform's radius), workspace, size or a positive "
        "number of metres",
    )
    p.add_argument(
        "--max-speed-ratio",
        type=_ratio,
        default=MAX_SPEED_RATIO,
        metavar="X",
        help="the actuator band: a case is restored when the backup turns at most X times the "
        f"jammed joint's rate (1/f, unit-free; default {MAX_SPEED_RATIO:g}), else marginal",
    )
    p.add_argument(
        "--max-torque-ratio",
        type=_ratio,
        default=MAX_TORQUE_RATIO,
        metavar="Y",
        help="the actuator band: ... and carries at most Y times its torque (f, or eq. 23 of "
        f"'After the jam' with a second active joint; default {MAX_TORQUE_RATIO:g})",
    )
    p.add_argument(
        "--workers",
        type=_workers,
        default=None,
        metavar="N",
        help="processes that build and combine the (branch, location) pairs at once (default: "
        "one per processor for a large study, else 1); the results do not depend on it",
    )
    p.add_argument(
        "--jams",
        type=int,
        choices=JAM_COUNTS,
        default=1,
        metavar="K",
        help="jams at once: 1 (default, the paper's) or 2: every pair of active joints, in one "
        "branch (two backups there, at every pair of its locations, the same one twice "
        "included: the ratio of 2 x 2 determinants, combined over the poses) and across "
        "branches (the product of the two single ratios, each branch at its own s_opt), "
        "classified by the same rule; says which pairs no location pair restores",
    )
    p.add_argument(
        "--pair-max-cells",
        type=_workers,
        default=None,
        metavar="N",
        help="with --jams 2: pairs of caps the certified search of two axes in one branch may "
        f"bound (default {PAIR_MAX_CELLS}; more certifies more pairs, slower)",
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


def _ratio(text):
    """``--max-speed-ratio``, ``--max-torque-ratio``: a positive number (``inf``: no bound)."""
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not value > 0:
        raise argparse.ArgumentTypeError(
            f"must be a positive number (inf for no bound), got {text!r}"
        )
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
    ftjam.study.StudyResult or ftjam.study.PairStudyResult
        The second with ``--jams 2``.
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
    study = run_study
    if getattr(args, "jams", 1) == 2:
        cells = getattr(args, "pair_max_cells", None)
        study = functools.partial(run_pair_study, max_cells=cells)
    result = study(
        poses,
        model,
        branches,
        locations,
        progress=not getattr(args, "no_progress", False),
        keep_near_singular=getattr(args, "keep_near_singular", False),
        workers=getattr(args, "workers", None),
        max_speed_ratio=getattr(args, "max_speed_ratio", MAX_SPEED_RATIO),
        max_torque_ratio=getattr(args, "max_torque_ratio", MAX_TORQUE_RATIO),
        length=getattr(args, "length", None),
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
    if getattr(args, "jams", 1) == 2 and getattr(args, "search_location", None) is not None:
        parser.error("argument --search-location: only with --jams 1 (it searches the point "
                     "of one backup)")  # fmt: skip
    if getattr(args, "jams", 1) != 2 and getattr(args, "pair_max_cells", None) is not None:
        parser.error("argument --pair-max-cells: only with --jams 2")
    if getattr(args, "search_location", None) is not None:
        link = _search_link(parser, args.search_location, args.model, args.branches)
    try:
        result = study_from_args(args, parser)
        length = result.rule.length
        searches = []
        if link is not None:
            for b in result.branches:
                searches.append(
                    search_location(
                        args.model,
                        result.poses,
                        b,
                        link,
                        objective=args.objective,
                        length=length,
                        max_speed_ratio=result.rule.max_speed_ratio,
                        max_torque_ratio=result.rule.max_torque_ratio,
                    )  # fmt: skip
                )
    except ValueError as exc:  # e.g. a workspace box that is almost nowhere reachable
        return refused("study", exc)
    summary = result.to_dict()
    summary["length"] = length
    if link is not None:
        summary["location_search"] = [s.to_dict() for s in searches]
    summary["seed"] = None if args.poses_file else args.seed
    summary["poses_file"] = args.poses_file
    summary["skipped_unreachable"] = getattr(args, "skipped_unreachable", [])
    if args.json:
        return print_json(summary)
    pairs = None
    if getattr(args, "jams", 1) == 2:
        pairs, result = result, result.single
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
    print(SCORE_HEADER)
    print(result.rule.describe())
    for b in result.branches:
        print(f"\n{branch_label(b, result.model_name)}")
        print(location_table(result, b, header=False))
        best = result.best_location(b)
        if result.restores_all(b):
            print(f"best location: {best} (restores every case within the band)")
        else:
            print(f"best location, by the cases it restores: {best}")
    for s in searches:
        _print_search(s)
    if pairs is not None:
        print(f"\ntwo jams at once: {len(pairs.pairs)} pairs of active joints")
        print(pair_table(pairs))
        result = pairs
    print(f"\nwall time: {result.timing['total']:.2f} s")
    return 0


def _print_search(s):
    """The text report of one location search: the optimum, then the candidates ranked with it."""
    what = "sum log f at its best axis" if s.objective == "product" else "log w_opt at s_opt"
    print(
        f"\nlocation search, branch {s.cases.branch}, link {s.cases.link!r} ({s.region.kind} "
        f"region, {s.cases.K} cases, objective: {what})"
    )
    if s.axis is None:
        print("  no point of the region restores every case (every score is -inf)")
    else:
        point = ", ".join(format_number(x, "+.4f") for x in s.point)
        axis = ", ".join(format_number(x, "+.3f") for x in s.axis)
        print(f"  best point (link frame) [{point}] m, axis [{axis}]")
        score, per_case = format_number(s.score, ".3f"), format_number(s.score / s.cases.K, "+.4f")
        free, paper = format_number(s.unit_free_score, ".3f"), format_number(s.paper_score, ".3f")
        print(
            f"  score {score} (per case {per_case}; unit {s.unit}; unit-free {free}); paper's "
            f"log w_opt there {paper}"
        )
        gap = "" if s.axis_gap is None else f"; axis certified within {s.axis_gap:.1e}"
        print(
            f"  best of the dense sample {format_number(s.sample_best, '.3f')}; {s.n_at_best} of "
            f"{s.n_starts} local starts reached the best{gap}"
            + ("; tied optima: " + str(len(s.alternatives)) if s.tie else "")  # fmt: skip
        )
    print(
        f"  the search and the candidates, ranked by the cases restored within the band, then "
        f"restored or marginal, then the unit-free score (the sum of log f over the cases "
        f"with f > 0, each ratio divided by L^e, L = {s.length:.4g}):"
    )
    print(
        f"    {'rank':5s} {'name':18s} {'type':4s} {'restored':>9s} {'marginal':>8s} "
        f"{'unrestorable':>12s} {'score':>10s} {'unit':5s} {'unit-free':>10s}"
    )
    for c in s.ranking():
        print(
            f"    {c['rank']:5s} {c['name']:18s} {c['type']:4s} "
            f"{str(c['n_restored']) + '/' + str(s.cases.K):>9s} {c['n_marginal']:8d} "
            f"{c['n_unrestorable']:12d} {format_number(c['score'], '.3f'):>10s} {c['unit']:5s} "
            f"{format_number(c['unit_free'], '.3f'):>10s}"
        )
    print(f"  best: {s.ranking()[0]['name']}")


#: The ``study`` command: its sub-parser (:func:`register`) or a parser of its own (:func:`main`).
COMMAND = Command(
    "study",
    run_command,
    help="the design study over many poses, every branch and backup location",
    add_arguments=add_arguments,
    description=(
        "Run the paper's method over c_t task poses of a manipulator (the paper's example "
        "by default) for every branch, active joint and backup location; report s_opt, "
        "f_opt, the cases restored (within the actuator band), marginal (restored outside "
        "it) and unrestorable (a ratio zero within the description's precision) and log w_opt "
        "per location, and rank the locations per branch: by the cases restored within the "
        "band, then by the unit-free log w_opt of eq. (20). Two jams at once (--jams 2): "
        "after the single study, every pair of active joints, in one branch (two backups "
        "there at a pair of its locations, the ratio |det N^T C_r| / |det N^T C_j| of 2 x 2 "
        "determinants, not the product of the single ratios; the two axes combined over the "
        "poses) and across branches (the product of the single ratios: each branch's s_opt "
        "is the pairs' optimum too), with the same restoration rule, the best location pair "
        "of each, and the pairs no location pair restores."
    ),
)
register, main = COMMAND.register, COMMAND.main

if __name__ == "__main__":
    sys.exit(main())
