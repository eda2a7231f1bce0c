import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from hypothesis import assume, given  # noqa: E402

import ftjam  # noqa: E402
from conftest import arrays, unit_vectors  # noqa: E402
from ftjam.plotting import force_line_arms, plot_moment_arm  # noqa: E402


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def force(F, X, P):
    """The wrench [(X - P) x F; F] of a force F through X, moments about P."""
    return np.concatenate([np.cross(X - P, F), F])


@given(arrays(3, -2.0, 2.0), arrays((4, 3)), unit_vectors())
def test_B_is_the_moment_about_the_backup_point_and_f_the_ratio_of_arms(F, points, a_j):
    """For a pure force: B = (X - A) x F = the row of eq. (10), and f = r_A / (r_j sin phi)."""
    assume(np.linalg.norm(F) >= 0.1)
    X, P, A, Q = points
    N = force(F, X, P)
    out = force_line_arms(N, P, A, Q, a_j)
    assert np.allclose(out["B"], ftjam.backup_row(N, P - A))
    assert np.allclose(out["B"], np.cross(X - A, F))
    assert np.linalg.norm(out["B"]) == pytest.approx(np.linalg.norm(F) * out["r_A"])
    # d = |N . c_j| for a revolute jammed joint through Q along a_j
    d = abs(N @ ftjam.revolute_column(a_j, P - Q))
    assert d == pytest.approx(np.linalg.norm(F) * out["r_j"] * out["sin_phi"], rel=1e-9, abs=1e-12)
    # the feet of the common perpendicular lie on their lines
    assert np.linalg.norm(np.cross(out["foot_j"] - Q, a_j)) < 1e-9
    u = F / np.linalg.norm(F)
    assert np.linalg.norm(np.cross(out["foot_line"] - X, u)) < 1e-9
    assert out["pitch"] == pytest.approx(0.0, abs=1e-12)


def test_example_arms_give_the_published_ratios():
    """At the example: f_1 = 0.4288 / 0.3314 and f_3 = 0.4288 / 0.25, equal to |B| / d."""
    m = ftjam.example_manipulator()
    pose = ftjam.EXAMPLE_POSE
    J = m.branch_jacobians(pose)[0]
    axes, points = m.joint_axes_points(pose)
    P = np.asarray(pose[3:])
    p_r = ftjam.LOCATION_A.p_r(m, pose)
    for j in ftjam.ACTIVE[0]:
        out = force_line_arms(ftjam.constraint_wrench(J, j), P, P - p_r, points[0, j], axes[0, j])
        B, d = ftjam.failure_case(J, j, p_r)
        assert out["f"] == pytest.approx(np.linalg.norm(B) / d, rel=1e-9)


def test_plot_draws_the_arm_from_A_to_the_line():
    P, A = np.zeros(3), np.array([0.0, 0.0, -0.5])
    N = force(np.array([1.0, 0.0, 0.0]), np.zeros(3), P)  # along x through the origin
    ax = plot_moment_arm(N, P, A, jammed_point=[0.0, 0.0, 0.3], jammed_axis=[0.0, 1.0, 0.0])
    assert isinstance(ax, matplotlib.axes.Axes)
    (arm,) = [ln for ln in ax.lines if ln.get_gid() == "arm_A"]
    assert np.allclose(np.array(arm.get_data()).T, [[0.0, -0.5], [0.0, 0.0]])
    # B = (X - A) x F along -y: normal to the xz page, drawn as a circle at A
    (opt,) = [c for c in ax.collections if c.get_gid() == "optimum"]
    assert np.allclose(opt.get_offsets(), [[0.0, -0.5]])
    assert any(c.get_gid() == "jammed" for c in ax.collections)


@pytest.mark.parametrize(
    "call",
    [
        lambda: force_line_arms(np.r_[1.0, 0, 0, 0, 0, 0], np.zeros(3), np.ones(3)),
        lambda: force_line_arms(np.r_[0, 0, 0, 1.0, 0, 0], np.zeros(3), np.ones(3), [0, 0, 0]),
        lambda: force_line_arms(
            np.r_[0, 0, 0, 1.0, 0, 0], np.zeros(3), np.ones(3), [0, 0, 0], [0, 0, 0]
        ),
        lambda: force_line_arms(np.zeros(5), np.zeros(3), np.ones(3)),
        lambda: plot_moment_arm(np.r_[0, 0, 0, 1.0, 0, 0], np.zeros(3), np.ones(3), plane="xw"),
        lambda: plot_moment_arm(np.r_[0, 0, 0, 1.0, 0, 0], np.zeros(3), np.ones(3), length=0),
        lambda: plot_moment_arm(
            np.r_[0, 0, 0, 1.0, 0, 0],
            np.zeros(3),
            np.ones(3),
            ax=plt.figure().add_subplot(projection="3d"),
        ),
    ],
)
def test_bad_input_raises_value_error(call):
    with pytest.raises(ValueError):
        call()
