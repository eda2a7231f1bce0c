import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from sphere_plot_helpers import (  # noqa: E402
    PAPER_B,
    PAPER_D,
    by_gid,
    line_end,
    non_degenerate_result,
    offsets3d,
)

import ftjam  # noqa: E402
from ftjam.plotting import plot_axis_sets, plot_case_ratios  # noqa: E402


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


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
