import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from sphere_plot_helpers import PAPER_B, PAPER_D, by_gid, line_end, offsets3d  # noqa: E402

import ftjam  # noqa: E402
from ftjam.plotting import (  # noqa: E402
    direction_angles,
    plot_ratio_map,
    plot_ratio_on_sphere,
    sphere_directions,
)


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


# ------------------------------------------------------------------ the ratio of eq. (12)


@pytest.mark.parametrize("case", [0, 1])
def test_ratio_on_sphere_has_its_maximum_marked_at_eq_11(case):
    B, d = PAPER_B[case], PAPER_D[case]
    n = 24
    ax = plot_ratio_on_sphere(B, d, resolution=n)
    (faces,) = by_gid(ax.collections, "ratio")
    f = np.asarray(faces.get_array())
    f_max = np.linalg.norm(B) / d
    assert f.shape == (2 * n * n,)
    # |B a| / d lies in [0, |B|/d]; the faces come within the grid spacing of both ends.
    assert f.min() >= 0.0 and f.max() <= f_max * (1 + 1e-12)
    assert f.max() >= f_max * np.cos(np.pi / n)
    assert f.min() <= f_max * np.sin(np.pi / n)
    assert faces.norm.vmin == 0.0 and faces.norm.vmax == pytest.approx(f_max)
    (marks,) = by_gid(ax.collections, "optimum")
    a_star = B / np.linalg.norm(B)
    np.testing.assert_allclose(offsets3d(marks), [a_star, -a_star], atol=1e-12)
    # The marked axis is the optimum of eq. (11): no direction does better.
    dirs = np.random.default_rng(case).normal(size=(500, 3))
    others = [ftjam.axis_ratio(B, d, a) for a in dirs]
    assert max(others) <= ftjam.axis_ratio(B, d, a_star) + 1e-12
    assert ftjam.axis_ratio(B, d, a_star) == pytest.approx(f_max)
    (axis_line,) = by_gid(ax.lines, "optimum_axis")
    np.testing.assert_allclose(np.cross(line_end(axis_line), a_star), 0.0, atol=1e-12)
    assert len(ax.figure.axes) == 2  # the 3-D axes and its colour bar


def test_ratio_on_sphere_options_leave_out_markers_and_colorbar():
    ax = plot_ratio_on_sphere(PAPER_B[0], PAPER_D[0], resolution=6, colorbar=False,
                              mark_optimum=False)  # fmt: skip
    assert by_gid(ax.collections, "optimum") == [] and by_gid(ax.lines, "optimum_axis") == []
    assert len(ax.figure.axes) == 1


def test_ratio_map_values_are_the_ratio_at_the_cell_centres():
    B, d, n = PAPER_B[1], PAPER_D[1], 10
    ax = plot_ratio_map(B, d, resolution=n)
    (mesh,) = by_gid(ax.collections, "ratio")
    f = np.asarray(mesh.get_array()).reshape(n, 2 * n)
    lon_c = -180.0 + (np.arange(2 * n) + 0.5) * 180.0 / n
    lat_c = -90.0 + (np.arange(n) + 0.5) * 180.0 / n
    for r, lat in enumerate(lat_c):
        for c, lon in enumerate(lon_c):
            expected = ftjam.axis_ratio(B, d, sphere_directions(lon, lat))
            assert f[r, c] == pytest.approx(expected, abs=1e-12)
    (marks,) = by_gid(ax.collections, "optimum")
    lon, lat = direction_angles(np.vstack([B, -B]))
    np.testing.assert_allclose(marks.get_offsets(), np.column_stack([lon, lat]))


@pytest.mark.parametrize(
    ("B", "d", "resolution", "match"),
    [
        ([0.0, 0.0, 0.0], 1.0, 8, "B is zero"),
        ([1.0, 0.0], 1.0, 8, "shape"),
        ([1.0, 0.0, np.inf], 1.0, 8, "finite"),
        ([1.0, 0.0, 0.0], 0.0, 8, "d must be positive"),
        ([1.0, 0.0, 0.0], np.nan, 8, "d must be positive"),
        ([1.0, 0.0, 0.0], "x", 8, "d must be a positive number"),
        ([1.0, 0.0, 0.0], 1.0, 2, "resolution"),
    ],
)
@pytest.mark.parametrize("plot", [plot_ratio_on_sphere, plot_ratio_map])
def test_ratio_plots_reject_bad_input(plot, B, d, resolution, match):
    with pytest.raises(ValueError, match=match):
        plot(B, d, resolution=resolution)


def test_ratio_map_repeats_a_star_on_the_seam():
    B = np.array([-1.0, 0.0, 0.2])  # -B/|B| has longitude 0, +B/|B| sits on the 180-degree seam
    ax = plot_ratio_map(B, 1.0, resolution=6)
    (wrap,) = by_gid(ax.collections, "optimum_wrap")
    lon, lat = direction_angles(B)
    np.testing.assert_allclose(wrap.get_offsets(), [[-lon, lat]])
    ax = plot_ratio_map(PAPER_B[0], PAPER_D[0], resolution=6)  # +-y: longitudes -90 and 90
    assert by_gid(ax.collections, "optimum_wrap") == []


def test_both_maps_check_their_input_alike():
    from ftjam.plotting.sphere._maps import _check_map

    B, d, normB, n = _check_map([0.0, -3.0, 4.0], 2.0, np.int64(6))
    assert B.tolist() == [0.0, -3.0, 4.0] and d == 2.0 and normB == 5.0
    assert n == 6 and type(n) is int
    for draw in (plot_ratio_map, plot_ratio_on_sphere):
        with pytest.raises(ValueError, match="resolution must be at least 4"):
            draw(PAPER_B[0], PAPER_D[0], resolution=3)
        with pytest.raises(ValueError):
            draw([0.0, 0.0, 0.0], 1.0)
