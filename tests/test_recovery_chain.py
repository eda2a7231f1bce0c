"""The reconfigured branch (ftjam.recovery._chain): its forward kinematics, checked independently.

The new chain's product of exponentials against an independent forward kinematics: a SciPy
rotation about the backup's moved line applied to the model's chain.
"""

from __future__ import annotations

import numpy as np
import pytest
from recovery_helpers import MODELS, _jam_case, _location
from scipy.spatial.transform import Rotation

import ftjam
from ftjam.recovery import circle_path, simulate_jam


def _independent_pose(model, sim, k):
    """The new chain's platform pose by the model's chain and a SciPy rotation (not ftjam's PoE).

    With the backup at angle ``phi``, the new chain is the healthy chain at the same readings
    followed by the rotation by ``phi`` about the backup's line, carried by the links before it.
    """
    b, loc = sim.branch, sim.location
    q = sim.joint_values[k, b]
    ch = model.branch_forward_kinematics(b, q)
    link = model.link_index(loc.link)
    home = model.branch_forward_kinematics(b, model.inverse_kinematics(model.home_pose)[b])
    # the backup's line at the home pose (the design pose), moved by the links before it
    a0, A0 = sim.axis, loc.position(model, model.home_pose, b)
    R_l = ch.link_rotations[link] @ home.link_rotations[link].T
    t_l = ch.link_origins[link] - R_l @ home.link_origins[link]
    a, A = R_l @ a0, R_l @ A0 + t_l
    turn = Rotation.from_rotvec(sim.backup_angle[k] * a)
    R = turn.as_matrix() @ ch.R
    P = A + turn.apply(ch.P - A)
    return ftjam.pose_from_platform(R, P)


@pytest.mark.parametrize(
    ("name", "location", "joint"),
    [
        ("paper-3rrrs", "A", 0),
        ("paper-3rrrs", "link1_mid", 2),
        ("paper-3rrrs", "link1_mid", 0),
        ("gough-stewart", "base_out", 2),
        ("6-rus", "crank_mid", 0),
    ],
)
def test_the_new_chain_reproduces_every_followed_pose(name, location, joint):
    model = MODELS[name]
    poses, times = circle_path(model, n=61)
    loc = _location(model, location)
    B, d = _jam_case(model, poses[20], 0, joint, loc)
    axis = B / np.linalg.norm(B)  # the single-case optimum at the jam (eq. 11)
    sim = simulate_jam(
        model, poses, times, branch=0, joint=joint, at=times[20], location=loc, axis=axis
    )
    after = np.flatnonzero(sim.followed & (np.arange(sim.T) >= sim.jam_index))
    assert after.size >= 20, sim.failures()[:3]
    # ftjam's product of exponentials of the new chain
    reached = sim.chain.pose(sim.backup_angle[after], sim.joint_values[after, 0])
    assert np.abs(reached - poses[after]).max() < 1e-9
    # an independent forward kinematics: the model's chain and a SciPy rotation
    for k in after[:: max(1, after.size // 8)]:
        assert np.abs(_independent_pose(model, sim, k) - poses[k]).max() < 1e-9
    # the backup moves (the check above is not about a chain at rest)
    assert np.ptp(sim.backup_angle[after]) > 1e-3
