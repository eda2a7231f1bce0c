import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import ftjam  # noqa: E402
from conftest import random_unit  # noqa: E402
from ftjam.plotting import (  # noqa: E402
    lambert_project,
    log_weight_field,
    plot_axis_hemisphere,
    plot_hemisphere_axes,
    plot_hemisphere_field,
    plot_hemisphere_frame,
)


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def by_gid(artists, gid):
    return [a for a in artists if a.get_gid() == gid]


def test_log_weight_field_is_the_sum_of_log_ratios():
    rng = np.random.default_rng(0)
    B, d = rng.normal(size=(4, 3)), rng.uniform(0.5, 1.0, size=4)
    s = np.array([random_unit(rng) for _ in range(7)])
    expected = [sum(np.log(ftjam.axis_ratio(B[g], d[g], x)) for g in range(4)) for x in s]
    assert np.allclose(log_weight_field(B, d, s), expected)


def test_axes_are_drawn_where_they_project():
    s = np.array([[0.0, 0.0, -1.0], [1.0, 1.0, 1.0]])
    ax = plot_hemisphere_axes(s, names=["a", "b"])
    (sc,) = by_gid(ax.collections, "axes")
    assert np.allclose(sc.get_offsets(), lambert_project(s))
    assert [t.get_text() for t in ax.texts] == ["a", "b"]


def test_frame_draws_the_rim_on_the_unit_circle():
    ax = plot_hemisphere_frame()
    (rim,) = by_gid(ax.lines, "rim")
    assert np.allclose(np.hypot(*rim.get_data()), 1.0)
    assert len(by_gid(ax.lines, "elevation")) == 2


def test_axis_hemisphere_marks_every_candidate_u1_and_s_opt():
    rng = np.random.default_rng(3)
    B = np.array([0.3, 0.8, 0.5]) + 0.3 * rng.normal(size=(6, 3))
    r = ftjam.combine(B, rng.uniform(0.3, 0.6, size=6))
    ax = plot_axis_hemisphere(r, others={"other": [1.0, 0.0, 0.0]}, labels=list("abcdef"))
    (S,) = by_gid(ax.collections, "S")
    assert np.allclose(np.sort(S.get_offsets(), axis=0), np.sort(lambert_project(r.S.T), axis=0))
    (s_opt,) = by_gid(ax.collections, "s_opt")
    assert np.allclose(s_opt.get_offsets(), lambert_project(r.s_opt))
    assert by_gid(ax.collections, "u1") and by_gid(ax.collections, "other_0")
    assert by_gid(ax.collections, "field")


def test_degenerate_example_draws_open_candidates_and_no_u1():
    r = ftjam.combine([[0.0, -0.428, 0.0], [0.409, 0.0, -0.098]], [0.331, 0.2443])
    ax = plot_axis_hemisphere(r, field="product")
    assert len(by_gid(ax.collections, "S")[0].get_offsets()) == 2
    assert not by_gid(ax.collections, "u1")


def test_field_is_the_product_of_the_ratios():
    B, d = np.array([[1.0, 0.0, 0.0], [0.0, 2.0, 0.0]]), np.array([1.0, 1.0])
    ax = plot_hemisphere_field(B, d, quantity="product", colorbar=False, resolution=41)
    (cs,) = by_gid(ax.collections, "field")
    # the largest level reached is near max over the hemisphere of |x| * 2|y| = 1
    assert max(cs.levels) == pytest.approx(1.0, abs=0.15)


