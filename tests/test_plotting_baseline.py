import json
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")

from ftjam.plotting import plot_baseline_times  # noqa: E402
from ftjam.verify import read_baseline  # noqa: E402

STORED = Path(__file__).parents[1] / "notebooks" / "data" / "lagrange_baseline.json"


def test_plots_the_stored_run():
    doc = read_baseline(STORED)
    ax = plot_baseline_times(doc["rows"], timeout=doc["timeout_seconds"])
    gids = [ln.get_gid() for ln in ax.lines]
    assert gids[0] == "lagrange" and "algebraic" in gids and "timeout" in gids
    algebraic = ax.lines[gids.index("algebraic")]
    assert list(algebraic.get_xdata()) == [r["poses"] for r in doc["rows"]]
    assert ax.get_yscale() == "log"


def test_reuses_a_given_axes_and_rejects_bad_input(tmp_path):
    import matplotlib.pyplot as plt

    _, ax = plt.subplots()
    rows = [{"poses": 1, "status": "ok", "lagrange_seconds": 1.0, "algebraic_seconds": 1e-4}]
    assert plot_baseline_times(rows, ax=ax) is ax
    with pytest.raises(ValueError, match="at least one"):
        plot_baseline_times([])
    fig = plt.figure()
    with pytest.raises(ValueError, match="2-D Axes"):
        plot_baseline_times(rows, ax=fig.add_subplot(projection="3d"))
    bad = tmp_path / "x.json"
    bad.write_text(json.dumps({"rows": []}))
    with pytest.raises(ValueError, match="baseline run"):
        read_baseline(bad)
