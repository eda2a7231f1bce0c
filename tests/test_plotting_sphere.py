import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from sphere_plot_helpers import PAPER_B, PAPER_D, non_degenerate_result  # noqa: E402

import ftjam  # noqa: E402
from ftjam.plotting import (  # noqa: E402
    plot_axes_on_sphere,
    plot_axis_sets,
    plot_case_ratios,
    plot_ratio_map,
    plot_ratio_on_sphere,
    plot_twist_axis,
    plot_unit_sphere,
)


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


# ------------------------------------------------------------------ axes creation and reuse


@pytest.mark.parametrize(
    "call",
    [
        lambda ax: plot_unit_sphere(ax=ax),
        lambda ax: plot_axes_on_sphere(np.eye(3), ax=ax),
        lambda ax: plot_ratio_on_sphere(PAPER_B[0], PAPER_D[0], ax=ax, resolution=6),
        lambda ax: plot_axis_sets(non_degenerate_result(), ax=ax),
        lambda ax: plot_twist_axis(ftjam.revolute_column([0, 1, 0], [0.3, 0, 0.4]), ax=ax),
    ],
)
def test_3d_helpers_create_axes_or_reuse_the_given_one(call):
    ax = call(None)
    assert ax.name == "3d"
    assert len(plt.get_fignums()) == 1
    fig = plt.figure()
    given_ax = fig.add_subplot(projection="3d")
    assert call(given_ax) is given_ax
    assert len(plt.get_fignums()) == 2
    with pytest.raises(ValueError, match="3-D Axes"):
        call(plt.figure().add_subplot())


@pytest.mark.parametrize(
    "call",
    [
        lambda ax: plot_ratio_map(PAPER_B[1], PAPER_D[1], ax=ax, resolution=6),
        lambda ax: plot_case_ratios(non_degenerate_result(), ax=ax),
    ],
)
def test_2d_helpers_create_axes_or_reuse_the_given_one(call):
    ax = call(None)
    assert ax.name == "rectilinear"
    _, given_ax = plt.subplots()
    assert call(given_ax) is given_ax
    with pytest.raises(ValueError, match="2-D Axes"):
        call(plt.figure().add_subplot(projection="3d"))
