import matplotlib
import numpy as np
import pytest

import ftjam
from ftjam.design import search_location
from ftjam.plotting import plot_location_search
from ftjam.regions import box_region_3d

matplotlib.use("Agg")
MODEL = ftjam.example_manipulator()
POSES = MODEL.sample_poses(3, seed=2)


@pytest.mark.parametrize(
    "link, region",
    [("base", None), ("link1", None), ("forearm", box_region_3d([-0.05, 0, 0], [0.05, 0, 0.25]))],
)
def test_the_figure_marks_the_optimum(link, region):
    r = search_location(MODEL, POSES, 0, link, region=region, candidates=False, samples=9)
    ax = plot_location_search(r, resolution=9)
    star = [ln for ln in ax.lines if ln.get_gid() == "optimum"]
    assert len(star) == 1
    x, y = star[0].get_data()
    if r.region.kind == "segment":
        assert np.isclose(y[0], r.score / r.cases.K)  # per case, as the captions quote it
    else:
        assert np.isfinite(x[0]) and np.isfinite(y[0])
    matplotlib.pyplot.close(ax.figure)


@pytest.mark.parametrize(
    "link, region",
    [("base", None), ("forearm", box_region_3d([-0.05, -0.05, 0], [0.05, 0.05, 0.25]))],
)
def test_the_map_and_its_colour_bar_show_the_score_per_case(link, region):
    """The chapters' captions say Phi / K: the colour bar and the map's values are per case."""
    r = search_location(MODEL, POSES, 0, link, region=region, candidates=False, samples=9)
    ax = plot_location_search(r, resolution=9)
    (mesh,) = ax.collections
    (bar,) = [a for a in ax.figure.axes if a is not ax]
    assert bar.get_ylabel() == "Phi / K: mean log f per case (best axis)"
    values = np.ma.filled(mesh.get_array(), np.nan).ravel()
    finite = values[np.isfinite(values)]
    # the map's largest value is the grid's best score per case, at most the optimum's
    assert finite.size and finite.max() <= r.score / r.cases.K + 1e-9
    matplotlib.pyplot.close(ax.figure)


def test_the_figure_refuses_other_input():
    with pytest.raises(ValueError, match="LocationSearch"):
        plot_location_search("base")
