"""The instants a jam along a path cannot follow, and their reasons (ftjam.recovery._status).

Each status is provoked on purpose and checked against an independent computation.
"""

from __future__ import annotations

import numpy as np
import pytest
from recovery_helpers import MODELS, _jam_case, _location

from ftjam.recovery import REASONS, ReconfiguredBranch, RecoveryStatus, circle_path, simulate_jam
from ftjam.study import study_location


def test_an_axis_with_f_zero_is_a_singular_reconfiguration_not_solved():
    model = MODELS["paper-3rrrs"]
    poses, times = circle_path(model, n=21)
    B, _ = _jam_case(model, poses[5], 0, 0, _location(model, "A"))
    axis = np.cross(B, [0.3, 0.2, 0.9])  # orthogonal to B: f = |B a| / d = 0
    sim = simulate_jam(model, poses, times, branch=0, joint=0, at=times[5], location="A", axis=axis)
    assert abs(sim.jam_ratio) < 1e-12
    after = np.arange(sim.T) >= 5
    assert np.all(sim.status[after] == RecoveryStatus.SINGULAR_RECONFIGURATION)
    assert np.all(sim.status[~after] == RecoveryStatus.HEALTHY)
    assert not sim.followed[after].any() and sim.followed[~after].all()
    assert np.isnan(sim.det_ratio[after]).all() and np.isnan(sim.backup_angle[after]).all()
    assert "singular reconfiguration" in sim.reason(5) and "f = 0" in sim.reason(5)
    assert sim.reason(4) == ""
    # the other branches still have the healthy values; the jammed one has none after the jam
    assert np.isnan(sim.joint_values[after, 0]).all()
    assert np.isfinite(sim.joint_values[:, 1:]).all()


def test_a_location_on_the_line_of_the_leg_force_cannot_restore_the_jam():
    model = MODELS["gough-stewart"]
    poses, times = circle_path(model, n=11)
    with pytest.raises(ValueError, match="location 'A': no axis can help there") as err:
        simulate_jam(model, poses, times, branch=0, joint=2, at=5.0, location="A")
    # it says why and names the locations that can help (those where some B is nonzero)
    assert "the line of the constraint force of every case passes through its point" in str(
        err.value
    )
    assert "the locations of branch 0 that can: ['base_out']" in str(err.value)
    sim = simulate_jam(
        model, poses, times, branch=0, joint=2, at=5.0, location="A", axis=[0.0, 0.0, 1.0]
    )
    assert sim.status[sim.jam_index] == RecoveryStatus.SINGULAR_RECONFIGURATION


def test_an_instant_the_new_chain_cannot_reach_is_reported_with_its_reason():
    model = MODELS["paper-3rrrs"]
    poses, times = circle_path(model, n=101, fraction=1.0)
    axis = [-0.791, 0.549, 0.271]  # a poor axis: the new chain runs out of reach
    sim = simulate_jam(model, poses, times, branch=0, joint=0, at=5.0, location="A", axis=axis)
    lost = [k for k, _, s, _ in sim.failures() if s == RecoveryStatus.UNREACHABLE]
    assert lost and lost[0] > sim.jam_index
    first = lost[0]
    assert sim.reason(first).startswith("unreachable")
    assert np.isnan(sim.det_ratio[first]) and np.isnan(sim.active_rates[first]).all()
    # it did follow up to there, and its own Jacobian was nearing a singularity on the way
    assert sim.followed[sim.jam_index : first].all()
    last = first - 1

    def cond(k):
        return np.linalg.cond(sim.chain.jacobian(sim.backup_angle[k], sim.joint_values[k, 0]))

    assert cond(last) > 3 * cond(sim.jam_index)
    # from the last configuration followed, no continuation reaches the pose
    th = sim.chain.theta(sim.backup_angle[last], sim.joint_values[last, 0])
    assert sim.chain.follow(th, poses[last], poses[first]) is None


