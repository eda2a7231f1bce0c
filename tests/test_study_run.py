"""Running a study: the paper's example, the study against combine, its arguments, the memory
estimate, nearly singular poses excluded, any catalogue model, noise that decides nothing, and
the pairs in worker processes.

The room ``ftjam.study._run``.
"""

import tracemalloc
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from study_helpers import (
    LOCATIONS,
    MODEL,
    _nearly_singular_pose,
    poses_fixture,  # noqa: F401 (the fixture ``poses``)
)

import ftjam
from conftest import arrays, fewer_examples, perturbed
from ftjam.model import EXAMPLE_POSE, LOCATION_A, example_manipulator
from ftjam.study import (
    DEFAULT_WORKSPACE,
    Workspace,
    failure_cases,
    run_study,
    sample_poses,
    study_location,
    study_memory,
)


def test_one_pose_reproduces_section_4():
    res = run_study([EXAMPLE_POSE], branches=[0], locations=[LOCATION_A])
    r = res.results[0, "A"]
    np.testing.assert_allclose(r.f_opt, [0.915, 1.214], atol=0.0015)
    paper = np.array([-0.688, 0.707, 0.165])
    assert min(np.abs(r.s_opt - paper).max(), np.abs(r.s_opt + paper).max()) < 0.002
    assert r.combined.degenerate  # the two cases are orthogonal to each other's optimum
    assert r.worst_joint == 0 and r.worst_pose_index == 0


def test_study_equals_combine_on_its_cases(poses):
    res = run_study(poses, branches=[2], locations=[LOCATIONS[2]])
    r = res.results[2, LOCATIONS[2].name]
    cases = failure_cases(MODEL, poses, 2, LOCATIONS[2])
    direct = ftjam.combine(cases.B, cases.d)
    np.testing.assert_allclose(r.s_opt, direct.s_opt, atol=1e-12)
    assert r.log_w_opt == pytest.approx(direct.log_w_opt, rel=1e-12)
    assert r.min_f_opt == pytest.approx(direct.f_opt.min(), rel=1e-12)
    assert r.pose_ratios.shape == (len(poses), 2)


@fewer_examples(3)
@given(arrays((8, 6), 0.0, 1.0), st.permutations(range(8)))
def test_the_answer_does_not_depend_on_the_order_of_the_poses(unit_box, perm):
    box = DEFAULT_WORKSPACE
    P = box.low + unit_box * (box.high - box.low)  # poses of the workspace box
    assume(MODEL.reachable(P).all())
    perm = np.array(perm)
    a = study_location(MODEL, P, 0)
    b = study_location(MODEL, P[perm], 0)
    assert b.log_w_opt == pytest.approx(a.log_w_opt, rel=1e-9, abs=1e-9)
    if not a.combined.degenerate:
        np.testing.assert_allclose(b.s_opt, a.s_opt, atol=1e-9)


# -- the arguments and the memory estimate -------------------------------------------------


def test_run_study_rejects_bad_arguments(poses):
    with pytest.raises(ValueError, match="distinct names"):
        run_study(poses, locations=[LOCATION_A, LOCATION_A])
    with pytest.raises(ValueError, match="at least one backup location"):
        run_study(poses, locations=[])
    with pytest.raises(ValueError, match="branch = 5"):
        run_study(poses, branches=[5])


def test_library_arguments_of_the_wrong_type_raise_value_errors(poses):
    with pytest.raises(ValueError, match=r"locations\[0\] must be a BackupLocation.*str 'A'"):
        run_study(poses, locations=["A"])
    with pytest.raises(ValueError, match="branches must not repeat a branch"):
        run_study(poses, branches=[0, 0], locations=[LOCATION_A])
    with pytest.raises(ValueError, match="branch = 7 is out of range for 3 branches"):
        run_study(poses, branches=[7])
    with pytest.raises(ValueError, match="seed must be a non-negative integer, got 'x'"):
        sample_poses(3, seed="x")
    with pytest.raises(ValueError, match="seed must be a non-negative integer, got -1"):
        sample_poses(3, seed=-1)
    with pytest.raises(ValueError, match="angle must be a non-negative number of degrees, got 'a'"):
        Workspace(angle="a")
    with pytest.raises(ValueError, match="xy must be a non-negative length"):
        Workspace(xy=None)
    with pytest.raises(ValueError, match="z must be a pair"):
        Workspace(z="ab")


