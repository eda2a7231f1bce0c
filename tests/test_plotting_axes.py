"""The helpers every plot shares (ftjam.plotting._axes): axes, resolutions, coordinate planes."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from ftjam.plotting._axes import PLANES, axes2d, check_resolution, plane_segment  # noqa: E402


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.mark.parametrize("resolution", [4, np.int64(7), 200])
def test_check_resolution_returns_an_int(resolution):
    n = check_resolution(resolution)
    assert n == resolution and type(n) is int


@pytest.mark.parametrize(
    "resolution, minimum, match",
    [
        (True, 4, "resolution must be an integer, got True"),
        (4.0, 4, "resolution must be an integer"),
        ("10", 4, "resolution must be an integer"),
        (3, 4, "resolution must be at least 4, got 3"),
        (10, 11, "resolution must be at least 11, got 10"),
    ],
)
def test_check_resolution_refuses_what_is_not_an_integer_above_the_minimum(
    resolution, minimum, match
):
    with pytest.raises(ValueError, match=match):
        check_resolution(resolution, minimum=minimum)
    with pytest.raises(ValueError, match=match.replace("resolution", "bands")):
        check_resolution(resolution, name="bands", minimum=minimum)


@pytest.mark.parametrize("plane", sorted(PLANES))
def test_plane_segment_keeps_the_two_coordinates_of_its_plane(plane):
    ij = PLANES[plane]
    p, q = np.array([1.0, 2.0, 3.0]), np.array([-4.0, 5.0, -6.0])
    ax = axes2d(None)
    line = plane_segment(ax, p, q, ij, "arm", color="k", lw=2.0, ls="--", label="an arm")
    assert list(ax.lines) == [line] and line.get_gid() == "arm" and line.get_label() == "an arm"
    assert (line.get_linewidth(), line.get_linestyle()) == (2.0, "--")
    x, y = line.get_data()
    assert list(x) == [p[ij[0]], q[ij[0]]] and list(y) == [p[ij[1]], q[ij[1]]]
