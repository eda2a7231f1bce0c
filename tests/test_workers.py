"""The worker processes: one owner of the pool, nested batches, a worker that dies, and main
scripts the spawned workers cannot import again (run as subprocesses).

The room ``ftjam.workers``.
"""

import multiprocessing
import os
import signal
import subprocess
import sys
import textwrap
import time
import warnings
from pathlib import Path

import numpy as np
import pytest

import ftjam
import ftjam.workers as W
from ftjam.workers import WorkerBatch, WorkersWarning, map_in_workers

ROOT = Path(__file__).resolve().parents[1]


def _square(x):
    return x * x


def _square_and_pid(x):
    return x * x, os.getpid()


def _square_exiting_in_workers(x):
    """Squares in this process; a worker process running it exits (its pool breaks)."""
    if W._IN_WORKER:
        os._exit(3)
    return x * x


def _square_exiting_once(x, marker):
    """The first worker to run it exits (and leaves ``marker``); every later run squares."""
    if W._IN_WORKER and not os.path.exists(marker):
        Path(marker).write_text("exited")
        os._exit(3)
    return x * x


def _nested(x, workers):
    """A task that starts a batch of its own (run in a worker: in that process, serially)."""
    return sum(map_in_workers(_square, range(x), workers=workers))


@pytest.fixture(scope="module", autouse=True)
def _no_pool_left():
    """The tests share the pool (sizes change it); none is left after them."""
    yield
    W.shutdown_workers()


def test_a_nested_batch_of_another_size_is_served_by_the_pool_in_use():
    """A batch of 2 started while a batch of 3 is in progress shares its pool (the old code
    shut the pool down under the first batch: "cannot schedule new futures after
    shutdown"); the pool of another size comes only when no batch is in progress."""
    with WorkerBatch(3) as outer:
        pool = W._STATE["pool"]
        for x in range(6):
            outer.submit(_square_and_pid, x)
        inner = map_in_workers(_square, range(10), workers=2)
        assert W._STATE["pool"] is pool and W._STATE["size"] == 3
        for x in range(6, 9):  # the outer batch still submits after the nested one
            outer.submit(_square_and_pid, x)
        out = list(outer.results())
    assert inner == [x * x for x in range(10)]
    assert [v for v, _ in out] == [x * x for x in range(9)]
    assert {pid for _, pid in out} - {os.getpid()}  # the work ran in the workers
    assert map_in_workers(_square, range(4), workers=2) == [0, 1, 4, 9]
    assert W._STATE["size"] == 2 and W._STATE["pool"] is not pool  # idle: replaced


def test_the_pool_is_never_shut_down_under_a_batch():
    with WorkerBatch(2) as batch:
        batch.submit(_square, 3)
        with pytest.raises(RuntimeError, match="batch"):
            W.shutdown_workers()
        assert list(batch.results()) == [9]
    W.shutdown_workers()  # now allowed
    assert W._STATE["pool"] is None


def test_a_batch_inside_a_worker_runs_in_that_worker():
    assert map_in_workers(_nested, [3, 4], [2, 2], workers=2) == [5, 14]


def test_a_worker_that_exits_once_is_replaced_and_its_tasks_run_again(tmp_path):
    marker = str(tmp_path / "exited")
    with pytest.warns(WorkersWarning, match="pool of worker processes is replaced") as caught:
        out = map_in_workers(_square_exiting_once, range(8), [marker] * 8, workers=2)
    assert out == [x * x for x in range(8)]
    assert Path(marker).exists()  # a worker did exit
    assert not any("died again" in str(w.message) for w in caught)
    assert map_in_workers(_square_and_pid, [5], workers=2)[0][0] == 25  # a later call works


