import json
import tracemalloc
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

import ftjam
import ftjam.cli.study as study_cli
from conftest import arrays, branch_jacobians, fewer_examples, perturbed, rotations
from ftjam.cli import main as cli_main
from ftjam.model import EXAMPLE_POSE, LOCATION_A, default_backup_locations, example_manipulator
from ftjam.study import (
    DEFAULT_WORKSPACE,
    POSE_COLUMNS,
    Workspace,
    batched_backup_rows,
    batched_constraint_wrenches,
    failure_cases,
    run_study,
    sample_poses,
    study_location,
    study_memory,
)

MODEL = example_manipulator()
LOCATIONS = default_backup_locations()


@pytest.fixture(scope="module")
def poses():
    return sample_poses(6, seed=3)


# -- batched kinematics against the per-pose core functions -------------------------------


@given(st.lists(branch_jacobians(), min_size=4, max_size=4), st.integers(0, 5))
def test_batched_constraint_wrenches_equal_the_core_function(branches, j):
    J = np.array(branches)  # well-conditioned by construction: no early exit
    N, d = batched_constraint_wrenches(J, j)
    for m in range(4):
        np.testing.assert_allclose(N[m], ftjam.constraint_wrench(J[m], j), atol=1e-10)
        assert d[m] == pytest.approx(ftjam.jammed_projection(J[m], j), rel=1e-10)


@given(
    arrays((5, 6), -2.0, 2.0),
    arrays((5, 3), -2.0, 2.0),
    st.lists(rotations, min_size=5, max_size=5),
)
def test_batched_rows_and_signs_equal_the_core_functions(N, p, rotations_):
    N[0, 0] = 0.0  # the sign rule skips negligible leading entries
    R = np.array([ftjam.relative_rotation(Rm) for Rm in rotations_])
    B = batched_backup_rows(N, p, R)
    signed = ftjam.checks.canonical_sign(N)
    for m in range(5):
        np.testing.assert_allclose(B[m], ftjam.backup_row(N[m], p[m], R[m]), atol=1e-12)
        np.testing.assert_array_equal(signed[m], ftjam.checks.canonical_sign(N[m]))
    np.testing.assert_allclose(batched_backup_rows(N, p), N[:, :3] - np.einsum(
        "mi,mij->mj", N[:, 3:], np.array([ftjam.skew(x) for x in p])
    ), atol=1e-12)  # fmt: skip


@pytest.mark.parametrize("location", LOCATIONS, ids=lambda loc: loc.name)
def test_batched_cases_equal_failure_case_pose_by_pose(poses, location):
    J = MODEL.branch_jacobians(poses)
    for branch in range(3):
        cases = failure_cases(MODEL, poses, branch, location, J=J)
        assert cases.K == 2 * len(poses)
        for k in range(cases.K):
            m, j = int(cases.pose_index[k]), int(cases.joint[k])
            pose = poses[m]
            p = location.p_r(MODEL, pose, branch)
            R = None if location.link == "base" else location.R_r(MODEL, pose, branch=branch)
            B, d = ftjam.failure_case(J[m, branch], j, p, R)
            np.testing.assert_allclose(cases.B[k], B, atol=1e-10)
            assert cases.d[k] == pytest.approx(d, rel=1e-10)


def test_cases_are_ordered_pose_by_pose_with_the_active_joints(poses):
    cases = failure_cases(MODEL, poses, 1)
    np.testing.assert_array_equal(cases.pose_index, np.repeat(np.arange(len(poses)), 2))
    np.testing.assert_array_equal(cases.joint, np.tile([0, 2], len(poses)))


def test_batched_wrench_rejects_a_singular_branch():
    J = np.array([np.eye(6), np.eye(6)])
    J[1][:, 3] = J[1][:, 2]
    with pytest.raises(ValueError, match=r"J\[1\] is singular"):
        batched_constraint_wrenches(J, 0)


