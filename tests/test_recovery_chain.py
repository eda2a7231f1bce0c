"""The reconfigured branch (ftjam.recovery._chain): its forward kinematics, checked independently.

The new chain's product of exponentials against an independent forward kinematics: a SciPy
rotation about the backup's moved line applied to the model's chain.
"""

from __future__ import annotations

import numpy as np
import pytest
from recovery_helpers import MODELS, _jam_case, _location, independent_pose

from ftjam.recovery import circle_path, simulate_jam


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
    assert after.size >= 10, sim.failures()[:3]
    # ftjam's product of exponentials of the new chain
    reached = sim.chain.pose(sim.backup_angle[after], sim.joint_values[after, 0])
    assert np.abs(reached - poses[after]).max() < 1e-9
    # an independent forward kinematics: the model's chain and a SciPy rotation
    for k in after[:: max(1, after.size // 8)]:
        assert np.abs(independent_pose(model, sim, k) - poses[k]).max() < 1e-9
    # the backup moves (the check above is not about a chain at rest)
    assert np.ptp(sim.backup_angle[after]) > 1e-3


@pytest.mark.parametrize("location", ["slide", "rod_slide"])
def test_a_prismatic_backup_is_a_slider_along_its_design_direction(location):
    """A slider (``type = "P"``) on the base or on the moving rod: its screw is ``[0; a]``, its
    value a displacement in metres; translating the healthy chain by it along the axis (the
    model's forward kinematics) reaches every followed pose."""
    model = MODELS["hexaglide-6pus"]
    poses, times = circle_path(model, n=41)
    loc = _location(model, location)
    B, d = _jam_case(model, poses[12], 0, 0, loc)
    axis = B / np.linalg.norm(B)
    sim = simulate_jam(
        model, poses, times, branch=0, joint=0, at=times[12], location=loc, axis=axis
    )
    chain = sim.chain
    assert chain.backup_type == "P" and sim.backup_type == "P"
    r = chain.backup_position
    assert chain.prismatic[r]
    J0 = chain.jacobian(0.0, chain.q_jam)
    np.testing.assert_allclose(J0[:, r], np.r_[np.zeros(3), chain.axes[r]], atol=1e-15)
    after = np.flatnonzero(sim.followed & (np.arange(sim.T) >= sim.jam_index))
    assert after.size == sim.T - sim.jam_index, sim.failures()[:3]
    assert np.ptp(sim.backup_value[after]) > 1e-4  # it slides
    for k in after[::4]:
        assert np.abs(independent_pose(model, sim, k) - poses[k]).max() < 1e-9
    assert sim.backup_units == ("m", "m/s", "N") and sim.unit == "1"
    with pytest.raises(ValueError, match="backup_angle: the backup is prismatic"):
        _ = sim.backup_angle
