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


def test_the_alt_text_is_written_from_the_rows_it_describes():
    """baseline_alt_text names the poses that finished and their times, the poses that timed
    out, and the algebraic times, from the rows: changing a row changes the text."""
    import re

    from ftjam.plotting import baseline_alt_text

    doc = read_baseline(STORED)
    rows, timeout = doc["rows"], doc["timeout_seconds"]
    alt = baseline_alt_text(rows, timeout=timeout)
    ok = [r for r in rows if r["status"] == "ok"]
    late = [r for r in rows if r["status"] != "ok"]
    assert f"from {min(r['poses'] for r in rows)} to {max(r['poses'] for r in rows)}" in alt
    if len(ok) == 1:
        assert f"finishes at c_t = {ok[0]['poses']}, in {ok[0]['lagrange_seconds']:.3g} s" in alt
    if late:
        assert f"c_t = {late[0]['poses']}" in alt and f"time limit of {timeout:g} s" in alt
    lo, hi = (float(x) for x in re.search(r"takes ([\d.]+) to ([\d.]+) ms", alt).groups())
    times = [1e3 * r["algebraic_seconds"] for r in rows]
    assert lo == pytest.approx(min(times), rel=5e-3) and hi == pytest.approx(max(times), rel=5e-3)
    # a run in which the second size finishes too is described so
    changed = [dict(r) for r in rows]
    changed[1].update(status="ok", lagrange_seconds=42.0)
    other = baseline_alt_text(changed, timeout=timeout)
    assert other != alt and "c_t = 1 and 2" in other and "42 s" in other


def test_the_alt_text_names_the_marks_the_plot_draws():
    """Dots for finished solves, crosses for timeouts, squares for the algebraic method."""
    from ftjam.plotting import baseline_alt_text

    doc = read_baseline(STORED)
    ax = plot_baseline_times(doc["rows"], timeout=doc["timeout_seconds"])
    markers = {ln.get_gid(): ln.get_marker() for ln in ax.lines}
    alt = baseline_alt_text(doc["rows"], timeout=doc["timeout_seconds"])
    assert markers["lagrange"] == "o" and "red dots" in alt
    assert markers["lagrange timeout"] == "x" and "red crosses" in alt
    assert markers["algebraic"] == "s" and "blue squares" in alt
    assert "dashed limit line" in alt and ax.lines[-1].get_linestyle() == "--"


def test_the_alt_text_rejects_no_rows():
    from ftjam.plotting import baseline_alt_text

    with pytest.raises(ValueError, match="rows"):
        baseline_alt_text([])
