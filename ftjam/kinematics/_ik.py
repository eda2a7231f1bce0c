r"""The inverse kinematics: Newton's method by continuation from the home pose, batched.

Every branch of every pose is solved at once (:func:`solve`), along the straight path of poses
from the home pose, retried with shorter steps, and its solutions are kept in a small cache of
the model (:func:`remember`); a branch that does not reach a pose, is singular there or reaches
it in another working mode gets an :class:`IKStatus` (the notes of :mod:`ftjam.kinematics`).
The sampler of reachable poses (:func:`sample_reachable`) keeps the solutions it found.

The functions take the :class:`~ftjam.kinematics.ParallelManipulator` whose branches they
solve (its forward kinematics ``_fk``, twist columns ``_jacobian_of``, home chain and cache);
the model's methods call them.

Why a Newton loop of its own and not :func:`scipy.optimize.root`: SciPy solves one system at a
time, and a study solves hundreds of thousands of 6x6 branch problems. Solving the 1,800 branch
problems of 300 Gough-Stewart poses one by one with ``scipy.optimize.root`` (``hybr``, with
the exact Jacobian, 29,493 evaluations of one problem each) took about 300 times as long as
:func:`solve` does for all of them at once, for solutions that agree to 3e-16; the loop here
is the batched form of the same Newton step.
"""

from __future__ import annotations

import enum

import numpy as np
from scipy.spatial.transform import Rotation

from ..checks import TOL
from ..screws import unit_free_jacobian
from ..workers import count_from_environment, map_in_workers, usable_cpus
from ._forward import _as_poses, platform_rotation

__all__ = [
    "IK_RESIDUAL",
    "MAX_NEWTON_STEP",
    "SINGULAR_RCOND",
    "branch_singular",
    "pose_error",
    "IKStatus",
    "REASONS",
    "STEP_ANGLE",
    "STEP_LENGTH",
    "DRAWS_PER_REACHABLE",
    "sample_reachable",
]

#: Newton's method stops when the unit-free pose error (:func:`pose_error`: radians, and the
#: platform point's error in units of the model's ``length_scale``; largest component) is
#: below this.
IK_RESIDUAL = 1e-11
#: A branch is singular when ``sigma_min / sigma_max`` of its unit-free Jacobian
#: (:func:`ftjam.screws.unit_free_jacobian` with the model's ``length_scale``) is at most this.
SINGULAR_RCOND = float(np.sqrt(TOL))
#: Largest change of a pose angle, degrees, per continuation step of the inverse kinematics.
STEP_ANGLE = 10.0
#: Largest move of the platform point per continuation step, as a fraction of the size.
STEP_LENGTH = 0.1

_MID_RESIDUAL = 1e-7  # intermediate continuation steps (the unit-free error, as IK_RESIDUAL)
#: Largest change of a unit-free joint value per Newton step: radians, or ``length_scale``
#: for a prismatic joint (the model's IK and the recovery's new chain).
MAX_NEWTON_STEP = 0.5
_MID_ITERATIONS = 10
_FINAL_ITERATIONS = 30
_MAX_STEPS = 64
_CACHE_SIZE = 8


class IKStatus(enum.IntEnum):
    """The status of a branch at a pose after the inverse kinematics (stored as ``int8``).

    Attributes
    ----------
    OK
        Solved: the branch reaches the pose from home, nonsingular, in its working mode.
    UNREACHABLE
        Newton's method finds no configuration of the branch on the path from the home pose.
    SINGULAR
        The branch Jacobian at the solution, made unit-free by the model's length scale,
        has ``sigma_min <= SINGULAR_RCOND sigma_max``.
    OTHER_MODE
        The branch Jacobian's determinant changed sign on the path: another working mode.
    """

    OK = 0
    UNREACHABLE = 1
    SINGULAR = 2
    OTHER_MODE = 3


