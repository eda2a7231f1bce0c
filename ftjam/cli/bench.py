"""``python -m ftjam bench``: literal vs identity, the full vs the pruned combination, the study."""

from __future__ import annotations

import argparse
import platform
import sys

import numpy as np

from .. import bench as _bench
from ..bench import (
    ISOTROPIC_K,
    KINDS_K,
    SCALE_POSES,
    SCALING_K,
    TARGETS,
    default_location,
    ik_timing,
    kinds_table,
    load_average,
    model_study_figures,
    run_bench,
    run_comparison,
    run_study_process,
    scale_studies,
    simulate_timing,
    targets_met,
)
from ..workers import usable_cpus
from ._args import (
    DEFAULT_MODEL,
    add_count,
    add_json,
    add_model,
    add_output,
    add_seed,
    backup_locations,
    check_instants,
    manipulator,
    print_json,
    write_json,
)
from ._command import Command

__all__ = ["COMMAND", "register", "add_arguments", "run_command", "main"]


def add_arguments(p):
    """Add the options of ``bench`` to a parser.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The ``bench`` sub-parser, or a parser of its own (:func:`main`).
    """
    add_model(  # the name itself, loaded by run_command (a study process loads it again)
        p,
        f"a manipulator of the catalogue or a description file (default {DEFAULT_MODEL}, "
        "the paper's example)",
        load=False,
    )
    add_count(p, "--poses", "c_t (default 10000)", default=10_000)
    add_seed(p, "seed of the poses")
    p.add_argument(
        "--location",
        default=None,
        metavar="L",
        help="backup location of the benchmark cases and the study (default: A, or the first "
        "location of the model where every failure case is restorable)",
    )
    add_json(p, "print the figures as JSON")
    p.add_argument("--no-study", action="store_true", help="skip the study runs")
    add_count(
        p,
        "--study-poses",
        f"poses of the two studies at scale (default {SCALE_POSES})",
        SCALE_POSES,
    )
    p.add_argument("--no-scale-studies", action="store_true", help="skip the two studies at scale")
    add_count(
        p,
        "--scaling",
        "numbers of cases for the full vs pruned combination (default "
        f"{' '.join(str(k) for k in SCALING_K)})",
        default=list(SCALING_K),
        metavar="K",
        nargs="+",
    )
    p.add_argument("--no-scaling", action="store_true", help="skip the full vs pruned combination")
    add_count(
        p,
        "--kinds",
        "numbers of cases of the real and copied sets combined side by side (default "
        f"{' '.join(str(k) for k in KINDS_K)}; the real ones from the example's branch 1 at "
        "location A, half as many sampled poses)",
        default=list(KINDS_K),
        metavar="K",
        nargs="+",
    )
    add_count(
        p,
        "--isotropic",
        "numbers of cases of the random isotropic sets (the worst case; default "
        f"{' '.join(str(k) for k in ISOTROPIC_K)})",
        default=list(ISOTROPIC_K),
        metavar="K",
        nargs="+",
    )
    p.add_argument(
        "--no-kinds", action="store_true", help="skip the three kinds of case sets side by side"
    )
    p.add_argument(
        "--no-ik", action="store_true", help="skip the inverse-kinematics timing (gough-stewart)"
    )
    add_count(
        p, "--instants", "path instants of the jam simulation (default 1000; at least 2)", 1000
    )
    p.add_argument(
        "--no-simulate",
        action="store_true",
        help="skip the jam simulation (gough-stewart, 1000 path instants) and its animation",
    )
    p.add_argument("--compare", action="store_true", help="also run the method comparison over c_t")
    add_output(
        p, "--output", "write the figures (JSON) to FILE (its folder must exist)", metavar="FILE"
    )


