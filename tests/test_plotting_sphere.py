import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from hypothesis import given  # noqa: E402

import ftjam  # noqa: E402
from conftest import arrays, unit_vectors  # noqa: E402
from ftjam.plotting import (  # noqa: E402
    direction_angles,
    plot_axes_on_sphere,
    plot_axis_sets,
    plot_branch_axes,
    plot_case_ratios,
    plot_ratio_map,
    plot_ratio_on_sphere,
    plot_twist_axis,
    plot_unit_sphere,
    sphere_directions,
    twist_axis,
)

#: The two failure cases of the paper's example (Section 4): (B, d) with B/|B| the printed axes.
PAPER_B = np.array([[0.0, -0.428, 0.0], [0.409, 0.0, -0.098]])
PAPER_D = np.array([0.331, 0.2443])


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def by_gid(artists, gid):
    return [a for a in artists if a.get_gid() == gid]


def offsets3d(collection):
    """The 3-D positions of a 3-D scatter, shape (n, 3)."""
    return np.column_stack([np.asarray(c, float) for c in collection._offsets3d])


def line_end(line):
    return np.array(line.get_data_3d())[:, -1]


def non_degenerate_result(seed=7, K=6):
    rng = np.random.default_rng(seed)
    B = np.array([1.0, 0.3, 0.2]) + 0.4 * rng.normal(size=(K, 3))
    B[::2] *= -1  # mixed senses, so that the realignment has work to do
    return ftjam.combine(B, rng.uniform(0.5, 1.5, size=K))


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


# ------------------------------------------------------------------ directions


@given(unit_vectors())
def test_direction_angles_and_sphere_directions_are_inverse(a):
    lon, lat = direction_angles(a)
    assert -180.0 <= lon <= 180.0 and -90.0 <= lat <= 90.0
    np.testing.assert_allclose(sphere_directions(lon, lat), a, atol=1e-12)


def test_direction_angles_rejects_zero_direction():
    with pytest.raises(ValueError, match="nonzero"):
        direction_angles([0.0, 0.0, 0.0])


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


# ------------------------------------------------------------------ axis sets, eqs. (13)-(18)


def test_axis_sets_draw_every_set_of_a_non_degenerate_result():
    r = non_degenerate_result()
    assert not r.degenerate
    ax = plot_axis_sets(r, labels=[f"k={k + 1}" for k in range(r.K)])
    K = r.K
    S_lines, al_lines = by_gid(ax.lines, "S"), by_gid(ax.lines, "S_aligned")
    assert len(S_lines) == len(al_lines) == K and len(ax.texts) == K
    np.testing.assert_allclose(np.array([line_end(ln) for ln in S_lines]).T, r.S, atol=1e-12)
    aligned = np.array([line_end(ln) for ln in al_lines]).T
    np.testing.assert_allclose(aligned, r.S_aligned, atol=1e-12)
    assert np.all(r.u1 @ aligned >= 0)  # the realigned senses face u1
    assert np.any(r.u1 @ r.S < 0)  # ... and some of them were flipped
    np.testing.assert_allclose(offsets3d(by_gid(ax.collections, "S_w")[0]).T, r.S_w)
    (u1,) = by_gid(ax.lines, "u1")
    np.testing.assert_allclose(np.cross(line_end(u1), r.u1), 0.0, atol=1e-12)
    assert line_end(u1) @ r.u1 > 0
    (s_opt,) = by_gid(ax.lines, "s_opt")
    end = line_end(s_opt)
    np.testing.assert_allclose(end / np.linalg.norm(end), r.s_opt, atol=1e-12)
    assert ax.get_legend() is not None and ax.get_legend().get_title().get_text() == ""


def test_axis_sets_of_the_degenerate_paper_example_omit_u1_and_S_w():
    r = ftjam.combine(PAPER_B, PAPER_D)
    assert r.degenerate and not r.u1.any()
    ax = plot_axis_sets(r)
    assert by_gid(ax.lines, "u1") == [] and by_gid(ax.collections, "S_w") == []
    assert len(by_gid(ax.lines, "S_aligned")) == 2
    assert ax.get_legend().get_title().get_text() == "degenerate"


@pytest.mark.parametrize("plot", [plot_axis_sets, plot_case_ratios])
def test_result_plots_reject_what_is_not_a_combine_result(plot):
    with pytest.raises(ValueError, match="CombineResult"):
        plot((PAPER_B, PAPER_D))
    with pytest.raises(ValueError, match="one label per"):
        plot(non_degenerate_result(), labels=["only one"])


def test_case_ratios_bars_are_f_and_f_opt():
    r = non_degenerate_result()
    ax = plot_case_ratios(r)
    assert len(ax.patches) == 2 * r.K
    heights_f = [p.get_height() for p in ax.patches if p.get_gid() == "f"]
    heights_opt = [p.get_height() for p in ax.patches if p.get_gid() == "f_opt"]
    np.testing.assert_allclose(heights_f, r.f)
    np.testing.assert_allclose(heights_opt, r.f_opt)
    assert np.all(r.f_opt <= r.f + 1e-12)  # eq. (11) is each case's optimum


# ------------------------------------------------------------------ twist columns as lines


@given(unit_vectors(), arrays(3, -2.0, 2.0), arrays(3, -2.0, 2.0))
def test_twist_axis_recovers_the_joint_axis_line(a, A, P):
    direction, A0 = twist_axis(ftjam.revolute_column(3.0 * a, P - A), P)
    np.testing.assert_allclose(direction, a, atol=1e-12)
    np.testing.assert_allclose(np.cross(A0 - A, a), 0.0, atol=1e-9)  # A0 is on the axis
    assert abs((A0 - P) @ a) <= 1e-9  # ... and it is the point nearest to P