#: Poses solved together by the inverse kinematics: a block's arrays stay in the processor
#: cache (measured on the Gough-Stewart platform: a third faster than one block of 16,384
#: poses). Speed only.
_IK_BLOCK = 1024

#: Poses from which :func:`solve` spreads its blocks over the shared worker processes
#: (:mod:`ftjam.workers`); below it, starting them costs more than they save. Speed only: the
#: blocks are the same either way. The environment variable ``FTJAM_PARALLEL_IK_FROM`` sets
#: it (read on import; :mod:`ftjam.workers`).
PARALLEL_IK_FROM = count_from_environment("FTJAM_PARALLEL_IK_FROM", 20_000)

#: The text of each status code of a branch at a pose but :attr:`IKStatus.OK`.
REASONS = {
    IKStatus.UNREACHABLE: "unreachable: Newton's method finds no configuration of the branch "
    "on the path of poses from the home pose",
    IKStatus.SINGULAR: "singular: the branch Jacobian has no inverse "
    "(sigma_min <= sqrt(TOL) sigma_max, unit-free)",
    IKStatus.OTHER_MODE: "another working mode: the branch Jacobian's determinant changed sign "
    "on the path from the home pose (the branch crossed a singularity)",
}


def _rotation_error(R_target, R):
    """Rotation vector of ``R_target R^T`` (world frame), (..., 3), for every angle up to pi.

    SciPy's :meth:`~scipy.spatial.transform.Rotation.as_rotvec`: a turn by exactly pi has a
    rotation vector of length pi (the skew part of ``R_target R^T`` vanishes there, so a formula
    built on it alone would call the error zero and let Newton's method accept a platform turned
    by 180 degrees).
    """
    E = R_target @ np.swapaxes(R, -1, -2)
    flat = E.reshape(-1, 3, 3)
    if flat.shape[0] == 0:
        return np.zeros(E.shape[:-1])
    return Rotation.from_matrix(flat).as_rotvec().reshape(E.shape[:-1])


def branch_singular(J):
    r"""Whether unit-free branch Jacobians are singular: the inverse kinematics' test.

    .. math::

        \sigma_{\min}(\tilde J) \le \mathrm{SINGULAR\_RCOND}\;\sigma_{\max}(\tilde J)

    on ``J~ = D_t J D_q`` (:func:`ftjam.screws.unit_free_jacobian` with the model's
    ``length_scale``), so that the same branch in millimetres is singular where it is in metres.
    The model's inverse kinematics and the jam simulation's new chain decide with it.

    Parameters
    ----------
    J : array_like, shape (..., n, n)
        Unit-free branch Jacobians.

    Returns
    -------
    bool or numpy.ndarray of bool, shape (...)

    Examples
    --------
    >>> bool(branch_singular(np.eye(6))), bool(branch_singular(np.diag([1.0] * 5 + [1e-6])))
    (False, True)
    """
    s = np.linalg.svd(np.asarray(J, dtype=float), compute_uv=False)
    return s[..., -1] <= SINGULAR_RCOND * s[..., 0]


def pose_error(R_target, P_target, R, P, length):
    r"""The unit-free pose error ``[e_R; (P_t - P) / L]``, (..., 6), that Newton's method zeroes.

    .. math::

        \mathbf{e} = \begin{bmatrix} \operatorname{rotvec}(R_t R^{T}) \\
        (P_t - P) / L \end{bmatrix}

    The rotation error in radians and the platform point's error in lengths ``L`` (the model's
    ``length_scale``): a pure number, unchanged when every length is multiplied by a factor,
    so the stop ``max |e| < IK_RESIDUAL`` is the same in metres and in millimetres.

    Parameters
    ----------
    R_target, R : numpy.ndarray, shape (..., 3, 3)
    P_target, P : numpy.ndarray, shape (..., 3)
    length : float
        ``L``.

    Returns
    -------
    numpy.ndarray, shape (..., 6)

    Examples
    --------
    >>> e = pose_error(np.eye(3), np.array([0, 0, 0.5]), np.eye(3), np.array([0, 0, 0.4]), 0.2)
    >>> np.round(e, 12) + 0.0  # 0.1 m short of the target, in platform radii of 0.2 m
    array([0. , 0. , 0. , 0. , 0. , 0.5])
    """
    return np.concatenate([_rotation_error(R_target, R), (P_target - P) / length], axis=-1)