def run_command(args, parser=None):
    """The ``bench`` command; returns the exit code (0 even when a target is missed).

    Parameters
    ----------
    args : argparse.Namespace
        The options of :func:`add_arguments` (already checked by the parser).
    parser : argparse.ArgumentParser, optional
        Reports a bad ``--model`` or ``--location`` (exit status 2).

    Returns
    -------
    int
        0.
    """
    if parser is None:
        parser = argparse.ArgumentParser(prog="python -m ftjam bench")
    try:
        model = manipulator(args.model)
    except argparse.ArgumentTypeError as exc:
        parser.error(f"argument --model: {exc}")
    locations = backup_locations(model)
    name = default_location(model) if args.location is None else args.location
    if name not in locations:
        parser.error(
            f"argument --location: {name!r} is not a backup location of {model.name}; choose "
            f"from {', '.join(locations)}"
        )
    if not args.no_simulate:  # refused before any benchmark runs, not minutes later
        check_instants(parser, args.instants)
    example = args.model == DEFAULT_MODEL
    scaling = None if args.no_scaling else args.scaling
    fig = run_bench(args.poses, args.seed, location=locations[name], model=model, scaling=scaling)
    if not args.no_kinds:
        fig["kinds"] = kinds_table(args.kinds, args.isotropic, args.seed)
    if not args.no_ik:
        fig.update(ik_timing(n_poses=args.poses, seed=args.seed))
    if not args.no_simulate:
        fig.update(simulate_timing(n_instants=args.instants, frames=min(40, args.instants)))
    if not args.no_study:
        if example:
            fig.update(run_study_process(args.poses, args.seed, (name,)))
        else:
            fig.update(model_study_figures(args.model, args.poses, args.seed, name))
    if not args.no_study and not args.no_scale_studies:
        fig["scale_studies"] = scale_studies(args.study_poses, args.seed)
    if not args.no_study or scaling is not None or not args.no_kinds:
        fig["targets"] = TARGETS
        fig["targets_met"] = targets_met(fig)
        fig["targets_met_quiet"] = targets_met(fig, quiet=True)
    fig["machine"] = {
        "python": platform.python_version(),
        "numpy": np.__version__,
        "processor": platform.machine(),
        "processors": usable_cpus(),
        "load_average": load_average(),
    }
    if args.compare:
        fig["comparison"] = run_comparison(seed=args.seed)
    if args.output:
        write_json(args.output, fig, indent=1)
    if args.json:
        return print_json(fig)
    print(
        f"log weights of eq. (16), {fig['model']}, branch {fig['branch']}, location "
        f"{fig['location']}: K = {fig['K']} cases, {fig['G_entries']:.3g} entries of G"
    )
    print(
        f"  literal (two determinants per entry; {fig['literal_subsample_entries']} entries, "
        f"extrapolated): {fig['literal_seconds_extrapolated']:.4g} s"
    )
    print(f"  identity (library log_weights, the full path): {fig['identity_seconds']:.3f} s")
    print(f"  speed-up over literal: {fig['speedup_vs_literal']:.3g}x")
    print(
        f"  largest relative disagreement: {fig['max_disagreement']:.2e} "
        f"(literal, on the subsample, {fig['max_disagreement_literal']:.2e}; every log w_k "
        f"against a log per entry {fig['max_disagreement_plain']:.2e})"
    )
    if "scaling" in fig:
        _print_scaling(fig["scaling"])
    if "kinds" in fig:
        _print_kinds(fig["kinds"])
    if "ik_seconds" in fig:
        print(
            f"inverse kinematics, {fig['ik_model']}: {fig['ik_poses']} poses "
            f"({fig['ik_branch_solves']} branch solves) in {fig['ik_seconds']:.2f} s "
            f"(processor time {fig['ik_cpu_seconds']:.2f} s), "
            f"{fig['ik_reachable']} reachable, largest residual {fig['ik_max_residual']:.1e}"
        )
    if "simulate_seconds" in fig:
        print(
            f"jam simulation, {fig['simulate_model']} (backup at {fig['simulate_location']}): "
            f"{fig['simulate_instants']} path instants in {fig['simulate_seconds']:.2f} s "
            f"(processor time {fig['simulate_cpu_seconds']:.2f} s), "
            f"{fig['simulate_followed']} followed; animation of {fig['animation_frames']} frames "
            f"in {fig['animation_seconds']:.1f} s, {fig['animation_bytes'] / 1e6:.1f} MB"
        )
    if "study_seconds" in fig:
        print(
            f"study of {fig['study_model']}, c_t = {fig['study_c_t']}, location "
            f"{', '.join(fig['study_locations'])}, branches {fig['study_branches']}: "
            f"{fig['study_seconds']:.2f} s wall, peak memory {fig['study_peak_memory_mb']:.0f} MB, "
            f"{fig['study_cases']} cases, {1e6 * fig['study_seconds_per_case']:.1f} us per case "
            f"(processor time {fig['study_cpu_seconds']:.2f} s{_quiet(fig)})"
        )
        if "cost_per_case_vs_example" in fig and not example:
            print(
                f"  the example's study (location A): {fig['example_study_seconds']:.2f} s, "
                f"{fig['example_study_cases']} cases, "
                f"{1e6 * fig['example_study_seconds_per_case']:.1f} us per case; cost per case "
                f"{fig['cost_per_case_vs_example']:.2f}x the example's "
                f"({fig['cpu_cost_per_case_vs_example']:.2f}x in processor time)"
            )
    for row in fig.get("scale_studies") or []:
        print(
            f"study at scale, {row['study_model']}, c_t = {row['study_c_t']} (inverse "
            f"kinematics included), location(s) {', '.join(row['study_locations'])}: "
            f"{row['study_seconds']:.1f} s wall (target {TARGETS[row['target']]:.0f} s), peak "
            f"memory {row['study_peak_memory_mb']:.0f} MB (target "
            f"{TARGETS['scale_study_peak_memory_mb']:.0f} MB), {row['study_cases']} cases"
        )
        print(f"  processor time {row['study_cpu_seconds']:.1f} s{_quiet(row)}")
        if row.get("study_branch_seconds"):
            times = ", ".join(f"{b}: {t:.1f} s" for b, t in row["study_branch_seconds"].items())
            spread = row.get("study_branch_spread")
            print(
                f"  per branch (cases and combination): {times}"
                + ("" if spread is None else f"; slowest over fastest {spread:.2f}")
            )
            kept = ", ".join(
                f"{p['branch']}/{p['location']}: {p['kept']} of {p['candidates']}"
                + (" (fragile)" if p["fragile"] else "")
                for p in row.get("study_pairs", [])
            )
            print(f"  kept candidates per pair: {kept}")
    if "targets_met" in fig:
        load = fig["machine"]["load_average"]
        for key, label in (("targets_met", ""), ("targets_met_quiet", " (quiet-machine estimate)")):
            missed = [k for k, ok in fig[key].items() if not ok]
            print(
                f"targets{label}: " + ("all met" if not missed else "missed: " + ", ".join(missed))
            )
        print(
            f"  (the time targets on the wall times, then on the processor times, a study's "
            f"over its {fig['machine']['processors']} processors; load average {load:.2f} at "
            "the end)"
        )
    return 0


