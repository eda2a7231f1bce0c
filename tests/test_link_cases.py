import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

import ftjam
from conftest import arrays, fewer_examples, rotations, unit_vectors
from ftjam.design import search_region
from ftjam.link_cases import (
    LinkCases,
    link_cases,
    log_ratio_sum,
    log_ratio_sum_gradient,
    single_force_optimum,
)
from ftjam.model import EXAMPLE_POSE, BackupLocation
from ftjam.regions import box_region_3d, polygon_region, segment_region
from ftjam.study import failure_cases

MODEL = ftjam.example_manipulator()
GS = ftjam.builtin_manipulator("gough-stewart")
POSES = MODEL.sample_poses(6, seed=3)


@pytest.mark.parametrize("link", ["base", "link1", "forearm", 0, 3])
@pytest.mark.parametrize("backup", ["R", "P"])
def test_rows_are_the_study_rows_at_every_point(link, backup):
    cases = link_cases(MODEL, POSES, 1, link, backup=backup)
    for x in ([0.0, 0.0, 0.0], [0.03, -0.02, 0.1], [0.2, 0.1, -0.05]):
        fc = failure_cases(MODEL, POSES, 1, BackupLocation("x", link, x, type=backup))
        np.testing.assert_allclose(cases.rows(x), fc.B, atol=1e-13)
        np.testing.assert_allclose(cases.d, fc.d)
        assert list(cases.units) == list(fc.unit)


@fewer_examples(3)
@given(arrays(3, -0.3, 0.3), unit_vectors(), st.integers(0, 2))
def test_gradient_is_the_derivative(x, s, branch):
    cases = link_cases(MODEL, POSES[:2], branch, "forearm")
    assume(np.min(np.abs(cases.rows(x) @ s)) > 1e-2)  # away from the zeros of a ratio
    gx, gs = log_ratio_sum_gradient(cases, x, s)
    h = 1e-6
    for k in range(3):
        e = np.eye(3)[k] * h
        fx = (log_ratio_sum(cases, x + e, s) - log_ratio_sum(cases, x - e, s)) / (2 * h)
        fs = (log_ratio_sum(cases, x, s + e) - log_ratio_sum(cases, x, s - e)) / (2 * h)
        scale = 1 + abs(fx) + abs(fs)
        assert abs(fx - gx[k]) <= 1e-4 * scale and abs(fs - gs[k]) <= 1e-4 * scale


def _force_case(X, u, P, d, o, R):
    """One case whose wrench is a pure force along the line through X with direction u."""
    F = u
    n = np.cross(X - P, F)
    Rr = R  # design pose: the link at rest
    b0 = Rr.T @ (n + np.cross(P - o, F))
    F_x = np.array([[0, -F[2], F[1]], [F[2], 0, -F[0]], [-F[1], F[0], 0]])
    M = Rr.T @ F_x @ R
    return LinkCases(b0[None], M[None], np.array([d]), np.array(["1"], dtype=object),
                     np.zeros(1, int), np.zeros(1, int), np.r_[n, F][None], P[None], o[None],
                     R[None], Rr[None])  # fmt: skip


KINDS = st.sampled_from(["segment", "box", "polygon"])


@fewer_examples(2)
@given(arrays(3), unit_vectors(), arrays(3), st.floats(0.1, 2.0), arrays(3, -0.5, 0.5),
       rotations, KINDS, arrays((2, 3), -0.5, 0.5))  # fmt: skip
def test_one_pure_force_the_search_finds_the_closed_form(X, u, P, d, o, R, kind, ends):
    if kind == "segment":
        assume(np.linalg.norm(ends[1] - ends[0]) >= 0.05)
        region = segment_region(*ends)
    elif kind == "box":
        lo, hi = np.minimum(*ends), np.maximum(*ends)
        assume(np.min(hi - lo) >= 0.02)
        region = box_region_3d(lo, hi)
    else:
        c, r = ends[0], 0.05 + abs(ends[1, 0])
        a = np.linspace(0, 2 * np.pi, 5, endpoint=False) + ends[1, 1]
        region = polygon_region(c + r * np.column_stack([np.cos(a), np.sin(a), 0 * a]))
    cases = _force_case(X, u, P, d, o, R)
    point, axis, ratio = single_force_optimum(cases, region)
    # the closed form: the corner farthest from the line, brute force over a dense sample
    A = o + region.point(region.sample(15)) @ R.T
    dist = np.linalg.norm(np.cross(A - X, u), axis=1)
    assert ratio >= dist.max() / d - 1e-9
    res = search_region(cases, region, samples=9)
    np.testing.assert_allclose(np.exp(res.score), ratio, rtol=1e-6)
    assert abs(abs(res.axis @ axis) - 1) < 1e-6
    np.testing.assert_allclose(np.exp(log_ratio_sum(cases, point, axis)), ratio, rtol=1e-9)