def test_the_memory_estimate_bounds_the_measured_peak():
    for locations, branches in (([LOCATION_A], [0]), (None, [0, 1, 2])):
        tracemalloc.start()
        try:
            res = run_study(sample_poses(600, seed=1), branches=branches, locations=locations)
            peak = tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()
        assert peak <= study_memory(600, len(res.results))


# -- nearly singular poses ---------------------------------------------------------------------


def test_a_pose_made_singular_is_excluded_and_counted(poses):
    from ftjam.study import COND_MAX

    bad, kappa = _nearly_singular_pose(MODEL, 2 * COND_MAX)
    assert kappa > COND_MAX and MODEL.reachable(bad)
    mixed = np.vstack([poses[:3], bad, poses[3:]])
    res = run_study(mixed, branches=[0], locations=[LOCATION_A])
    np.testing.assert_array_equal(res.near_singular, [3])
    assert res.n_excluded == 1 and res.c_t == len(poses)
    np.testing.assert_array_equal(res.poses, poses)
    clean = run_study(poses, branches=[0], locations=[LOCATION_A])
    assert res.results[0, "A"].log_w_opt == pytest.approx(clean.results[0, "A"].log_w_opt)
    out = res.to_dict()["near_singular"]
    assert out == {
        "cond_max": COND_MAX,
        "count": 1,
        "excluded": 1,
        "kept": False,
        "pose_indices": [3],
    }
    # kept on request: the one pose's ratios grow with its condition number and it moves log w
    kept = run_study(mixed, branches=[0], locations=[LOCATION_A], keep_near_singular=True)
    assert kept.c_t == len(poses) + 1 and kept.n_excluded == 0
    assert kept.to_dict()["near_singular"]["count"] == 1
    r = kept.results[0, "A"]
    d = r.cases.d.reshape(-1, 2)
    assert d[3].min() < 0.01 * np.delete(d, 3, axis=0).min()  # d falls with the singularity
    f_bad = r.pose_ratios[3]
    f_rest = np.delete(r.pose_ratios, 3, axis=0)
    assert f_bad.max() > 10 * f_rest.max()  # the pose holds the largest ratio by far
    assert r.log_w_opt - clean.results[0, "A"].log_w_opt > np.log(10)  # and moves log w
    with pytest.raises(ValueError, match="every one of the 1 poses is nearly singular"):
        run_study([bad], branches=[0], locations=[LOCATION_A])
    with pytest.raises(ValueError, match="cond_max must be a number above 1"):
        run_study(poses, cond_max=0.5)


# -- the study on any model --------------------------------------------------------------------


@pytest.mark.parametrize("name", ["gough-stewart", "6-rus"])
def test_the_study_runs_on_any_catalogue_manipulator(name):
    model = ftjam.builtin_manipulator(name)
    poses = model.sample_poses(6, seed=2)
    res = run_study(poses, model=model, branches=[0, 4])
    names = [loc.name for loc in model.backup_locations]
    assert res.best_location(0) in names and res.best_location(4) in names
    # the batched cases equal the single-case functions, on a moving link (eq. 9) too
    loc = model.backup_locations[-1]
    cases = failure_cases(model, poses, 4, loc)
    J = model.branch_jacobians(poses)
    for g in range(cases.K):
        c, j = int(cases.pose_index[g]), int(cases.joint[g])
        p, R = loc.p_r(model, poses[c], 4), loc.R_r(model, poses[c], branch=4)
        B, d = ftjam.failure_case(J[c, 4], j, p, R)
        np.testing.assert_allclose(cases.B[g], B, atol=1e-12)
        np.testing.assert_allclose(cases.d[g], d, atol=1e-12)