def _quiet(row):
    """``, over N processors X s; load average a-b`` of a study's figures (empty without)."""
    if "study_quiet_seconds" not in row:
        return ""
    before, after = row["study_load_average"]
    return (
        f", of its process and workers; over {row['study_cores']} processors "
        f"{row['study_quiet_seconds']:.1f} s; load average {before:.1f} before, {after:.1f} after"
    )


def _print_scaling(rows):
    """The table of :func:`ftjam.bench.combine_scaling`."""
    print(
        "combine (eqs. 13-20) on the same cases, in the study's chunks of columns of G; seconds "
        "(* extrapolated: literal from its time per entry, full from sampled columns of G):"
    )
    print(
        f"  {'K':>9} {'literal':>10} {'full':>10} {'pruned':>8} {'speed-up':>9} "
        f"{'peak MB':>8} {'kept':>6} {'terms/K^2':>10}  agreement"
    )
    for r in rows:
        lit = r["literal_seconds_extrapolated"]
        lit = "-" if lit is None else f"{lit:.3g}*"
        full = f"{r['full_seconds']:.3g}" + ("" if r["full_measured"] else "*")
        mem = f"{r['pruned_peak_memory_mb']:.0f}" if "pruned_peak_memory_mb" in r else "-"
        if r["full_measured"]:
            agree = f"{r['max_disagreement']:.1e}, decisions " + (
                "the same" if r["same_decisions"] else "DIFFER"
            )
        else:
            agree = (
                f"sampled columns {r['sample_disagreement']:.1e}, top "
                f"{r['top_disagreement']:.1e}, bounds " + ("hold" if r["bounds_hold"] else "FAIL")
            )
        print(
            f"  {r['K']:>9} {lit:>10} {full:>10} {r['pruned_seconds']:>8.3f} "
            f"{r['speedup_vs_full']:>8.3g}x {mem:>8} {r['kept']:>6} "
            f"{r['terms_fraction']:>10.2e}  {agree}"
        )
    sampled = rows[-1]["sampled"] if rows else 0
    print(
        f"  (the first {sampled} cases come from the sampled poses, the others are turned "
        "copies; peak MB: a fresh process that loads the cases and combines them, VmHWM)"
    )


def _print_kinds(rows):
    """The table of :func:`ftjam.bench.kinds_table`."""
    print(
        "the pruned combination on three kinds of case sets (real: the example's branch 1 at "
        "location A; copies: sampled cases and turned copies of them; isotropic: random rows, "
        "the worst case, not a target):"
    )
    print(
        f"  {'kind':>9} {'K':>9} {'seconds':>8} {'cpu s':>8} {'kept':>8} {'by pruning':>10} "
        f"{'terms/K^2':>10} {'ns/term':>8}"
    )
    for r in rows:
        cpu = f"{r['cpu_seconds']:>8.3f}" if "cpu_seconds" in r else f"{'-':>8}"
        print(
            f"  {r['kind']:>9} {r['K']:>9} {r['seconds']:>8.3f} {cpu} {r['kept']:>8} "
            f"{r['kept_by_pruning']:>10} {r['terms_fraction']:>10.2e} {r['ns_per_term']:>8.2f}"
            + ("  fragile" if r["fragile"] else "")
        )


#: The ``bench`` command: its sub-parser (:func:`register`) or a parser of its own (:func:`main`).
COMMAND = Command(
    "bench",
    run_command,
    help="benchmarks: literal vs identity, full vs pruned combination, the full study",
    add_arguments=add_arguments,
    description=_bench.__doc__.split("\n\n")[0],
)
register, main = COMMAND.register, COMMAND.main

if __name__ == "__main__":
    sys.exit(main())