def test_failure_cases_reject_bad_input(poses):
    with pytest.raises(ValueError, match="branch = 3 is out of range"):
        failure_cases(MODEL, poses, 3)
    with pytest.raises(ValueError, match="location must be a BackupLocation"):
        failure_cases(MODEL, poses, 0, "A")
    with pytest.raises(ValueError, match="poses must have shape"):
        failure_cases(MODEL, poses[:, :5], 0)
    with pytest.raises(ValueError, match="unreachable"):
        failure_cases(MODEL, [[0, 0, 0, 0, 0, 2.0]], 0)


# -- the paper's example and the study ----------------------------------------------------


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


def test_ranking_follows_eq_20_and_unrestorable_locations_come_last(poses):
    res = run_study(poses, branches=[0, 1])
    for b in (0, 1):
        order = res.ranking(b)
        scores = [res.results[b, n].log_w_opt for n in order]
        assert scores == sorted(scores, reverse=True)
        assert res.best_location(b) == order[0]
        assert sorted(order) == sorted(loc.name for loc in LOCATIONS)
    # jam of joint 1 leaves a force along the forearm: no backup on its line helps
    for name in ("link1_end", "forearm_quarter", "forearm_mid"):
        r = res.results[0, name]
        assert r.log_w_opt == -np.inf
        np.testing.assert_array_equal(r.restorable, r.cases.joint != 0)
        assert np.all(r.f_opt[r.cases.joint == 0] == 0.0)
        assert np.all(r.f_opt[r.cases.joint == 2] > 0.0)
    assert np.isfinite(res.results[0, "A"].log_w_opt)
    with pytest.raises(ValueError, match="was not studied"):
        res.ranking(2)


def test_run_study_rejects_bad_arguments(poses):
    with pytest.raises(ValueError, match="distinct names"):
        run_study(poses, locations=[LOCATION_A, LOCATION_A])
    with pytest.raises(ValueError, match="at least one backup location"):
        run_study(poses, locations=[])
    with pytest.raises(ValueError, match="branch = 5"):
        run_study(poses, branches=[5])


def _csv_row(pose):
    return ",".join(repr(float(x)) for x in pose)


# -- command line ---------------------------------------------------------------------------


