"""The benchmark's targets, the sizes it measures at, and the check of figures against them."""

from __future__ import annotations

__all__ = [
    "TARGETS",
    "SCALE_POSES",
    "SCALE_STUDIES",
    "SCALING_K",
    "FULL_MEASURED_K",
    "FULL_SAMPLE_COLUMNS",
    "TILE_DEGREES",
    "COMBINE_TARGET_K",
    "SET_KINDS",
    "KINDS_K",
    "ISOTROPIC_K",
    "QUIET_ESTIMATES",
    "targets_met",
]

#: The issue's targets, checked (not asserted) in the report.
TARGETS = {
    "scale_study_seconds": 60.0,
    "scale_study_peak_memory_mb": 2048.0,
    "example_scale_study_seconds": 120.0,
    "study_seconds": 20.0,
    "model_study_seconds": 30.0,
    "study_peak_memory_mb": 1024.0,
    "combine_seconds": 60.0,
    "scale_study_branch_spread": 2.0,
    "combine_peak_memory_mb": 1024.0,
    "pruned_max_disagreement": 1e-12,
    "speedup_vs_literal": 1000.0,
    "max_disagreement": 1e-9,
    "ik_seconds": 5.0,
    "cost_per_case_vs_example": 2.0,
    "simulate_seconds": 5.0,
    "animation_seconds": 30.0,
}

#: Poses of the two studies at scale (:func:`scale_studies`).
SCALE_POSES = 100_000

#: The studies at scale: (model, locations or ``None`` for all, the target's key in
#: :data:`TARGETS`). The Gough-Stewart platform at the one location where every case is
#: restorable, and the paper's example at all its candidate locations.
SCALE_STUDIES = (
    ("gough-stewart", ("base_out",), "scale_study_seconds"),
    ("paper-3rrrs", None, "example_scale_study_seconds"),
)

#: The c_t of the method comparison.
COMPARISON_CT = (1, 10, 100, 1000, 10000)

#: The numbers of cases at which :func:`combine_scaling` times the combination.
SCALING_K = (10_000, 100_000, 1_000_000)

#: Up to this many cases the full path of :func:`ftjam.combination.combine` is timed whole.
FULL_MEASURED_K = 20_000

#: Beyond :data:`FULL_MEASURED_K`, the full path's time is that of this many columns of ``G``
#: (random candidates, every case; the best of three runs), times ``K`` over their number: the
#: log weights of eq. (16) are ``K`` such columns and the rest of the combination is ``O(K)``.
FULL_SAMPLE_COLUMNS = 64

#: Standard deviation, in degrees, of the random turns of the copies in :func:`scaled_cases`.
TILE_DEGREES = 1.0

#: The number of cases at which the combination's targets apply (real cases: the example's
#: branch 1 at location A and ``5 * 10**5`` poses).
COMBINE_TARGET_K = 1_000_000

#: The kinds of case sets :func:`~ftjam.bench.kinds_table` combines side by side.
SET_KINDS = ("real", "copies", "isotropic")

#: The numbers of cases of the real sets and their copies in :func:`~ftjam.bench.kinds_table`.
KINDS_K = (10_000, 100_000, 1_000_000)

#: The numbers of cases of the isotropic sets (the worst case: about ``K**2`` terms).
ISOTROPIC_K = (10_000, 30_000)


#: The time targets and, for :func:`targets_met` with ``quiet=True``, the figure that
#: estimates each on a machine that runs nothing else: the processor time (over the
#: processors, for a study that spreads its work over worker processes).
QUIET_ESTIMATES = {
    "study_seconds": "study_quiet_seconds",
    "ik_seconds": "ik_cpu_seconds",
    "simulate_seconds": "simulate_cpu_seconds",
    "animation_seconds": "animation_cpu_seconds",
    "combine_seconds": "cpu_seconds",
}


def _time(fig, key, quiet):
    """``fig[key]``, or with ``quiet`` its estimate on an idle machine (:data:`QUIET_ESTIMATES`)."""
    return fig.get(QUIET_ESTIMATES[key], fig[key]) if quiet else fig[key]