@pytest.mark.parametrize(
    "name, branch, on_line",
    [("gough-stewart", 0, ("cylinder_mid", "piston_mid")), ("6-rus", 0, ("rod_mid",))],
)
def test_catalogue_backups_on_a_force_line_are_exactly_unrestorable(name, branch, on_line):
    """A backup point on the line of the force a jam leaves restores nothing, exactly.

    The catalogue writes such points in full precision (scripts/make_catalogue.py): rounded to
    micrometres they would give ratios of a micrometre, scores like -15 and a ranking between
    them decided by rounding.
    """
    model = ftjam.builtin_manipulator(name)
    poses = model.sample_poses(8, seed=3)
    locations = [loc for loc in model.backup_locations if loc.name in on_line]
    study = run_study(poses, model=model, branches=[branch], locations=locations)
    for location in on_line:  # one active joint per branch: every case jams it
        r = study.results[branch, location]
        assert r.n_unrestorable == r.cases.K == 8, location
        assert r.combined is None and r.log_w_opt == -np.inf
    if len(on_line) > 1:  # equal scores: tied, ordered by name
        assert study.ranking(branch) == sorted(on_line)
        assert study.ties(branch) == [tuple(sorted(on_line))]


# -- floating-point noise decides nothing ---------------------------------------------------


def _mirror_pose(pose):
    """The mirror image y -> -y of a pose (the example's symmetry: branch 1 maps to itself)."""
    tx, ty, tz, px, py, pz = pose
    return np.array([-tx, ty, -tz, px, -py, pz])


def _summary(study, branch=0):
    """What a reader sees of a study: the ranking, its ties, rounded axes and scores."""
    rows = []
    for name in study.ranking(branch):
        r = study.results[branch, name]
        axis = None if r.s_opt is None else (np.round(r.s_opt, 6) + 0.0).tolist()
        score = r.log_w_opt if not np.isfinite(r.log_w_opt) else round(float(r.log_w_opt), 6)
        rows.append((name, axis, score, r.n_unrestorable))
    return rows, study.ties(branch)


@fewer_examples(6)
@given(arrays(6, -1.0, 1.0), arrays((2, 6)), arrays(len(ftjam.Geometry.LENGTHS)))
def test_noise_of_1e_12_in_poses_and_geometry_changes_no_ranking_or_rounded_axis(
    offset, pose_noise, length_noise
):
    """A mirror-symmetric pair of poses of the example (exact ties between mirror images),
    studied at every location; perturbing the poses and every length of the geometry by 1e-12
    of their size changes no ranking, tie, rounded axis, rounded score or count."""
    pose = np.asarray(EXAMPLE_POSE) + offset * [8, 8, 8, 0.03, 0.03, 0.03]
    poses = np.array([pose, _mirror_pose(pose)])
    assume(MODEL.reachable(poses).all())
    g = ftjam.Geometry()
    g2 = g.replace(
        **{n: getattr(g, n) * (1 + 1e-12 * e) for n, e in zip(g.LENGTHS, length_noise, strict=True)}
    )
    other = example_manipulator(g2)
    a = run_study(poses, MODEL, branches=[0], keep_near_singular=True)
    b = run_study(perturbed(poses, pose_noise), other, branches=[0], keep_near_singular=True)
    assert _summary(b) == _summary(a)


# -- the pairs in worker processes ----------------------------------------------------------


def _result_arrays(res):
    """Every number of a study's results, pair by pair, for exact comparison."""
    out = {}
    for key, r in res.results.items():
        c = r.combined
        out[key] = (r.cases.B, r.cases.d, r.cases.pose_index, r.cases.joint, r.restorable) + (
            () if c is None else (c.s_opt, c.f_opt, np.array(c.log_w_opt), c.paper_s_opt)
        )
    return out


