r"""The model's Jacobians and link frames: eqs. (1), (6) and (9) on one pose or a batch.

The functions take the :class:`~ftjam.kinematics.ParallelManipulator` whose branches they
differentiate, with the joint values of its inverse kinematics (``_ik``); the model's methods
(:meth:`~ftjam.kinematics.ParallelManipulator.branch_jacobians`,
:meth:`~ftjam.kinematics.ParallelManipulator.parallel_jacobian`,
:meth:`~ftjam.kinematics.ParallelManipulator.link_frame`) validate the arguments, call them and
document them.
"""

from __future__ import annotations

import numpy as np

from ..jacobians import actuation_singular, branch_jacobian
from ..jacobians import parallel_jacobian as _core_parallel_jacobian
from ..screws import point_in_frame, unit_free_jacobian

__all__ = ["branch_jacobians", "parallel_jacobian", "link_frame"]


def branch_jacobians(model, poses, single, theta):
    """The branch Jacobians of eq. (1) at solved poses: (nb, 6, 6) or (M, nb, 6, 6)."""
    fk = model._fk(theta, links=False)  # the twists need no link frames
    if single and not model._prismatic.any():
        return np.stack(
            [
                branch_jacobian(fk.axes[0, i], fk.points[0, i], poses[0, 3:])
                for i in range(model.n_branches)
            ]
        )
    J = model._jacobian_of(fk, np.broadcast_to(poses[:, None, 3:], fk.P.shape))
    return J[0] if single else J


def parallel_jacobian(model, Js):
    """``J_a`` of eq. (6) from the branch Jacobians ``Js``, its singularity decided unit-free."""
    L = model.length_scale
    Ju = unit_free_jacobian(Js, L, model._prismatic)
    if Js.ndim == 3:
        Ja = _core_parallel_jacobian(list(Ju), model.active)
    else:
        inv = np.linalg.inv(Ju)
        rows = np.concatenate([inv[:, i, list(act), :] for i, act in enumerate(model.active)], 1)
        bad = np.flatnonzero(actuation_singular(rows))
        if bad.size:
            raise ValueError(
                f"pose {int(bad[0])} of the batch: the stacked active rows (J_a^-1) are "
                "singular (an actuation singularity)"
            )
        Ja = np.linalg.inv(rows)
    return (
        Ja * np.array([1.0, 1.0, 1.0, L, L, L])[:, None] / np.where(model._active_prismatic, L, 1.0)
    )


def link_frame(model, k, link, branch, single, theta):
    """Origin and rotation of link ``k`` (named ``link`` if a string) of one branch."""
    # forward kinematics of this branch only (row by row the same products as chains())
    fk = model._fk(theta[:, branch], np.full(theta.shape[0], branch))
    origin, R = fk.link_t[:, k], fk.link_R[:, k]
    if isinstance(link, str):
        _, o0, F0 = model.link_frames[link]
        origin = point_in_frame(R, origin, o0[branch])
        R = R @ F0[branch]
    return (origin[0], R[0]) if single else (origin, R)
