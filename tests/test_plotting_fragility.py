import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import ftjam  # noqa: E402
from ftjam.plotting import FragilitySweep, fragility_sweep, plot_fragility_sweep  # noqa: E402


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def sweep():
    return fragility_sweep([-0.5, -0.25, 0.25, 0.5], "theta_x", max_min=False)


def _line(ax, gid):
    (ln,) = [ln for ln in ax.lines if ln.get_gid() == gid]
    return np.asarray(ln.get_xdata()), np.asarray(ln.get_ydata())


def test_the_sweep_shows_the_jump_to_the_mirror_and_the_cancellation(sweep):
    # one pose: s_opt jumps to its mirror twin across the mirror plane, f_opt does not move
    np.testing.assert_allclose(sweep.paper_s[:2], sweep.paper_s[2:] * [1.0, -1.0, 1.0], atol=1e-3)
    assert np.all(sweep.paper_s[:2, 1] < -0.7) and np.all(sweep.paper_s[2:, 1] > 0.7)
    assert np.ptp(sweep.library_f[:, 0]) < 1e-3 and np.ptp(sweep.library_f[:, 1]) < 1e-3
    # the mirror pair: the paper's senses cancel the joint-1 candidates, the library's do not
    assert np.all(sweep.pair_paper_min_f < 1e-3)
    assert np.all(sweep.pair_library_min_f > 0.9) and sweep.pair_fragile.all()
    assert np.isnan(sweep.pair_max_min_f).all()  # not computed
    # the same as combine on the cases of the pair, one offset checked by hand
    model = ftjam.model.example_manipulator()
    poses = np.tile(np.asarray(ftjam.model.EXAMPLE_POSE, float), (2, 1))
    poses[:, 0] += [-0.5, 0.5]
    cases = ftjam.study.failure_cases(model, poses, 0)
    r = ftjam.combine(cases.B, cases.d)
    assert sweep.pair_library_min_f[-1] == pytest.approx(r.f_opt.min())
    assert sweep.pair_paper_min_f[-1] == pytest.approx(r.paper_f_opt.min(), abs=1e-12)


def test_the_panels_draw_the_sweep(sweep):
    ax = plot_fragility_sweep(sweep, "axis")
    x, y = _line(ax, "paper")
    np.testing.assert_array_equal(x, sweep.offsets)
    np.testing.assert_array_equal(y, sweep.paper_s[:, 1])
    np.testing.assert_array_equal(_line(ax, "library")[1], sweep.library_s[:, 1])
    np.testing.assert_array_equal(_line(ax, "f_3")[1], sweep.library_f[:, 1])
    assert "theta_x" in ax.get_xlabel() and "[deg]" in ax.get_xlabel()
    ax = plot_fragility_sweep(sweep, "pair_min_f")
    np.testing.assert_array_equal(_line(ax, "paper")[1], sweep.pair_paper_min_f)
    assert not [ln for ln in ax.lines if ln.get_gid() == "max_min"]


def test_max_min_of_the_pair_is_drawn_when_computed():
    s = fragility_sweep([0.5], "theta_z")
    assert s.pair_max_min_f[0] > 1.0 > s.pair_library_min_f[0]  # theta_z: a near cancellation
    ax = plot_fragility_sweep(s, "pair_min_f")
    np.testing.assert_array_equal(_line(ax, "max_min")[1], s.pair_max_min_f)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"offsets": [0.1], "coordinate": "theta_y"}, "coordinate must be one of"),
        ({"offsets": []}, "offsets must hold"),
        ({"offsets": [np.nan]}, "finite"),
        ({"offsets": [0.1], "max_min": "no"}, "max_min must be"),
        ({"offsets": [1.0], "coordinate": "p_y"}, r"offsets\[0\] = 1: a pose"),
    ],
)
def test_bad_sweeps_are_refused(kwargs, match):
    with pytest.raises(ValueError, match=match):
        fragility_sweep(**kwargs)


def test_bad_panels_are_refused(sweep):
    with pytest.raises(ValueError, match="sweep must be a FragilitySweep"):
        plot_fragility_sweep({"offsets": [0.0]})
    with pytest.raises(ValueError, match="quantity must be"):
        plot_fragility_sweep(sweep, "f_opt")
    fig = plt.figure()
    with pytest.raises(ValueError, match="2-D Axes"):
        plot_fragility_sweep(sweep, ax=fig.add_subplot(projection="3d"))
    assert isinstance(sweep, FragilitySweep)