def test_cli_json_keys(capsys):
    assert cli_main(["study", "--poses", "4", "--seed", "2", "--locations", "A", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["c_t"] == 4 and out["seed"] == 2
    assert [(r["branch"], r["location"]) for r in out["results"]] == [(0, "A"), (1, "A"), (2, "A")]
    for r in out["results"]:
        assert {"s_opt", "log_w_opt", "min_f_opt", "seconds", "worst_case", "K"} <= set(r)
        assert len(r["s_opt"]) == 3 and r["K"] == 8
        assert r["min_f_opt"] == pytest.approx(r["worst_case"]["f_opt"])
        assert len(r["worst_case"]["pose"]) == 6
    assert out["best_location"] == {"0": "A", "1": "A", "2": "A"}
    assert {"total", "jacobians", "cases_and_combine", "poses"} <= set(out["timing"])


def test_cli_reads_a_poses_file_and_reports_infeasible_locations(tmp_path, capsys, poses):
    f = tmp_path / "p.csv"
    f.write_text("\n".join(_csv_row(p) for p in poses))
    args = ["study", "--poses-file", str(f), "--poses", "3", "--branches", "0", "--json"]
    assert cli_main(args + ["--locations", "A", "forearm_mid"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["c_t"] == 3 and out["poses_file"] == str(f) and out["seed"] is None
    infeasible = [r for r in out["results"] if r["location"] == "forearm_mid"][0]
    assert infeasible["log_w_opt"] is None and infeasible["unrestorable_cases"] == 3
    assert cli_main(["study", "--poses", "3", "--branches", "0", "--locations", "A"]) == 0
    assert "best location by eq. (20): A" in capsys.readouterr().out


def _refused(capsys, monkeypatch, *argv):
    """Run ``study`` with bad arguments: exit status 2 before any pose is sampled or studied."""

    def no_work(*args, **kwargs):
        raise AssertionError("the study started despite a bad argument")

    monkeypatch.setattr(study_cli, "sample_poses", no_work)
    monkeypatch.setattr(study_cli, "run_study", no_work)
    with pytest.raises(SystemExit) as exc:
        cli_main(["study", *argv])
    assert exc.value.code == 2
    return capsys.readouterr().err


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--locations", "Z"], "argument --locations: unknown backup location"),
        (["--locations", "A", "A"], "argument --locations: A is given more than once"),
        (["--poses", "0"], "argument --poses: must be a positive integer, got 0"),
        (["--poses", "many"], "argument --poses: must be an integer, got 'many'"),
        (["--seed", "-1"], "argument --seed: must be a non-negative integer (a seed), got -1"),
        (["--branches", "7"], "argument --branches: 7 is not a branch of paper-3rrrs (0 to 2)"),
        (["--branches", "0", "0"], "argument --branches: 0 is given more than once"),
        (["--poses-file", "missing.csv"], "argument --poses-file: poses file 'missing.csv' does"),
    ],
)
def test_cli_errors(capsys, monkeypatch, args, message):
    assert message in _refused(capsys, monkeypatch, *args)


def test_cli_refuses_a_study_too_large_for_the_memory_up_front(capsys, monkeypatch):
    err = _refused(capsys, monkeypatch, "--poses", "1000000000")
    assert "argument --poses: 1000000000 poses need about" in err
    assert "GiB of memory" in err and "the largest count that fits is about" in err
    # the largest count quoted does fit: the estimate at that count is within the memory
    monkeypatch.setattr(study_cli, "_available_memory", lambda: 2**30)
    err = _refused(capsys, monkeypatch, "--poses", "1000000", "--branches", "0", "--locations", "A")
    largest = int(err.rsplit("about", 1)[1].split()[0])
    assert study_memory(largest, 1) <= 2**30 < study_memory(largest + 1, 1)


def test_the_memory_estimate_bounds_the_measured_peak():
    for locations, branches in (([LOCATION_A], [0]), (None, [0, 1, 2])):
        tracemalloc.start()
        try:
            res = run_study(sample_poses(600, seed=1), branches=branches, locations=locations)
            peak = tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()
        assert peak <= study_memory(600, len(res.results))


def test_cli_poses_file_errors_name_the_argument_and_the_file(tmp_path, capsys, monkeypatch):
    assert "is a directory, not a file" in _refused(
        capsys, monkeypatch, "--poses-file", str(tmp_path)
    )
    f = tmp_path / "latin1.csv"
    f.write_bytes(",".join(POSE_COLUMNS).encode() + b"\n0,0,0,0,0,0.416 # \xe9\n")
    err = _refused(capsys, monkeypatch, "--poses-file", str(f))
    assert "argument --poses-file:" in err and "latin1.csv" in err and "is not UTF-8" in err
    g = tmp_path / "p.csv"
    g.write_text("0,0,0,0,0,0.416\n0,0,0,0,0,2.0\n")
    assert "pose 1" in _refused(capsys, monkeypatch, "--poses-file", str(g))
    assert "asks for more poses" in _refused(
        capsys, monkeypatch, "--poses-file", str(g), "--poses", "3"
    )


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


# -- nearly singular poses ---------------------------------------------------------------------


def _nearly_singular_pose(model, target):
    """A reachable pose of the example whose branch condition number exceeds ``target``.

    Raising the platform along the central axis stretches the three arms: the branches become
    singular at the edge of the reachable height. Bisection on the condition number finds a
    reachable pose just past ``target``.
    """
    from ftjam.study import pose_conditions

    def kappa(z):
        return float(pose_conditions(model, [[0, 0, 0, 0, 0, z]])[0])

    lo, hi = 0.70, 0.70
    while model.reachable([0, 0, 0, 0, 0, hi + 0.01]):
        hi += 0.01
    hi += 0.01  # unreachable; lo is reachable with a modest condition number
    assert kappa(lo) < 100
    for _ in range(60):
        z = 0.5 * (lo + hi)
        if model.reachable([0, 0, 0, 0, 0, z]) and kappa(z) <= target:
            lo = z
        else:
            hi = z
    z = hi
    while not (model.reachable([0, 0, 0, 0, 0, z]) and kappa(z) > target):
        z = 0.5 * (lo + z)  # step back into the reachable side past the target
    return np.array([0, 0, 0, 0, 0, z]), kappa(z)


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


def test_cli_counts_nearly_singular_poses(tmp_path, capsys, poses):
    bad, _ = _nearly_singular_pose(MODEL, 2e4)
    f = tmp_path / "p.csv"
    f.write_text("\n".join(_csv_row(p) for p in [*poses[:2], bad]))
    args = ["study", "--poses-file", str(f), "--branches", "0", "--locations", "A"]
    assert cli_main(args + ["--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["c_t"] == 2 and out["near_singular"]["excluded"] == 1
    assert cli_main(args + ["--json", "--keep-near-singular"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["c_t"] == 3 and out["near_singular"]["kept"]
    assert cli_main(args) == 0
    assert "1 nearly singular pose(s)" in capsys.readouterr().out


def test_ratio_units_in_the_study_output():
    gs = ftjam.builtin_manipulator("gough-stewart")
    res = run_study(gs.sample_poses(3, seed=1), gs, locations=gs.backup_locations[:2])
    rows = res.to_dict()["results"]
    assert len(rows) == 6 * 2 and {r["unit"] for r in rows} == {"m"}
    example = run_study([EXAMPLE_POSE], branches=[0], locations=[LOCATION_A]).to_dict()
    assert example["results"][0]["unit"] == "1" and example["model"] == "paper-3rrrs"


# -- the study on any model --------------------------------------------------------------------


@pytest.mark.parametrize("name", ["paper-3rrrs", "gough-stewart", "6-rus"])
def test_cli_study_runs_on_every_catalogue_entry(capsys, name):
    model = ftjam.builtin_manipulator(name)
    assert cli_main(["study", "--model", name, "--poses", "3", "--seed", "1", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["model"] == name and out["c_t"] == 3
    pairs = [(r["branch"], r["location"]) for r in out["results"]]
    names = [loc.name for loc in model.backup_locations]
    assert pairs == [(b, n) for b in range(model.n_branches) for n in names]
    units = {"paper-3rrrs": "1", "gough-stewart": "m", "6-rus": "1"}[name]
    assert {r["unit"] for r in out["results"]} == {units}
    # the poses come from the description's workspace box
    low, high = model.workspace
    poses = np.array([r["worst_case"]["pose"] for r in out["results"]])
    assert np.all(poses >= low - 1e-12) and np.all(poses <= high + 1e-12)


def test_cli_study_reads_a_description_file(tmp_path, capsys):
    from importlib import resources

    text = resources.files("ftjam.manipulators").joinpath("6-rus.toml").read_text()
    f = tmp_path / "my-hexapod.toml"
    f.write_text(text.replace('name = "6-rus"', 'name = "my-hexapod"'))
    args = ["study", "--model", str(f), "--poses", "2", "--locations", "A", "--json"]
    assert cli_main(args) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["model"] == "my-hexapod" and len(out["results"]) == 6
    direct = run_study(
        sample_poses(2, seed=0, model=ftjam.load_manipulator(f)),
        ftjam.load_manipulator(f),
        locations=[ftjam.builtin_manipulator("6-rus").backup_locations[0]],
    )
    assert out["results"][0]["log_w_opt"] == pytest.approx(direct.results[0, "A"].log_w_opt)
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace('type = "R"', 'type = "Q"', 1))
    with pytest.raises(SystemExit) as exc:
        cli_main(["study", "--model", str(bad)])
    assert exc.value.code == 2
    assert "argument --model:" in capsys.readouterr().err


def test_cli_study_refuses_a_branch_the_model_lacks(capsys):
    with pytest.raises(SystemExit) as exc:
        cli_main(["study", "--model", "paper-3rrrs", "--branches", "5"])
    assert exc.value.code == 2
    assert "argument --branches: 5 is not a branch of paper-3rrrs" in capsys.readouterr().err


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


# -- rankings that mean what they say -----------------------------------------------------


def _location_result(name, B, d, branch=0):
    """A LocationResult of made-up cases (zero rows of B: cases no axis restores)."""
    from ftjam.model import BackupLocation
    from ftjam.study import FailureCases, LocationResult

    B, d = np.asarray(B, float), np.asarray(d, float)
    K = B.shape[0]
    loc = BackupLocation(name, 0)
    cases = FailureCases(B, d, np.arange(K) // 2, np.tile([0, 2], K // 2), branch, loc)
    restorable = np.linalg.norm(B, axis=1) > 0
    combined = ftjam.combine(B[restorable], d[restorable]) if restorable.any() else None
    return LocationResult(branch, loc, cases, combined, restorable, 0.0)


def _made_up_study(*locations):
    from ftjam.study import StudyResult

    results = {(0, r.location.name): r for r in locations}
    return StudyResult(poses=np.zeros((2, 6)), results=results, model_name="made-up")


_ONES = np.ones(4)
#: four cases along one direction; scaled rows give worse (finite) scores
_ALL = np.array([[1.0, 0.1, 0.0], [1.0, -0.1, 0.0], [1.0, 0.0, 0.1], [1.0, 0.0, -0.1]])
_THREE = np.array([[1.0, 0.1, 0.0], [1.0, -0.1, 0.0], [1.0, 0.0, 0.1], [0.0, 0.0, 0.0]])
_ONE = np.array([[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]])


def test_locations_that_restore_every_case_rank_first_then_by_cases_restored():
    """Two locations that each leave a case unrestored have log w_opt = -inf; the one that
    restores more cases ranks first, whatever their names, and the ones that restore every
    case rank above both, by eq. (20)."""
    study = _made_up_study(
        _location_result("a_one", _ONE, _ONES),  # first by name among the -inf scores
        _location_result("b_three", _THREE, _ONES),
        _location_result("c_all_weak", 0.5 * _ALL, _ONES),
        _location_result("d_all", _ALL, _ONES),
    )
    r = study.results
    assert [r[0, n].n_restored for n in ("a_one", "b_three", "c_all_weak", "d_all")] == [1, 3, 4, 4]
    assert [r[0, n].restores_all for n in ("a_one", "b_three", "d_all")] == [False, False, True]
    assert r[0, "a_one"].log_w_opt == r[0, "b_three"].log_w_opt == -np.inf
    assert study.ranking(0) == ["d_all", "c_all_weak", "b_three", "a_one"]
    assert study.best_location(0) == "d_all" and study.restores_all(0)
    assert study.restoring_locations(0) == ["d_all", "c_all_weak"]
    assert study.ties(0) == []
    assert r[0, "d_all"].log_w_restored == pytest.approx(r[0, "d_all"].log_w_opt)


def test_a_branch_where_no_location_restores_every_case_says_so():
    study = _made_up_study(
        _location_result("a_one", _ONE, _ONES), _location_result("b_three", _THREE, _ONES)
    )
    assert not study.restores_all(0) and study.restoring_locations(0) == []
    assert study.best_location(0) == "b_three"
    table = ftjam.study.location_table(study, 0).splitlines()
    assert table[-1] == "no location restores every case of branch 0"
    assert table[1].split()[:3] == ["1", "b_three", "3/4"]
    out = study.to_dict()
    assert out["restores_all"] == {"0": False}
    rows = {row["location"]: row for row in out["results"]}
    assert (rows["b_three"]["n_restored"], rows["b_three"]["restores_all"]) == (3, False)


def test_tied_locations_are_flagged_and_ordered_by_name_in_the_table():
    study = _made_up_study(
        _location_result("twin_b", _ALL, _ONES),
        _location_result("twin_a", _ALL, _ONES),
        _location_result("weak", 0.5 * _ALL, _ONES),
    )
    assert study.ranking(0) == ["twin_a", "twin_b", "weak"]
    assert study.ties(0) == [("twin_a", "twin_b")]
    table = ftjam.study.location_table(study, 0).splitlines()
    assert [line.split()[0] for line in table[1:]] == ["1=", "1=", "3"]
    assert all("4/4" in line for line in table[1:])
    assert "no location restores" not in table[-1]


def test_cli_shows_the_cases_restored_and_a_branch_without_a_restoring_location(capsys):
    args = ["study", "--poses", "3", "--branches", "0", "--no-progress"]
    assert cli_main(args + ["--locations", "forearm_mid", "link1_end"]) == 0
    out = capsys.readouterr().out
    assert "cases restored" in out and "3/6" in out
    assert "no location restores every case" in out
    assert cli_main(args + ["--locations", "A", "forearm_mid", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["restores_all"] == {"0": True}
    rows = {row["location"]: row for row in summary["results"]}
    assert (rows["A"]["n_restored"], rows["A"]["restores_all"]) == (6, True)
    assert (rows["forearm_mid"]["n_restored"], rows["forearm_mid"]["restores_all"]) == (3, False)


def test_a_nearly_singular_pose_shifts_every_log_weight_alike_and_steers_nothing(poses):
    """What COND_MAX's documentation says a nearly singular pose does: its d is tiny, but d is
    common to every candidate axis and every location, so every log w_k and every location's
    log w_opt move by one constant; s_opt, the ranking and the max-min axis's worst ratio do
    not move. Only the score does."""
    from ftjam.methods import max_min_method
    from ftjam.study import COND_MAX

    bad, kappa = _nearly_singular_pose(MODEL, 2 * COND_MAX)
    kept = run_study(np.vstack([poses, bad]), branches=[0], keep_near_singular=True)
    cases = kept.results[0, "A"].cases
    at_bad = cases.pose_index == len(poses)
    assert cases.d[at_bad].min() < 0.01 * cases.d[~at_bad].min()
    assert np.linalg.norm(cases.B[at_bad], axis=1).max() < 10  # N and B stay bounded
    d_calm = np.where(at_bad, np.median(cases.d[~at_bad]), cases.d)  # as if healthy there
    near, calm = ftjam.combine(cases.B, cases.d), ftjam.combine(cases.B, d_calm)
    finite = np.isfinite(near.log_w)
    shift = near.log_w[finite] - calm.log_w[finite]
    assert np.ptp(shift) < 1e-9 * max(1.0, float(np.abs(shift).max()))
    assert shift[0] == pytest.approx(np.sum(np.log(d_calm / cases.d)), rel=1e-9)
    np.testing.assert_allclose(near.s_opt, calm.s_opt, atol=1e-12)
    assert near.log_w_opt - calm.log_w_opt > np.log(10)  # the score is what moves
    shifts = []
    for name in kept.restoring_locations(0):
        r = kept.results[0, name]
        shifts.append(r.log_w_opt - ftjam.combine(r.cases.B, d_calm).log_w_opt)
    assert len(shifts) >= 2 and np.ptp(shifts) < 1e-9 * max(1.0, abs(shifts[0]))
    with_pose = max_min_method(cases.B, cases.d)
    without_pose = max_min_method(cases.B[~at_bad], cases.d[~at_bad])
    assert with_pose.min_f == pytest.approx(without_pose.min_f, rel=1e-5)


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