def targets_met(fig, quiet=False):
    """Which of :data:`TARGETS` the figures meet.

    Parameters
    ----------
    fig : dict
        The figures of :func:`run_bench` updated with :func:`run_study_process` (and, for the
        combination's targets, with ``scaling`` rows up to :data:`COMBINE_TARGET_K` cases).
    quiet : bool, optional
        Judge the time targets on the estimates of :data:`QUIET_ESTIMATES` (processor time;
        a study's over its processors) instead of the wall times: what the figures say of a
        machine that runs nothing else, when the one measured was shared. The memory, spread
        and agreement targets are the same either way.

    Returns
    -------
    dict of str to bool
        One entry per key of :data:`TARGETS` that the figures measure; ``study_seconds`` is
        checked against ``model_study_seconds`` for a manipulator other than the example.
        ``combine_seconds`` is the pruned path's time on :data:`COMBINE_TARGET_K` real cases
        (the ``kinds`` rows of :func:`~ftjam.bench.kinds_table`), ``combine_peak_memory_mb``
        its memory in a fresh process at that size (the ``scaling`` rows);
        ``scale_study_branch_spread`` holds when the Gough-Stewart study at scale spent at most
        twice as long on its slowest branch as on its fastest; ``pruned_max_disagreement``
        holds when every scaling row agrees within it, with the same decisions and bounds that
        hold.
    """
    example = fig.get("study_model", "paper-3rrrs") == "paper-3rrrs"
    seconds = TARGETS["study_seconds" if example else "model_study_seconds"]
    met = {}
    if "study_seconds" in fig:
        met["study_seconds"] = _time(fig, "study_seconds", quiet) <= seconds
        met["study_peak_memory_mb"] = fig["study_peak_memory_mb"] <= TARGETS["study_peak_memory_mb"]
    met["speedup_vs_literal"] = fig["speedup_vs_literal"] >= TARGETS["speedup_vs_literal"]
    met["max_disagreement"] = fig["max_disagreement"] <= TARGETS["max_disagreement"]
    if "ik_seconds" in fig:
        met["ik_seconds"] = _time(fig, "ik_seconds", quiet) <= TARGETS["ik_seconds"]
    for key in ("simulate_seconds", "animation_seconds"):
        if key in fig:
            met[key] = _time(fig, key, quiet) <= TARGETS[key]
    if "cost_per_case_vs_example" in fig:
        met["cost_per_case_vs_example"] = (
            fig["cost_per_case_vs_example"] <= TARGETS["cost_per_case_vs_example"]
        )
    for row in fig.get("scale_studies") or []:
        ok = _time(row, "study_seconds", quiet) <= TARGETS[row["target"]]
        met[row["target"]] = met.get(row["target"], True) and ok
        memory_ok = row["study_peak_memory_mb"] <= TARGETS["scale_study_peak_memory_mb"]
        met["scale_study_peak_memory_mb"] = (
            met.get("scale_study_peak_memory_mb", True) and memory_ok
        )
    for row in fig.get("scale_studies") or []:
        spread = row.get("study_branch_spread")
        if spread is not None and row["target"] == "scale_study_seconds":
            met["scale_study_branch_spread"] = spread <= TARGETS["scale_study_branch_spread"]
    real = [r for r in fig.get("kinds") or [] if r["kind"] == "real"]
    real = [r for r in real if r["K"] >= COMBINE_TARGET_K]
    if real:
        met["combine_seconds"] = all(
            _time({"combine_seconds": r["seconds"], **r}, "combine_seconds", quiet)
            <= TARGETS["combine_seconds"]
            for r in real
        )
    rows = fig.get("scaling") or []
    big = [r for r in rows if r["K"] >= COMBINE_TARGET_K]
    if big:
        if all("pruned_peak_memory_mb" in r for r in big):
            met["combine_peak_memory_mb"] = all(
                r["pruned_peak_memory_mb"] <= TARGETS["combine_peak_memory_mb"] for r in big
            )
    if rows:
        limit = TARGETS["pruned_max_disagreement"]
        met["pruned_max_disagreement"] = all(
            r.get("same_decisions", True)
            and r.get("bounds_hold", True)
            and max(
                r.get(key, 0.0)
                for key in ("max_disagreement", "sample_disagreement", "top_disagreement")
            )
            <= limit
            for r in rows
        )
    return met