def test_the_pairs_in_worker_processes_give_the_serial_study():
    """``workers=2`` (spawned processes) and ``workers=1`` give the same numbers to the
    rounding (a copy of an array in another process may be aligned differently, and the SIMD
    loops then round a last bit differently), the same decisions, ranking and order of
    results, on every kind of location (base, moving links, one that restores no case)."""
    poses = sample_poses(8, seed=5)
    serial = run_study(poses, branches=[0, 2], locations=LOCATIONS, workers=1)
    parallel = run_study(poses, branches=[0, 2], locations=LOCATIONS, workers=2)
    assert list(parallel.results) == list(serial.results)
    a, b = _result_arrays(serial), _result_arrays(parallel)
    for key in a:
        assert len(a[key]) == len(b[key])
        for x, y in zip(a[key], b[key], strict=True):
            if x.dtype.kind in "biu":
                np.testing.assert_array_equal(x, y)
            else:
                np.testing.assert_allclose(x, y, rtol=1e-13, atol=1e-15)
    assert parallel.ranking(0) == serial.ranking(0) and parallel.ranking(2) == serial.ranking(2)
    assert serial.timing["workers"] == 1 and parallel.timing["workers"] == 2
    assert parallel.timing["worker_peak_mb"] > 0 or not Path("/proc/self/status").exists()


def test_a_study_in_workers_whose_moving_links_need_the_ik_in_workers_too(monkeypatch):
    """The study's pairs in three workers; each moving-link pair's frames need the inverse
    kinematics of the kept poses, which (its thresholds lowered here) asks for two workers
    while the study's batch is in progress. The old code shut the study's pool down ("cannot
    schedule new futures after shutdown"); the one pool now serves both, and the study is the
    serial one."""
    import ftjam.kinematics._ik as ik
    from ftjam.study import pose_conditions

    monkeypatch.setattr(ik, "PARALLEL_IK_FROM", 40)
    monkeypatch.setattr(ik, "_IK_BLOCK", 16)
    monkeypatch.setattr(ik, "usable_cpus", lambda: 2)  # a pool of another size than 3
    poses = sample_poses(120, seed=3)
    cond_max = float(np.median(pose_conditions(example_manipulator(), poses)))
    moving = [loc for loc in LOCATIONS if loc.link not in (0, "base")]
    assert len(moving) == 4
    runs = {
        workers: run_study(
            poses,
            model=example_manipulator(),
            locations=moving,
            cond_max=cond_max,
            workers=workers,
        )  # fmt: skip
        for workers in (1, 3)
    }
    serial, parallel = runs[1], runs[3]
    assert 0 < serial.poses.shape[0] < 120  # the median excluded about half of the poses
    assert parallel.timing["workers"] == 3 and list(parallel.results) == list(serial.results)
    a, b = _result_arrays(serial), _result_arrays(parallel)
    for key in a:
        for x, y in zip(a[key], b[key], strict=True):
            if x.dtype.kind in "biu":
                np.testing.assert_array_equal(x, y)
            else:
                np.testing.assert_allclose(x, y, rtol=1e-13, atol=1e-15)
    assert [parallel.ranking(b) for b in range(3)] == [serial.ranking(b) for b in range(3)]


def test_workers_default_to_one_for_a_small_study_and_are_checked(poses):
    assert run_study(poses, branches=[0], locations=[LOCATION_A]).timing["workers"] == 1
    for bad in (0, -1, 1.5, True, "2"):
        with pytest.raises(ValueError, match="workers must be a positive integer"):
            run_study(poses, branches=[0], locations=[LOCATION_A], workers=bad)


def test_a_worker_returns_the_warnings_of_its_combination(monkeypatch):
    """A warning raised while a worker combines its cases travels back with the result (the
    caller raises it again): a study in worker processes warns as the serial one does."""

    def warning_combine(B, d, **options):
        warnings.warn("no axis found", UserWarning, stacklevel=2)
        return ftjam.combine(B, d, **options)

    monkeypatch.setattr(ftjam.study._run, "combine", warning_combine)
    poses = sample_poses(3, seed=1)
    J = MODEL.branch_jacobians(poses)
    p, R = LOCATION_A.p_r_and_R_r(MODEL, poses, branch=0)
    out = ftjam.study._run._pair_worker(J[:, 0], MODEL.active[0], p, R, LOCATION_A.type)
    assert out[4] == [(UserWarning, "no axis found")]
    with pytest.warns(UserWarning, match="no axis found"):
        serial = study_location(MODEL, poses, 0, LOCATION_A, J)
    np.testing.assert_array_equal(out[0], serial.cases.B)
    np.testing.assert_array_equal(out[3].s_opt, serial.combined.s_opt)