def solve(model, poses):
    """Joint values from home ``theta`` (M, nb, 6) and status (M, nb) of a batch (M, 6)."""
    key = poses.tobytes()
    if key in model._cache:
        model._cache.move_to_end(key)
        return model._cache[key]
    blocks = [poses[m0 : m0 + _IK_BLOCK] for m0 in range(0, len(poses), _IK_BLOCK)]
    workers = min(usable_cpus(), len(blocks)) if len(poses) >= PARALLEL_IK_FROM else 1
    # the blocks are independent: the same function on the same blocks in worker processes
    # (a batch of the one pool of ftjam.workers, also when a study's batch is in progress)
    parts = map_in_workers(solve_block, [model] * len(blocks), blocks, workers=workers)
    theta = np.concatenate([t for t, _ in parts]) if parts else np.zeros((0, model.n_branches, 6))
    status = (
        np.concatenate([s for _, s in parts])
        if parts
        else np.zeros((0, model.n_branches), dtype=np.int8)
    )
    remember(model, poses, theta, status)
    return theta, status


def solve_block(model, poses):
    """:func:`solve` on one block of poses, uncached."""
    theta, status, J = continuation(model, poses, 1.0)
    # a branch that fails on the path may only have taken too long a step: retry it with
    # steps four times shorter (each failure is reported if the retry fails too)
    again = np.flatnonzero((status != IKStatus.OK).any(axis=1))
    if again.size:
        th2, st2, J2 = continuation(model, poses[again], 0.25)
        better = (status[again] != IKStatus.OK) & (st2 == IKStatus.OK)
        sub_t, sub_s, sub_J = theta[again], status[again], J[again]
        sub_t[better], sub_s[better], sub_J[better] = th2[better], IKStatus.OK, J2[better]
        theta[again], status[again], J[again] = sub_t, sub_s, sub_J
    ok = status == IKStatus.OK
    if ok.any():
        J = J[ok]  # unit-free, at the solution before its last Newton step: the same to ~1e-11
        # |det J| = prod sigma <= sigma_min sigma_max^5, so |det J| / |J|_F^6 bounds
        # sigma_min / sigma_max from below: only the others need their singular values
        bound = np.abs(np.linalg.det(J)) / np.einsum("nij,nij->n", J, J) ** 3
        singular = np.zeros(J.shape[0], dtype=bool)
        check = np.flatnonzero(bound <= SINGULAR_RCOND)
        if check.size:
            singular[check] = branch_singular(J[check])
        sub = status[ok]
        sub[singular] = IKStatus.SINGULAR
        status[ok] = sub
    return theta, status


def remember(model, poses, theta, status):
    """Keep the solution ``(theta, status)`` of the batch ``poses`` (read-only) for reuse."""
    theta.setflags(write=False)
    status.setflags(write=False)
    model._cache[poses.tobytes()] = (theta, status)
    if len(model._cache) > _CACHE_SIZE:
        model._cache.popitem(last=False)