@pytest.mark.parametrize(
    "call",
    [
        lambda: log_weight_field([[1.0, 0, 0]], [0.0], [1.0, 0, 0]),
        lambda: log_weight_field([[1.0, 0, 0]], [1.0, 2.0], [1.0, 0, 0]),
        lambda: plot_hemisphere_field([[1.0, 0, 0]], [1.0], quantity="max"),
        lambda: plot_hemisphere_field([[1.0, 0, 0]], [1.0], resolution=5),
        lambda: plot_hemisphere_axes([[1.0, 0, 0]], names=["a", "b"]),
        lambda: plot_axis_hemisphere("not a result"),
        lambda: plot_axis_hemisphere(ftjam.combine([[1.0, 0, 0]], [1.0]), field="max"),
        lambda: plot_axis_hemisphere(ftjam.combine([[1.0, 0, 0]], [1.0]), labels=["a", "b"]),
        lambda: plot_hemisphere_frame(ax=plt.figure().add_subplot(projection="3d")),
    ],
)
def test_bad_input_raises_value_error(call):
    with pytest.raises(ValueError):
        call()


def test_the_disk_grid_samples_the_square_and_unprojects_inside_the_disk():
    from ftjam.plotting.hemisphere import _disk_grid

    X, Y, inside, s = _disk_grid(21)
    assert X.shape == Y.shape == inside.shape == (21, 21) and s.shape == (21, 21, 3)
    assert X[0, 0] == Y[0, 0] == -1.0 and X[-1, -1] == Y[-1, -1] == 1.0
    assert np.array_equal(inside, X**2 + Y**2 <= 1.0)
    strictly = X**2 + Y**2 < 1.0 - 1e-9  # on the rim a line has its sense-rule representative
    back = lambert_project(s[strictly])
    np.testing.assert_allclose(back, np.column_stack([X[strictly], Y[strictly]]), atol=1e-12)
    assert np.all(s[~inside] == [0.0, 0.0, 1.0])  # outside: the pole, masked by the maps


def _marker_path(collection):
    return collection.get_paths()[0].vertices.round(6).tobytes()


def test_each_named_axis_has_one_marker_whatever_else_is_drawn():
    """One legend for every hemisphere map: the max-min axis has the same marker (and colour)
    alone, after a mirror axis or after the global maximum, and no other name takes it."""
    from ftjam.plotting.hemisphere import OTHER_MARKERS, other_markers

    r = ftjam.combine([[0.3, 0.8, 0.5], [0.9, -0.2, 0.1]], [0.5, 0.4])
    seen = {}
    for others in (
        {"max-min axis": [1.0, 0.0, 0.0]},
        {"mirror axis": [0.0, 1.0, 0.0], "max-min axis": [1.0, 0.0, 0.0]},
        {"global max of w": [0.0, 0.0, 1.0], "max-min axis": [1.0, 0.0, 0.0], "new": [1, 1, 0]},
    ):
        ax = plot_axis_hemisphere(r, others=others)
        for k, name in enumerate(others):
            (col,) = by_gid(ax.collections, f"other_{k}")
            look = (_marker_path(col), tuple(col.get_facecolor()[0].round(6)))
            assert seen.setdefault(name, look) == look, name
        plt.close("all")
    assert len(set(seen.values())) == len(seen)  # different names, different markers
    assert other_markers({"x": [1, 0, 0]})["x"][0] not in {m for m, _ in OTHER_MARKERS.values()}
    with pytest.raises(ValueError, match="OTHER_MARKERS"):
        other_markers({f"axis {k}": [1, 0, 0] for k in range(9)})


def test_many_candidates_are_drawn_small_and_thin_edged():
    """Hundreds of candidates (a study) must not bury the map under overlapping circles."""
    from ftjam.plotting.hemisphere import MANY_CANDIDATES

    rng = np.random.default_rng(7)
    for K in (MANY_CANDIDATES // 2, 5 * MANY_CANDIDATES):
        B = np.array([0.3, 0.8, 0.5]) + 0.3 * rng.normal(size=(K, 3))
        ax = plot_axis_hemisphere(ftjam.combine(B, rng.uniform(0.3, 0.6, size=K)), legend=False)
        (S,) = by_gid(ax.collections, "S")
        if K > MANY_CANDIDATES:
            assert S.get_sizes().max() < 25.0 and S.get_linewidths().max() <= 0.25
        else:
            assert S.get_sizes().max() > 100.0
        plt.close("all")
