import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from sphere_plot_helpers import by_gid, offsets3d  # noqa: E402

import ftjam  # noqa: E402
from ftjam.plotting import plot_branch_axes, plot_twist_axis, twist_axis  # noqa: E402


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


# ------------------------------------------------------------------ twist columns as lines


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
