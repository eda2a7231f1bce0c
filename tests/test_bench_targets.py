"""The benchmark's targets: the combination's targets at a million real cases, the spread of the
branches' times in the Gough-Stewart study at scale.

The room ``ftjam.bench._targets``.
"""

from ftjam.bench import targets_met

BASE = {"speedup_vs_literal": 1e4, "max_disagreement": 0.0}


def test_the_combination_targets_apply_at_a_million_cases():
    row = {
        "K": 10**6,
        "pruned_seconds": 61.0,
        "pruned_peak_memory_mb": 900.0,
        "max_disagreement": 0.0,
        "same_decisions": True,
    }
    met = targets_met({**BASE, "scaling": [row]})
    assert met["combine_peak_memory_mb"] and met["pruned_max_disagreement"]
    row["bounds_hold"] = False
    assert not targets_met({**BASE, "scaling": [row]})["pruned_max_disagreement"]


def test_the_combine_time_target_is_measured_on_real_cases_not_on_copies():
    # the turned copies of sampled cases prune far better than real sets: their time does not
    # decide the target; the real set of a million cases does
    copies = {"K": 10**6, "pruned_seconds": 1.0, "max_disagreement": 0.0}
    assert "combine_seconds" not in targets_met({**BASE, "scaling": [copies]})
    kinds = [
        {"kind": "copies", "K": 10**6, "seconds": 1.0},
        {"kind": "isotropic", "K": 30_000, "seconds": 500.0},  # the worst case, not a target
        {"kind": "real", "K": 10**5, "seconds": 80.0},  # below the target's size
        {"kind": "real", "K": 10**6, "seconds": 59.0},
    ]
    assert targets_met({**BASE, "kinds": kinds})["combine_seconds"]
    kinds[-1]["seconds"] = 61.0
    assert not targets_met({**BASE, "kinds": kinds})["combine_seconds"]


def test_the_branches_of_the_study_at_scale_take_times_within_a_factor_of_two():
    row = {"target": "scale_study_seconds", "study_seconds": 50.0, "study_peak_memory_mb": 1e3}
    example = {**row, "target": "example_scale_study_seconds", "study_branch_spread": 9.0}
    met = targets_met({**BASE, "scale_studies": [{**row, "study_branch_spread": 1.9}, example]})
    assert met["scale_study_branch_spread"]
    met = targets_met({**BASE, "scale_studies": [{**row, "study_branch_spread": 2.1}, example]})
    assert not met["scale_study_branch_spread"]


def test_the_quiet_estimate_judges_the_times_on_processor_time():
    # on a shared machine the wall times grow with the others' load: the quiet-machine
    # estimate judges the time targets on the processor time (a study's over its processors),
    # and the memory, spread and agreement targets alike
    study = {
        "target": "scale_study_seconds",
        "study_seconds": 150.0,
        "study_quiet_seconds": 40.0,
        "study_peak_memory_mb": 3000.0,
        "study_branch_spread": 1.2,
    }
    kinds = [{"kind": "real", "K": 10**6, "seconds": 90.0, "cpu_seconds": 30.0}]
    fig = {**BASE, "scale_studies": [study], "kinds": kinds, "ik_seconds": 9.0}
    fig["ik_cpu_seconds"] = 4.0
    wall, quiet = targets_met(fig), targets_met(fig, quiet=True)
    assert not wall["scale_study_seconds"] and quiet["scale_study_seconds"]
    assert not wall["combine_seconds"] and quiet["combine_seconds"]
    assert not wall["ik_seconds"] and quiet["ik_seconds"]
    assert not wall["scale_study_peak_memory_mb"] and not quiet["scale_study_peak_memory_mb"]
    assert wall["scale_study_branch_spread"] and quiet["scale_study_branch_spread"]
    # a figure without its processor time is judged on its wall time
    del study["study_quiet_seconds"]
    assert not targets_met(fig, quiet=True)["scale_study_seconds"]
