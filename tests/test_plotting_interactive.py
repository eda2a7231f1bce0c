"""The hemisphere map of the interactive notebook (ftjam.plotting.interactive)."""

from __future__ import annotations

import matplotlib
import numpy as np
import pytest

from ftjam.interactive import interactive_state
from ftjam.model import example_manipulator
from ftjam.plotting import (
    hemisphere_direction,
    hemisphere_point,
    plot_hemisphere_ratio,
    plot_interactive_state,
)

matplotlib.use("Agg")
MODEL = example_manipulator()


def _gids(ax):
    return {a.get_gid() for a in ax.get_children()}


def test_hemisphere_map_round_trip_and_equal_area():
    rng = np.random.default_rng(11)
    a = rng.normal(size=(20000, 3))
    a /= np.linalg.norm(a, axis=1, keepdims=True)
    xy = hemisphere_point(a)
    assert np.all(np.sum(xy**2, axis=1) <= 1.0 + 1e-12)
    back = hemisphere_direction(xy)
    upper = np.where(a[:, 2:3] < 0, -a, a)  # no random direction lies on the horizon
    assert np.allclose(back, upper)
    # Equal area: uniform directions give uniform points of the disk.
    assert np.mean(np.sum(xy**2, axis=1) <= 0.25) == pytest.approx(0.25, abs=0.01)
    with pytest.raises(ValueError, match="zero direction"):
        hemisphere_point([0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="unit disk"):
        hemisphere_direction([1.0, 1.0])


def test_hemisphere_ratio_map_peaks_at_the_optimum():
    s = interactive_state(theta_x=10.0, p_y=0.03, model=MODEL)
    ax = plot_hemisphere_ratio(s.B, s.d, resolution=201)
    image = next(c for c in ax.get_children() if c.get_gid() == "ratio")
    values = np.ma.masked_invalid(image.get_array())
    assert values.max() <= s.f + 1e-12 and values.max() == pytest.approx(s.f, rel=0.01)
    assert values.min() == pytest.approx(0.0, abs=0.02 * s.f)  # the zero circle is on the map
    with pytest.raises(ValueError, match="d must be positive"):
        plot_hemisphere_ratio(s.B, 0.0)
    with pytest.raises(ValueError, match="resolution"):
        plot_hemisphere_ratio(s.B, s.d, resolution=3)


def test_plot_interactive_state_marks_the_axes():
    s = interactive_state(model=MODEL)
    ax = plot_interactive_state(s)
    assert {"ratio", "horizon", "a_r", "S", "s_opt"} <= _gids(ax)
    star = next(c for c in ax.get_children() if c.get_gid() == "a_r")
    assert np.allclose(star.get_offsets()[0], hemisphere_point(s.a_r))
    useless = interactive_state(location="link1_end", model=MODEL)
    ax = plot_interactive_state(useless)
    assert "a_r" not in _gids(ax) and "ratio" in _gids(ax)
    with pytest.raises(ValueError, match="InteractiveState"):
        plot_interactive_state(None)


def test_the_marks_of_the_interactive_state_have_their_styles():
    from matplotlib.colors import to_rgba

    s = interactive_state(theta_x=10.0, p_y=0.03, model=MODEL)
    ax = plot_interactive_state(s)
    marks = {c.get_gid(): c for c in ax.collections if c.get_gid() in ("a_r", "S", "s_opt")}
    assert [c.get_gid() for c in ax.collections if c.get_gid() in marks] == ["a_r", "S", "s_opt"]
    assert len(marks["S"].get_offsets()) == s.result.S.shape[1]
    assert np.allclose(marks["S"].get_offsets(), hemisphere_point(s.result.S.T))
    assert np.allclose(marks["s_opt"].get_offsets()[0], hemisphere_point(s.result.s_opt))
    assert marks["S"].get_facecolor().size == 0  # facecolor "none": open circles
    assert tuple(marks["S"].get_edgecolor()[0]) == to_rgba("white")
    assert marks["S"].get_linewidths()[0] == 1.5
    assert [marks[g].get_zorder() for g in ("a_r", "S", "s_opt")] == [4, 3, 5]
    assert [marks[g].get_label() for g in ("a_r", "S", "s_opt")] == [
        "a_r (eq. 11), ring",
        "S: joints 0, 2, the paper's 1, 3 (eq. 13)",
        "s_opt (eq. 18), star",
    ]


def _same_marker(a, b):
    """Whether two scatter collections draw the same marker shape."""
    u, v = a.get_paths()[0].vertices, b.get_paths()[0].vertices
    return u.shape == v.shape and np.allclose(u, v)


def test_the_interactive_marks_mean_what_the_static_figures_legend_says():
    """The book's hemisphere figures draw s_opt as a red star and the single-case optima as
    circles: the interactive view draws s_opt with the same star and colour, and a_r (one of
    the single-case optima) as a circle, never with a marker that means another axis there."""
    from matplotlib.colors import to_rgba

    from ftjam.plotting import plot_axis_hemisphere
    from ftjam.plotting.hemisphere import OTHER_MARKERS, SPARE_MARKERS

    s = interactive_state(theta_x=10.0, p_y=0.03, model=MODEL)
    live = {c.get_gid(): c for c in plot_interactive_state(s).collections}
    static = {c.get_gid(): c for c in plot_axis_hemisphere(s.result).collections}
    assert _same_marker(live["s_opt"], static["s_opt"])
    assert tuple(live["s_opt"].get_facecolor()[0]) == tuple(static["s_opt"].get_facecolor()[0])
    assert tuple(live["s_opt"].get_facecolor()[0]) == to_rgba("red")
    assert _same_marker(live["a_r"], static["S"])
    assert _same_marker(live["S"], static["S"])
    others = [m for m, _ in OTHER_MARKERS.values()] + [m for m, _ in SPARE_MARKERS]
    others.append("^")  # u1
    fig = matplotlib.pyplot.figure()
    for marker in others:
        drawn = fig.gca().scatter([0], [0], marker=marker)
        for gid in ("a_r", "S", "s_opt"):
            assert not _same_marker(live[gid], drawn), (gid, marker)
    matplotlib.pyplot.close("all")


def test_the_titles_and_the_printed_state_count_joints_from_0():
    """The command line's numbering (joint 0 is the paper's joint 1), the paper's in brackets."""
    from ftjam.interactive import format_state

    s = interactive_state(joint=2, model=MODEL)
    title = plot_interactive_state(s).get_title()
    assert title.startswith("joint 2 (the paper's joint 3) jams")
    text = format_state(s)
    assert "jam   : joint 2 of branch 0 (the paper's joint 3 of branch 1)" in text
    assert "joints 0, 2: the paper's 1, 3" in text
    matplotlib.pyplot.close("all")