@pytest.mark.parametrize(
    ("column", "match"),
    [
        (ftjam.prismatic_column([0, 0, 1]), "zero angular part"),
        ([0, 0, 1, 0, 0, 0.5], "not a revolute twist"),
        ([0, 0, 1, 0, 0], "shape"),
    ],
)
def test_twist_axis_rejects_non_revolute_columns(column, match):
    with pytest.raises(ValueError, match=match):
        twist_axis(column)
    with pytest.raises(ValueError, match=match):
        plot_twist_axis(column)


def test_plot_twist_axis_draws_the_line_through_the_recovered_point():
    P = np.array([0.0, 0.0, 0.416])
    c = ftjam.revolute_column([0, 1, 0], P - np.array([-0.3, 0.5, 0.1]))
    ax = plot_twist_axis(c, P=P, length=0.2, label="joint 1")
    (line,) = by_gid(ax.lines, "twist_axis")
    ends = np.array(line.get_data_3d()).T
    np.testing.assert_allclose(ends, [[-0.3, -0.2, 0.1], [-0.3, 0.2, 0.1]], atol=1e-12)
    np.testing.assert_allclose(offsets3d(by_gid(ax.collections, "twist_axis_point")[0]),
                               [[-0.3, 0.0, 0.1]], atol=1e-12)  # fmt: skip
    assert len(by_gid(ax.collections, "twist_axis_arrow")) == 1
    assert [t.get_text() for t in ax.texts] == ["joint 1"]
    ax = plot_twist_axis(c, P=P, length=0.2, centre=[-0.3, 0.5, 0.1], gid="shifted")
    (line,) = by_gid(ax.lines, "shifted")
    np.testing.assert_allclose(np.array(line.get_data_3d()).mean(axis=1), [-0.3, 0.5, 0.1])
    for length in (0.0, -1.0, np.nan, "long"):
        with pytest.raises(ValueError, match="length"):
            plot_twist_axis(c, length=length)


def test_plot_branch_axes_draws_one_line_per_joint_and_marks_the_jammed_one():
    rng = np.random.default_rng(5)
    axes, points, P = rng.normal(size=(6, 3)), rng.normal(size=(6, 3)), rng.normal(size=3)
    J = ftjam.branch_jacobian(axes, points, P)
    ax = plot_branch_axes(J, P=P, jammed=2, points=points)
    lines = [ln for ln in ax.lines if ln.get_gid().startswith("joint_")]
    assert [ln.get_gid() for ln in lines] == [f"joint_{k}" for k in range(6)]
    for k, ln in enumerate(lines):
        mid = np.array(ln.get_data_3d()).mean(axis=1)
        np.testing.assert_allclose(mid, points[k], atol=1e-9)
    assert [ln.get_linestyle() for ln in lines].count("--") == 1 and lines[
        2
    ].get_linestyle() == "--"
    assert "1" in [t.get_text() for t in ax.texts] and "3 (jammed)" in [
        t.get_text() for t in ax.texts
    ]
    np.testing.assert_allclose(offsets3d(by_gid(ax.collections, "P")[0]), [P])


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"jammed": 6}, "out of range"),
        ({"labels": ["a"]}, "one label per"),
        ({"points": np.zeros((2, 3))}, "points must have shape"),
    ],
)
def test_plot_branch_axes_rejects_bad_input(kwargs, match):
    J = ftjam.branch_jacobian(np.eye(3)[[0, 1, 2, 0, 1, 2]], np.ones((6, 3)), np.zeros(3))
    with pytest.raises(ValueError, match=match):
        plot_branch_axes(J, **kwargs)


def test_plot_branch_axes_names_a_column_that_is_not_revolute():
    J = np.column_stack(
        [ftjam.revolute_column([0, 0, 1], [1, 0, 0]), ftjam.prismatic_column([1, 0, 0])]
    )
    with pytest.raises(ValueError, match="column 1 of J"):
        plot_branch_axes(J)


def test_ratio_map_repeats_a_star_on_the_seam():
    B = np.array([-1.0, 0.0, 0.2])  # -B/|B| has longitude 0, +B/|B| sits on the 180-degree seam
    ax = plot_ratio_map(B, 1.0, resolution=6)
    (wrap,) = by_gid(ax.collections, "optimum_wrap")
    lon, lat = direction_angles(B)
    np.testing.assert_allclose(wrap.get_offsets(), [[-lon, lat]])
    ax = plot_ratio_map(PAPER_B[0], PAPER_D[0], resolution=6)  # +-y: longitudes -90 and 90
    assert by_gid(ax.collections, "optimum_wrap") == []


def test_axis_sets_view_looks_along_the_normal_of_the_axes_plane():
    r = ftjam.combine(PAPER_B, PAPER_D)  # two axes in the plane through y and [0.97, 0, -0.23]
    ax = plot_axis_sets(r)
    normal = np.cross(r.S_aligned[:, 0], r.S_aligned[:, 1])
    normal = normal / np.linalg.norm(normal) * np.sign(normal[2])
    elev, azim = np.radians(ax.elev), np.radians(ax.azim)
    camera = [np.cos(elev) * np.cos(azim), np.cos(elev) * np.sin(azim), np.sin(elev)]
    np.testing.assert_allclose(camera, normal, atol=1e-9)
    fixed = plot_axis_sets(r, view=(10.0, 20.0))
    assert (fixed.elev, fixed.azim) == (10.0, 20.0)
    with pytest.raises(ValueError, match="view"):
        plot_axis_sets(r, view="top")
    with pytest.raises(ValueError, match="view"):
        plot_axis_sets(r, view=(1.0, 2.0, 3.0))