def test_the_example_jam_of_joint_3_on_the_base_plate():
    # a force along y through the spherical centre: every point of the far edge of the base
    # triangle (x = 0.45 in the branch's base frame) is equally far from it, a continuum of
    # tied optima; the tie rule returns the lexicographically first, the closed form's corner
    cases = link_cases(MODEL, [EXAMPLE_POSE], 0, "base", joints=[2])
    region = ftjam.default_region(MODEL, "base", 0)
    point, axis, ratio = single_force_optimum(cases, region)
    res = search_region(cases, region)
    assert res.tie
    far = region.vertices[:, 0].max()
    for alt in res.alternatives:
        assert abs(alt[0] - far) < 1e-9
        np.testing.assert_allclose(log_ratio_sum(cases, alt, axis), res.score, rtol=1e-9)
    np.testing.assert_allclose(res.point, point, atol=1e-9)
    np.testing.assert_allclose(np.exp(res.score), ratio, rtol=1e-9)
    # the Gough-Stewart: one leg force, the hexagon corner farthest from the leg's line
    gs_cases = link_cases(GS, [GS.home_pose], 0, 0)
    plate = ftjam.default_region(GS, 0, 0)
    p_gs, a_gs, f_gs = single_force_optimum(gs_cases, plate)
    res = search_region(gs_cases, plate)
    np.testing.assert_allclose(np.exp(res.score), f_gs, rtol=1e-9)
    np.testing.assert_allclose(res.point, p_gs, atol=1e-9)
    assert gs_cases.unit == "m"


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match="joints"):
        link_cases(MODEL, POSES, 0, "base", joints=[1])
    with pytest.raises(ValueError, match="backup"):
        link_cases(MODEL, POSES, 0, "base", backup="S")
    with pytest.raises(ValueError, match="link"):
        link_cases(MODEL, POSES, 0, "elbow")
    with pytest.raises(ValueError, match="one failure case"):
        single_force_optimum(link_cases(MODEL, POSES, 0, "base"), ftjam.default_region(MODEL, 0))
    with pytest.raises(ValueError, match="s must be a nonzero"):
        log_ratio_sum(link_cases(MODEL, POSES, 0, "base"), [0, 0, 0], [0, 0, 0])


# -- the unit of length ---------------------------------------------------------------------


@pytest.mark.parametrize("name", ["paper-3rrrs", "gough-stewart", "6-rus"])
def test_link_cases_do_not_depend_on_the_unit_of_length(name):
    """Every length times 1e-3, 1e3 or 0.0254: the same poses left out as nearly singular and
    the same ratios of every case at a point of the base (divided by ``factor**e``, ``e`` the
    exponent of the case's unit)."""
    from units_helpers import FACTORS, scaled_model, scaled_poses, study_poses

    from ftjam.regions import UNIT_EXPONENTS, characteristic_length

    model = ftjam.builtin_manipulator(name)
    poses = study_poses(model)
    ref = link_cases(model, poses, 0, 0)
    if name == "paper-3rrrs":
        assert len(np.unique(ref.pose_index)) == len(poses) - 1  # one pose left out
    L = characteristic_length(model)
    x, s = 0.3 * L * np.array([1.0, -0.5, 0.2]), np.array([0.6, 0.0, 0.8])
    f_ref = np.abs(ref.rows(x) @ s) / ref.d
    e = np.array([UNIT_EXPONENTS[u] for u in ref.units])
    for factor in FACTORS:
        cases = link_cases(scaled_model(name, factor), scaled_poses(poses, factor), 0, 0)
        np.testing.assert_array_equal(cases.pose_index, ref.pose_index)
        f = np.abs(cases.rows(factor * x) @ s) / cases.d
        np.testing.assert_allclose(f / factor**e, f_ref, rtol=1e-7)


def test_the_classes_at_a_point_are_the_studys_at_that_location():
    """classes_at (a point of a link, an axis) and the study's classes of a BackupLocation at
    that point with the same axis agree case by case; a subset of the jams is refused (the
    torque of eq. 23 needs every active joint's ratio)."""
    from ftjam.link_cases import classes_at

    poses = POSES[:5]
    cases = link_cases(MODEL, poses, 1, "base")
    x = np.array([0.05, -0.02, 0.0])
    res = ftjam.run_study(poses, MODEL, [1], [ftjam.BackupLocation("here", "base", x)])
    r = res.results[1, "here"]
    np.testing.assert_array_equal(classes_at(cases, x, r.s_opt), r.classes)
    narrow = ftjam.failure.RestorationRule.for_model(MODEL, max_speed_ratio=1.1)
    tight = link_cases(MODEL, poses, 1, "base", rule=narrow)
    study = ftjam.run_study(poses, MODEL, [1], [ftjam.BackupLocation("here", "base", x)],
                            max_speed_ratio=1.1).results[1, "here"]  # fmt: skip
    np.testing.assert_array_equal(classes_at(tight, x, r.s_opt), study.classes)
    assert (study.classes == ftjam.failure.MARGINAL).any()
    assert np.all(classes_at(cases, x, None) == ftjam.failure.UNRESTORABLE)
    with pytest.raises(ValueError, match="all 2 active joints"):
        classes_at(link_cases(MODEL, poses, 1, "base", joints=[0]), x, r.s_opt)