def test_a_task_that_kills_every_worker_ends_in_this_process_with_the_serial_result():
    with pytest.warns(WorkersWarning) as caught:
        out = map_in_workers(_square_exiting_in_workers, range(6), workers=2)
    assert out == [_square(x) for x in range(6)]
    messages = [str(w.message) for w in caught if issubclass(w.category, WorkersWarning)]
    assert any("replaced" in m for m in messages) and any("died again" in m for m in messages)
    later = map_in_workers(_square_and_pid, range(4), workers=2)  # the pool was replaced
    assert [v for v, _ in later] == [0, 1, 4, 9]
    assert {pid for _, pid in later} - {os.getpid()}


def test_the_ik_works_again_after_a_worker_was_killed_by_the_system(monkeypatch):
    """A worker killed from outside (SIGKILL, as an out-of-memory kill does) breaks the pool;
    the next inverse kinematics in workers replaces it (the old code kept the broken pool and
    every later call raised ``BrokenProcessPool``) and gives the serial solve."""
    import ftjam.kinematics._ik as ik

    rng = np.random.default_rng(4)
    home = ftjam.builtin_manipulator("paper-3rrrs").home_pose
    poses = home + rng.uniform(-1, 1, size=(96, 6)) * [2, 2, 2, 0.005, 0.005, 0.005]
    monkeypatch.setattr(ik, "_IK_BLOCK", 32)  # three blocks
    monkeypatch.setattr(ik, "usable_cpus", lambda: 2)
    serial = ik.solve(ftjam.builtin_manipulator("paper-3rrrs"), poses)  # below the threshold
    monkeypatch.setattr(ik, "PARALLEL_IK_FROM", 50)
    first = ik.solve(ftjam.builtin_manipulator("paper-3rrrs"), poses)
    assert W._STATE["size"] == 2  # the blocks went to the pool
    victims = [p for p in multiprocessing.active_children() if p.is_alive()]
    assert victims
    os.kill(victims[0].pid, signal.SIGKILL)
    victims[0].join(timeout=30)
    time.sleep(0.5)  # the executor notices the dead worker
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WorkersWarning)  # if the break is seen in flight
        again = ik.solve(ftjam.builtin_manipulator("paper-3rrrs"), poses)
    for out in (first, again):
        np.testing.assert_array_equal(out[1], serial[1])
        np.testing.assert_allclose(out[0], serial[0], rtol=0, atol=1e-13)


def test_count_from_environment_reads_a_positive_integer(monkeypatch):
    monkeypatch.setenv("FTJAM_TEST_COUNT", "2_500")
    assert W.count_from_environment("FTJAM_TEST_COUNT", 7) == 2500
    monkeypatch.delenv("FTJAM_TEST_COUNT")
    assert W.count_from_environment("FTJAM_TEST_COUNT", 7) == 7
    for bad in ("0", "-3", "many", "2.5"):
        monkeypatch.setenv("FTJAM_TEST_COUNT", bad)
        with pytest.raises(ValueError, match="FTJAM_TEST_COUNT must be a positive integer"):
            W.count_from_environment("FTJAM_TEST_COUNT", 7)


def test_a_batch_checks_its_workers():
    for bad in (0, -1, 1.5, True, "2"):
        with pytest.raises(ValueError, match="workers must be a positive integer"):
            WorkerBatch(bad)


# -- main scripts that the spawned workers cannot import again (subprocesses) ---------------

#: A user's plain script: the work at module level (2,100 poses: three blocks of the inverse
#: kinematics, which uses the workers from FTJAM_PARALLEL_IK_FROM poses), then a study asked
#: to use two workers. It saves what it computed in the file named by its first argument.
SCRIPT = textwrap.dedent(
    """\
    import sys
    import numpy as np
    import ftjam

    poses = ftjam.builtin_manipulator("paper-3rrrs").sample_poses(2100, seed=3)
    model = ftjam.builtin_manipulator("paper-3rrrs")
    J = model.branch_jacobians(poses)
    study = ftjam.run_study(poses[:30], model=model, locations=model.backup_locations[:3],
                            workers=2)
    r = study.results[0, model.backup_locations[2].name]
    np.savez(sys.argv[1], J=J, s_opt=r.s_opt, f_opt=r.f_opt, workers=study.timing["workers"])
    """
)


