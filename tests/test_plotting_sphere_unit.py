import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from sphere_plot_helpers import by_gid, line_end, offsets3d  # noqa: E402

from ftjam.plotting import plot_axes_on_sphere, plot_unit_sphere  # noqa: E402


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


# ------------------------------------------------------------------ unit sphere and axes on it


def test_unit_sphere_is_a_wireframe_on_unit_radius():
    ax = plot_unit_sphere(resolution=8)
    (wire,) = by_gid(ax.collections, "unit_sphere")
    pts = np.vstack([seg for seg in wire._segments3d])
    np.testing.assert_allclose(np.linalg.norm(pts, axis=1), 1.0, atol=1e-12)
    assert ax.get_xlim() == ax.get_ylim() == ax.get_zlim()


@pytest.mark.parametrize("resolution", [3, 0, 4.5, True, "10"])
def test_unit_sphere_rejects_bad_resolution(resolution):
    with pytest.raises(ValueError, match="resolution"):
        plot_unit_sphere(resolution=resolution)


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("both_senses", [False, True])
def test_axes_on_sphere_draw_one_unit_arrow_per_axis(seed, both_senses):
    rng = np.random.default_rng(seed)
    K = int(rng.integers(1, 7))
    S = rng.normal(size=(3, K)) * rng.uniform(0.5, 3.0, size=K)  # not yet unit: normalized
    ax = plot_axes_on_sphere(S, both_senses=both_senses, labels=[str(k) for k in range(K)])
    arrows = by_gid(ax.lines, "axes")
    assert len(arrows) == K
    assert len(by_gid(ax.lines, "axes_opposite")) == (K if both_senses else 0)
    assert len(ax.texts) == K
    unit = S / np.linalg.norm(S, axis=0)
    np.testing.assert_allclose(np.array([line_end(a) for a in arrows]).T, unit, atol=1e-12)
    np.testing.assert_allclose(offsets3d(by_gid(ax.collections, "axes_tips")[0]).T, unit)
    if both_senses:
        back = np.array([line_end(a) for a in by_gid(ax.lines, "axes_opposite")]).T
        np.testing.assert_allclose(back, -unit, atol=1e-12)
    assert len(by_gid(ax.collections, "unit_sphere")) == 1


def test_axes_on_sphere_scale_arrows_by_weight_and_draw_the_sphere_once():
    S = np.eye(3)
    ax = plot_axes_on_sphere(S, weights=[4.0, 1.0, 0.0])
    ax = plot_axes_on_sphere(-S, ax=ax, gid="again")
    ends = np.array([line_end(a) for a in by_gid(ax.lines, "axes")]).T
    np.testing.assert_allclose(ends, S * [1.0, 0.25, 0.0])
    assert len(by_gid(ax.collections, "unit_sphere")) == 1


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"S": np.zeros((3, 2))}, "zero axis"),
        ({"S": np.ones((2, 3))}, "shape"),
        ({"S": [[1.0], [np.nan], [0.0]]}, "finite"),
        ({"S": np.eye(3), "labels": ["a", "b"]}, "one label per axis"),
        ({"S": np.eye(3), "weights": [1.0, -1.0, 1.0]}, "non-negative"),
        ({"S": np.eye(3), "weights": [0.0, 0.0, 0.0]}, "positive"),
        ({"S": np.eye(3), "weights": [1.0, 1.0]}, "weights must have shape"),
        ({"S": np.eye(3), "colors": ["red"]}, "one colour per axis"),
    ],
)
def test_axes_on_sphere_reject_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        plot_axes_on_sphere(**kwargs)


# ------------------------------------------------------------------ the longitude-latitude grid


def test_the_grid_has_2n_sectors_and_n_bands_of_unit_directions():
    from ftjam.plotting import sphere_directions
    from ftjam.plotting.sphere._unit import _lon_lat_edges, _sphere_grid

    lon, lat = _lon_lat_edges(3)
    assert lon.tolist() == [-180.0, -120.0, -60.0, 0.0, 60.0, 120.0, 180.0]
    assert lat.tolist() == [-90.0, -30.0, 30.0, 90.0]
    X = _sphere_grid(3)
    assert X.shape == (4, 7, 3)
    assert np.array_equal(X, sphere_directions(*np.meshgrid(lon, lat)))
    np.testing.assert_allclose(np.linalg.norm(X, axis=-1), 1.0, atol=1e-12)