def continuation(model, poses, scale):
    """Newton's method along the path of poses from home, steps ``scale`` times the default."""
    M, nb = poses.shape[0], model.n_branches
    delta = poses - model.home_pose
    steps = np.maximum(
        np.abs(delta[:, :3]).max(axis=1) / (scale * STEP_ANGLE),
        np.linalg.norm(delta[:, 3:], axis=1) / (scale * STEP_LENGTH * model.size),
    )
    steps = np.clip(np.ceil(steps - 1e-12), 1, _MAX_STEPS / scale).astype(int)
    theta = np.zeros((M, nb, 6))
    status = np.full((M, nb), IKStatus.OK, dtype=np.int8)
    J = np.zeros((M, nb, 6, 6))  # the unit-free Jacobian at the last solution of each problem
    sign = np.broadcast_to(model._home_sign, (M, nb))
    for s in range(1, int(steps.max()) + 1):
        moving = s <= steps
        frac = np.minimum(s / steps, 1.0)
        final = s == steps
        work = moving[:, None] & (status == IKStatus.OK)
        m_idx, b_idx = np.nonzero(work)
        if m_idx.size == 0:
            continue
        rows = np.flatnonzero(work.any(axis=1))
        target = model.home_pose + frac[rows, None] * delta[rows]
        where = np.empty(M, dtype=int)
        where[rows] = np.arange(rows.size)
        R_t = platform_rotation(*target[:, :3].T)[where[m_idx]]
        p_t = target[where[m_idx], 3:]
        tol = np.where(final[m_idx], IK_RESIDUAL, _MID_RESIDUAL)
        n_it = _FINAL_ITERATIONS if final[m_idx].any() else _MID_ITERATIONS
        th, st, det_sign, Jc = newton(model, theta[m_idx, b_idx], b_idx, R_t, p_t, tol, n_it)
        st[(st == IKStatus.OK) & (det_sign != sign[m_idx, b_idx])] = IKStatus.OTHER_MODE
        theta[m_idx, b_idx] = th
        status[m_idx, b_idx] = st
        J[m_idx, b_idx] = Jc
    return theta, status, J


def newton(model, theta, b_idx, R_t, p_t, tol, n_it):
    r"""Newton's method on flat branch problems: theta (n, 6) of branches ``b_idx``.

    In unit-free variables: with the model's length ``L``, the error :func:`pose_error` ``e``
    and the unit-free Jacobian ``J~ = D_t J D_q`` (:func:`ftjam.screws.unit_free_jacobian`),
    the step is

    .. math::

        \Delta\tilde\theta = \tilde J^{-1}\mathbf{e},\qquad
        \Delta\theta = D_q\,\Delta\tilde\theta

    (a prismatic value moves by ``L`` times its unit-free step), at most
    :data:`MAX_NEWTON_STEP` in every unit-free component. Every quantity is unchanged
    (prismatic values scaled) when the model's lengths are multiplied by a factor. Returns the
    values, the status, the sign of ``det J~`` (that of ``det J``) and ``J~`` at each converged
    problem.
    """
    theta = theta.copy()
    L = model.length_scale
    col = np.where(model._prismatic[b_idx], L, 1.0)  # D_q of each problem, (n, 6)
    n = theta.shape[0]
    status = np.full(n, IKStatus.UNREACHABLE, dtype=np.int8)  # until converged
    det_sign = np.zeros(n)
    J_conv = np.zeros((n, 6, 6))
    todo = np.arange(n)
    for it in range(n_it + 1):
        if it == 0 and not theta.any():  # all at home: the home chain is known
            fk = model._home_fk.take(b_idx)
        else:
            fk = model._fk(theta[todo], b_idx[todo], links=False)
        err = pose_error(R_t[todo], p_t[todo], fk.R, fk.P, L)
        res = np.abs(err).max(axis=-1)
        J = model._jacobian_of(fk, b_idx=b_idx[todo])
        J = unit_free_jacobian(J, L, model._prismatic[b_idx[todo]])
        done = res < tol[todo]
        if done.any():
            status[todo[done]] = IKStatus.OK
            det_sign[todo[done]] = np.sign(np.linalg.det(J[done]))
            J_conv[todo[done]] = J[done]
        finite = np.isfinite(res)
        todo, J, err, done = todo[finite], J[finite], err[finite], done[finite]
        if todo.size == 0:
            break
        try:
            step = np.linalg.solve(J, err[..., None])[..., 0]
        except np.linalg.LinAlgError:
            step = np.einsum("nij,nj->ni", np.linalg.pinv(J), err)
        big = np.abs(step).max(axis=-1, keepdims=True)
        step = step * np.minimum(1.0, MAX_NEWTON_STEP / np.maximum(big, 1e-300))
        theta[todo] += step * col[todo]  # a converged problem takes one more step: it squares
        todo = todo[~done]
        if todo.size == 0:
            break
    return theta, status, det_sign, J_conv


