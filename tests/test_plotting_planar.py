"""The planar pictures (ftjam.plotting.planar): the ratio map and the robot."""

from __future__ import annotations

import matplotlib
import numpy as np
import pytest
from test_planar_location import _random_cases
from test_planar_robot import POSES

import ftjam
from ftjam.plotting import plot_planar_ratio_map, plot_planar_robot

matplotlib.use("Agg")


def test_plot_planar_ratio_map_returns_axes_and_rejects_bad_input():
    import matplotlib.pyplot as plt
    from matplotlib.axes import Axes

    W, b, d = _random_cases(3, 3)
    ax = plot_planar_ratio_map(W, b, d, (-1, 1, -1, 1), resolution=50, mark=(0.2, 0.1))
    assert isinstance(ax, Axes)
    assert ax.images[0].get_array().shape == (50, 50)
    assert {ln.get_gid() for ln in ax.lines} >= {"mark", "force line 0"}
    _, given_ax = plt.subplots()
    assert plot_planar_ratio_map(W[:1], b[:1], d[:1], (-1, 1, -1, 1), ax=given_ax) is given_ax
    with pytest.raises(ValueError, match="x_min < x_max"):
        plot_planar_ratio_map(W, b, d, (1, -1, -1, 1))
    with pytest.raises(ValueError, match="resolution must be at least 2"):
        plot_planar_ratio_map(W, b, d, (-1, 1, -1, 1), resolution=1)
    with pytest.raises(ValueError, match="ax must be a 2-D Axes"):
        plot_planar_ratio_map(W, b, d, (-1, 1, -1, 1), ax=plt.figure().add_subplot(projection="3d"))
    with pytest.raises(ValueError, match=r"W must have shape \(n, 2\)"):
        plot_planar_ratio_map(np.ones((3, 3)), b, d, (-1, 1, -1, 1))
    plt.close("all")


def test_plot_planar_robot_returns_axes_and_rejects_bad_input():
    import matplotlib.pyplot as plt
    from matplotlib.axes import Axes

    ax = plot_planar_robot(ftjam.Planar3RRR(), POSES[0], backup=(0.2, -0.2))
    assert isinstance(ax, Axes)
    assert "backup" in {ln.get_gid() for ln in ax.lines}
    with pytest.raises(ValueError, match="robot must be a Planar3RRR"):
        plot_planar_robot(ftjam.example_manipulator(), POSES[0])
    with pytest.raises(ValueError, match="unreachable"):
        plot_planar_robot(ftjam.Planar3RRR(), (3.0, 3.0, 0.0))
    plt.close("all")