def _guarded(script):
    body = textwrap.indent(script.split("import ftjam\n", 1)[1], "    ")
    return (
        script.split("import ftjam\n", 1)[0] + "import ftjam\n\nif __name__ == '__main__':\n" + body
    )


def _run_script(argv, tmp_path, stdin=None):
    env = dict(os.environ, FTJAM_PARALLEL_IK_FROM="2000")
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    out = tmp_path / "out.npz"
    proc = subprocess.run(
        [sys.executable, *argv, str(out)],
        input=stdin,
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env=env,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    return dict(np.load(out)), proc.stderr


@pytest.fixture(scope="module", name="serial")
def serial_fixture():
    """What the script computes, in this process and without workers."""
    poses = ftjam.builtin_manipulator("paper-3rrrs").sample_poses(2100, seed=3)
    model = ftjam.builtin_manipulator("paper-3rrrs")
    J = model.branch_jacobians(poses)
    study = ftjam.run_study(poses[:30], model=model, locations=model.backup_locations[:3])
    r = study.results[0, model.backup_locations[2].name]
    return {"J": J, "s_opt": r.s_opt, "f_opt": r.f_opt}


def _same(got, serial, exact):
    for key in ("J", "s_opt", "f_opt"):
        if exact:
            np.testing.assert_array_equal(got[key], serial[key])
        else:  # a copy of an array in another process may round a last bit otherwise
            np.testing.assert_allclose(got[key], serial[key], rtol=1e-13, atol=1e-15)


def _half_guarded(script):
    """The inverse kinematics at module level, the study under ``if __name__ == "__main__":``
    (the workers would still run the inverse kinematics again when they import it)."""
    head, rest = script.split("study = ", 1)
    return head + "if __name__ == '__main__':\n" + textwrap.indent("study = " + rest, "    ")


@pytest.mark.parametrize("how", ["file", "stdin", "half"])
def test_a_script_the_workers_cannot_import_runs_serially_with_one_warning(how, tmp_path, serial):
    """Without ``if __name__ == "__main__":`` (the old code: multiprocessing's bootstrapping
    error in the workers, then ``BrokenProcessPool``) and piped to ``python -`` (the old code:
    ``BrokenProcessPool``, the workers look for a file ``<stdin>``): the script succeeds in
    this process, warned once, with the serial result."""
    if how == "file":
        (tmp_path / "plain.py").write_text(SCRIPT)
        got, err = _run_script(["plain.py"], tmp_path)
        assert 'outside `if __name__ == "__main__":`' in err
    elif how == "stdin":
        got, err = _run_script(["-"], tmp_path, stdin=SCRIPT)
        assert "standard input" in err
    else:  # the study under the guard, asking for workers after the warning: none
        (tmp_path / "half.py").write_text(_half_guarded(SCRIPT))
        got, err = _run_script(["half.py"], tmp_path)
        assert "from line 7, outside" in err
    assert err.count("WorkersWarning") == 1, err
    assert "To use the worker processes" in err and 'if __name__ == "__main__":' in err
    assert int(got["workers"]) == 1
    _same(got, serial, exact=True)


def test_a_guarded_script_uses_the_workers_and_gives_the_serial_result(tmp_path, serial):
    (tmp_path / "guarded.py").write_text(_guarded(SCRIPT))
    got, err = _run_script(["guarded.py"], tmp_path)
    assert "WorkersWarning" not in err, err
    assert int(got["workers"]) == 2
    _same(got, serial, exact=False)


def test_python_c_uses_the_workers(tmp_path, serial):
    """``python -c`` imports no script in the workers: they are used, without a warning."""
    got, err = _run_script(["-c", SCRIPT], tmp_path)
    assert "WorkersWarning" not in err, err
    assert int(got["workers"]) == 2
    _same(got, serial, exact=False)