def checked(model, pose):
    """Solve and raise on the first unreachable pose or singular branch."""
    poses, single = _as_poses(pose)
    theta, status = solve(model, poses)
    bad = np.argwhere(status != IKStatus.OK)
    if bad.size:
        m, i = (int(x) for x in bad[0])
        where = "" if single else f"pose {m} of the batch: "
        raise ValueError(
            f"{where}branch {i} (1-based: {i + 1}) of {model.name} is "
            f"{REASONS[status[m, i]]} at pose {np.round(poses[m], 6).tolist()}"
        )
    return poses, single, theta


#: The sampler gives up when fewer than one drawn pose in this many is reachable.
DRAWS_PER_REACHABLE = 1000


def sample_reachable(model, low, high, n, seed=0):
    """The first ``n`` reachable poses of a seeded uniform stream over a box, (n, 6).

    Poses are drawn from ``np.random.default_rng(seed).uniform(low, high)`` in batches; a pose
    is kept when every branch reaches it without a singularity (``model.reachable``). The
    stream does not depend on the batch sizes, so the poses kept are the same whatever they
    are, and a smaller ``n`` gives a prefix. The sampler gives up as soon as fewer than one
    pose in :data:`DRAWS_PER_REACHABLE` has been reachable: after 1,000 unreachable poses when
    none is, in about a second, not after ten thousand.

    Parameters
    ----------
    model : ParallelManipulator
        The manipulator whose reachability decides.
    low, high : array_like, shape (6,)
        Corners of the box (degrees, metres).
    n : int
        Number of poses wanted (at least 1).
    seed : int, optional
        Seed of the stream.

    Returns
    -------
    numpy.ndarray, shape (n, 6)

    Raises
    ------
    ValueError
        If fewer than one pose in :data:`DRAWS_PER_REACHABLE` of the box is reachable.
    """
    rng = np.random.default_rng(seed)
    kept, solved, n_kept, drawn = [], [], 0, 0
    while n_kept < n:
        allowed = DRAWS_PER_REACHABLE * (n_kept + 1) - drawn
        if allowed <= 0:
            raise ValueError(
                f"workspace: only {n_kept} of {drawn} sampled poses of {model.name} are "
                "reachable; choose a box closer to its home pose"
            )
        rate = 1.0 if drawn == 0 else max(n_kept / drawn, 1.0 / DRAWS_PER_REACHABLE)
        # a batch a little larger than what the acceptance so far says is missing saves
        # inverse kinematics; never more than the rule above allows before giving up
        batch = min(max(64, int((n - n_kept) / rate * 9 / 8) + 16), allowed)
        poses = rng.uniform(low, high, size=(batch, 6))
        drawn += batch
        ok = model.reachable(poses)
        theta = model._solve(poses)[0]  # the solution reachable() found (cached)
        kept.append(poses[ok])
        solved.append(theta[ok])
        n_kept += int(ok.sum())
    poses = np.concatenate(kept)[:n]
    # the solutions of the kept poses, remembered for the study's Jacobians: the inverse
    # kinematics of a pose runs once (it is most of a large study's time)
    model._remember(
        poses,
        np.concatenate(solved)[:n],
        np.zeros(poses.shape[:1] + theta.shape[1:2], dtype=np.int8),
    )
    return poses