def _rows_in_service(model, sim, pose, J_new):
    """``J_a^{-1}`` of the manipulator in service, stacked here from the branch inverses."""
    inv = [np.linalg.inv(J) for J in model.branch_jacobians(pose)]
    inv[sim.branch] = None
    inv_new = np.linalg.inv(J_new)
    rows = []
    for i, act in enumerate(model.active):
        for j in act:
            if i != sim.branch:
                rows.append(inv[i][j])
            else:
                rows.append(inv_new[sim.chain.order.index(-1 if j == sim.joint else j)])
    return np.array(rows)


def test_crossing_an_actuation_singularity_is_reported():
    """The paper's s_opt over a path at A, and a jam of joint 3: J_a in service flips sign."""
    model = MODELS["paper-3rrrs"]
    poses, times = circle_path(model, n=200, fraction=0.3)
    location_A = {loc.name: loc for loc in model.backup_locations}["A"]
    paper_axis = study_location(model, poses, 0, location_A).combined.paper_s_opt
    sim = simulate_jam(
        model, poses, times, branch=0, joint=2, at=5.0, location="A", axis=paper_axis
    )
    crossed = [k for k, _, s, _ in sim.failures() if s == RecoveryStatus.ACTUATION_SINGULAR]
    assert crossed and crossed[0] > sim.jam_index
    first = crossed[0]
    assert "crossed an actuation singularity" in sim.reason(first)
    assert sim.followed[:first].all()
    # an independent computation at the first such instant: continue the new chain there and
    # stack J_a^-1 from the branch inverses; its determinant has the other sign than at the jam
    last = first - 1
    th = sim.chain.theta(sim.backup_angle[last], sim.joint_values[last, 0])
    th_new, J_new = sim.chain.follow(th, poses[last], poses[first])
    J_jam = sim.chain.kinematics(np.zeros((1, 6))).J[0]
    sign_jam = np.sign(np.linalg.det(_rows_in_service(model, sim, sim.jam_pose, J_jam)))
    J_new = sim.chain.kinematics(th_new[None]).J[0]
    assert np.sign(np.linalg.det(_rows_in_service(model, sim, poses[first], J_new))) != sign_jam
    J_last = sim.chain.jacobian(sim.backup_angle[last], sim.joint_values[last, 0])
    assert np.sign(np.linalg.det(_rows_in_service(model, sim, poses[last], J_last))) == sign_jam
    # det_ratio by itself grows before the crossing: a large ratio, not a good one
    assert sim.det_ratio[last] > 10 * sim.det_ratio[sim.jam_index]
    assert sim.condition[last] > 100 * sim.condition[sim.jam_index]


def _flipped(k, make):
    """A stand-in for ``ReconfiguredBranch.follow_steps`` whose last Jacobian is ``make(J)``
    from call ``k`` on."""
    follow, calls = ReconfiguredBranch.follow_steps, []

    def fake(chain, theta, start, pose):
        calls.append(1)
        targets, th, J = follow(chain, theta, start, pose)
        if len(calls) > k:
            J = J.copy()
            J[-1] = make(J[-1])
        return targets, th, J

    return fake


@pytest.mark.parametrize(
    ("make", "status"),
    [
        (lambda J: J * np.r_[-1, 1, 1, 1, 1, 1], RecoveryStatus.WORKING_MODE),
        (lambda J: np.column_stack([J[:, :5], J[:, 0]]), RecoveryStatus.SINGULAR),
    ],
    ids=["working-mode", "singular"],
)
def test_a_sign_change_or_a_singular_chain_is_reported_not_followed(monkeypatch, make, status):
    model = MODELS["6-rus"]
    poses, times = circle_path(model, n=21)
    monkeypatch.setattr(ReconfiguredBranch, "follow_steps", _flipped(4, make))
    sim = simulate_jam(model, poses, times, branch=0, joint=0, at=times[10], location="A")
    k = sim.jam_index
    assert np.all(sim.status[k : k + 4] == RecoveryStatus.FOLLOWED)
    assert np.all(sim.status[k + 4 :] == status)
    assert sim.reason(k + 4) == REASONS[status] and not sim.followed[k + 4 :].any()
