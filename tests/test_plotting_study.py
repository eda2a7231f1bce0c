import matplotlib

matplotlib.use("Agg")

import re  # noqa: E402

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import ftjam  # noqa: E402
from ftjam.model import LOCATION_A  # noqa: E402
from ftjam.plotting import binned_ratio_map, plot_binned_ratio_map  # noqa: E402
from ftjam.study import POSE_COLUMNS, run_study, sample_poses  # noqa: E402

POSES = sample_poses(60, seed=1)
RESULT = run_study(POSES, branches=[0], locations=[LOCATION_A]).results[0, "A"]


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def test_binned_map_pools_the_poses_of_each_cell():
    values, counts, xe, ye = binned_ratio_map(RESULT, POSES, "p_x", "p_z", joint=0, bins=4)
    assert counts.sum() == len(POSES)
    ratios = RESULT.pose_ratios[:, 0]
    px, pz = POSES[:, POSE_COLUMNS.index("p_x")], POSES[:, POSE_COLUMNS.index("p_z")]
    # recompute one occupied cell by hand
    iy, ix = np.argwhere(counts > 0)[0]
    inside = (px >= xe[ix]) & (px <= xe[ix + 1]) & (pz >= ye[iy]) & (pz <= ye[iy + 1])
    assert values[iy, ix] == pytest.approx(ratios[inside].mean())
    lows, _, _, _ = binned_ratio_map(RESULT, POSES, "p_x", "p_z", joint=0, bins=4, statistic="min")
    filled = counts > 0
    assert np.all(lows[filled] <= values[filled] + 1e-12)
    assert np.all(np.isnan(values[~filled]))


def test_plot_uses_the_shared_colour_scale_and_draws_the_cell_values():
    ax = plot_binned_ratio_map(RESULT, POSES, bins=5, vmin=0.0, vmax=2.0)
    assert isinstance(ax, matplotlib.axes.Axes)
    (mesh,) = [c for c in ax.collections if c.get_gid() == "binned_map"]
    assert mesh.get_clim() == (0.0, 2.0)
    values, _, _, _ = binned_ratio_map(RESULT, POSES, bins=5)
    drawn = np.ma.filled(mesh.get_array(), np.nan).reshape(values.shape)
    assert np.allclose(drawn, values, equal_nan=True)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"x": "p_w"},
        {"x": "p_x", "y": "p_x"},
        {"bins": 1},
        {"bins": 2.5},
        {"statistic": "median"},
        {"joint": 1},
        {"vmin": 3.0, "vmax": 1.0},
    ],
)
def test_bad_input_raises_value_error(kwargs):
    with pytest.raises(ValueError):
        plot_binned_ratio_map(RESULT, POSES, **kwargs)


def test_wrong_result_or_poses_raise_value_error():
    with pytest.raises(ValueError):
        binned_ratio_map("no", POSES)
    with pytest.raises(ValueError):
        binned_ratio_map(RESULT, POSES[:5])


def test_the_workspace_map_checks_its_input_in_the_binned_maps_order():
    from ftjam.plotting import plot_workspace_ratio_map
    from ftjam.plotting.study import _pose_values

    with pytest.raises(ValueError, match="LocationResult"):
        plot_workspace_ratio_map("no", POSES, x="p_w", joint=99)
    with pytest.raises(ValueError, match="poses must have shape"):
        plot_workspace_ratio_map(RESULT, POSES[:5], x="p_w", joint=99)
    with pytest.raises(ValueError, match="x must be one of"):
        plot_workspace_ratio_map(RESULT, POSES, x="p_w", joint=99)
    with pytest.raises(ValueError, match="y must be one of"):
        _pose_values(RESULT, POSES, 99, coordinates=("p_x", "q"))
    with pytest.raises(ValueError, match="joint must be an active joint"):
        plot_workspace_ratio_map(RESULT, POSES, joint=99)
    values, label = _pose_values(RESULT, POSES, None, coordinates=("p_x", "p_y"))
    assert np.array_equal(values, RESULT.pose_ratios.min(axis=1))
    assert label == "worst-case ratio at s_opt"
    ax = plot_workspace_ratio_map(RESULT, POSES, x="theta_x", y="p_z")
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("theta_x [deg]", "p_z [m]")
    (bar,) = [a for a in ax.figure.axes if a is not ax]
    assert bar.get_ylabel() == "worst-case ratio at s_opt (over the active joints)"


def test_a_method_line_has_the_methods_style_and_the_axes_are_finished_alike():
    from ftjam.plotting.study import METHOD_STYLES, _against_poses, _method_line

    ax = plt.figure().add_subplot()
    assert _method_line(ax, "paper", [(1, 2.0), (10, 3.0)]) == METHOD_STYLES["paper"][0]
    assert _method_line(ax, "someone's", [(1, 1.0)]) == "k"
    assert [ln.get_gid() for ln in ax.lines] == ["paper", "someone's"]
    assert [ln.get_marker() for ln in ax.lines] == [METHOD_STYLES["paper"][1], "."]
    assert _against_poses(ax, "a measure") is ax
    assert (ax.get_xscale(), ax.get_xlabel(), ax.get_ylabel()) == (
        "log",
        "task poses c_t",
        "a measure",
    )
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["paper", "someone's"]


