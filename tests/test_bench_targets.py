"""The benchmark's targets: the combination's targets at a million cases.

The room ``ftjam.bench._targets``.
"""

from ftjam.bench import targets_met


def test_the_combination_targets_apply_at_a_million_cases():
    row = {
        "K": 10**6,
        "pruned_seconds": 61.0,
        "pruned_peak_memory_mb": 900.0,
        "max_disagreement": 0.0,
        "same_decisions": True,
    }
    met = targets_met({"speedup_vs_literal": 1e4, "max_disagreement": 0.0, "scaling": [row]})
    assert not met["combine_seconds"] and met["combine_peak_memory_mb"]
    assert met["pruned_max_disagreement"]
    row["bounds_hold"] = False
    assert not targets_met({"speedup_vs_literal": 1e4, "max_disagreement": 0.0, "scaling": [row]})[
        "pruned_max_disagreement"
    ]