def test_titles_and_labels_number_branches_and_joints_from_0():
    """The command line's numbering: `--branches 0` is the figure's "branch 0"."""
    from ftjam.plotting import plot_location_ranking, plot_workspace_ratio_map
    from ftjam.plotting.study import branch_label

    assert branch_label(0) == "branch 0"
    assert branch_label(0, "paper-3rrrs") == "branch 0 (the paper's branch 1)"
    assert branch_label(np.int64(4), "gough-stewart") == "branch 4"
    ax = plot_workspace_ratio_map(RESULT, POSES, joint=0)
    assert ax.get_title() == "branch 0, location A"
    (bar,) = [a for a in ax.figure.axes if a is not ax]
    assert bar.get_ylabel() == "ratio at s_opt, joint 0 jammed"  # --jam 0 0
    ax = plot_binned_ratio_map(RESULT, POSES, bins=3)
    assert ax.get_title().startswith("branch 0, location A: 3 x 3 cells")
    study = run_study(POSES[:3], branches=[2], locations=[LOCATION_A])
    title = plot_location_ranking(study, 2).get_title()
    assert title == (
        "paper-3rrrs, branch 2 (the paper's branch 3):\n"
        "backup locations ranked by the cases restored within the band, then the score"
    )


def test_maps_of_the_papers_example_add_the_papers_numbers():
    """Given the model's name, the maps' titles and colour bars say the paper's branch and joint
    beside the 0-based ones (the notation page's rule for the example); for another model, or
    without a name, only the 0-based numbers."""
    from ftjam.plotting import plot_workspace_ratio_map
    from ftjam.plotting.study import joint_label

    assert joint_label(2, "paper-3rrrs") == "joint 2 (the paper's joint 3)"
    assert joint_label(np.int64(1), "gough-stewart") == "joint 1"
    name = "paper-3rrrs"
    ax = plot_binned_ratio_map(RESULT, POSES, bins=3, joint=2, model_name=name)
    assert ax.get_title().startswith("branch 0 (the paper's branch 1), location A: 3 x 3")
    (bar,) = [a for a in ax.figure.axes if a is not ax]
    assert bar.get_ylabel() == "mean ratio at s_opt, joint 2 (the paper's joint 3) jammed"
    ax = plot_workspace_ratio_map(RESULT, POSES, joint=0, model_name=name)
    assert ax.get_title() == "branch 0 (the paper's branch 1), location A"
    ax = plot_workspace_ratio_map(RESULT, POSES, joint=0, model_name="gough-stewart")
    assert ax.get_title() == "branch 0, location A"


def test_location_ranking_prints_the_tables_ranks_and_colours_only_finite_scores():
    """The Gough-Stewart's leg 0: one location restores its cases, three tie at -inf.

    The drawing's ranks are the table's (``2=`` for the tie, not 2, 3, 4), the tied locations
    are hollow grey markers outside the colour scale, and no colour bar spans one value.
    """
    from ftjam.plotting import plot_location_ranking
    from ftjam.study import location_table

    gough = ftjam.builtin_manipulator("gough-stewart")
    study = run_study(sample_poses(4, seed=0, model=gough), gough, branches=[0])
    ranks = study.rank_labels(0)
    assert list(ranks) == list(study.ranking(0))
    table = location_table(study, 0)
    for name, rank in ranks.items():
        assert re.search(rf"^{re.escape(rank)}\s+{name}\s", table, re.M), (name, rank)
    assert sorted(ranks.values()) == ["1", "2=", "2=", "2="]
    ax = plot_location_ranking(study, 0, model=gough, pose=gough.home_pose)
    printed = sorted(t.get_text() for t in ax.texts if t.get_text() in set(ranks.values()))
    assert printed == sorted(ranks.values())
    assert len(ax.figure.axes) == 1  # one finite score: no colour bar
    (lost,) = [c for c in ax.collections if c.get_gid() == "locations_lost"]
    assert len(lost.get_offsets()) == 3
    (shown,) = [c for c in ax.collections if c.get_gid() == "locations"]
    assert np.isfinite(shown.get_array()).all() and len(shown.get_array()) == 1


def test_location_ranking_colours_by_the_rankings_score():
    """On the example every location restores some case: all are coloured, by the table's
    unit-free score per case, and the colour bar spans the scores."""
    from ftjam.plotting import plot_location_ranking

    study = run_study(POSES[:4], branches=[0])
    ax = plot_location_ranking(study, 0)
    (shown,) = [c for c in ax.collections if c.get_gid() == "locations"]
    expected = [
        study.results[0, n].unit_free_log_w_restored / study.results[0, n].cases.K
        for n in study.ranking(0)
    ]
    np.testing.assert_allclose(shown.get_array(), expected)
    (bar,) = [a for a in ax.figure.axes if a is not ax]
    assert bar.get_ylabel() == "unit-free score / K (the ranking's)"
