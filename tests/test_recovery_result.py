"""The result of a jam along a path (ftjam.recovery._result): torques, summary, drawing."""

from __future__ import annotations

import numpy as np
import pytest
from recovery_helpers import MODELS, _location

import ftjam
from ftjam.recovery import JamSimulation, circle_path, simulate_jam


@pytest.mark.parametrize(("name", "joint"), [("paper-3rrrs", 0), ("paper-3rrrs", 2)])
def test_torques_the_backup_carries_f_times_the_jammed_share_plus_the_coupling(name, joint):
    model = MODELS[name]
    poses, times = circle_path(model, n=21)
    sim = simulate_jam(model, poses, times, branch=0, joint=joint, at=times[6], location="A")
    k = sim.jam_index
    w = np.array([0.5, -1.0, 0.2, 3.0, 1.0, -20.0])  # moment about P, then force
    before = sim.active_torques(w, healthy=True)[k]
    after = sim.active_torques(w)[k]
    other = [j for j in model.active[0] if j != joint][0]
    s_j, s_l = sim.slot, model.active[0].index(other)
    J = model.branch_jacobians(poses[k])[0]
    c_r = ftjam.revolute_column(sim.backup_axes[k], poses[k, 3:] - sim.backup_points[k])
    alpha = np.linalg.inv(J)[other] @ c_r
    assert after[s_j] == pytest.approx(sim.jam_ratio * before[s_j] + alpha * before[s_l])
    np.testing.assert_allclose(np.delete(after, s_j), np.delete(before, s_j), atol=1e-9)
    # virtual power: tau . qdot_a = w . xdot in service and before
    for tau, qd in ((after, sim.active_rates[k]), (before, sim.healthy_active_rates[k])):
        assert tau @ qd == pytest.approx(w @ sim.twists[k])


def test_torques_of_a_single_active_branch_are_f_times():
    model = MODELS["gough-stewart"]
    poses, times = circle_path(model, n=21)
    sim = simulate_jam(model, poses, times, branch=3, joint=2, at=times[8], location="base_out")
    w = np.array([1.0, 2.0, -0.5, 10.0, -5.0, -300.0])
    k = sim.jam_index
    tau_h, tau = sim.active_torques(w, healthy=True), sim.active_torques(w)
    assert tau[k, sim.slot] == pytest.approx(sim.jam_ratio * tau_h[k, sim.slot])
    with pytest.raises(ValueError, match=r"wrench must have shape \(6,\) or \(21, 6\)"):
        sim.active_torques(np.ones(5))


def test_to_dict_is_json_ready_and_rounded():
    import json

    model = MODELS["6-rus"]
    poses, times = circle_path(model, n=11)
    sim = simulate_jam(model, poses, times, branch=0, joint=0, at=5.0, location="A")
    out = sim.to_dict()
    assert json.loads(json.dumps(out)) == out
    assert out["instants"] == 11 and out["jam_index"] == 5 and out["not_followed"] == []
    assert out["status"][:5] == ["healthy"] * 5 and out["status"][5] == "followed"
    assert all(round(x, 6) == x for x in out["det_ratio"])
    assert isinstance(sim, JamSimulation) and sim.T == 11


def test_branch_polylines_draw_the_backup_on_its_link():
    model = MODELS["paper-3rrrs"]
    poses, times = circle_path(model, n=11)
    sim = simulate_jam(model, poses, times, branch=0, joint=0, at=5.0, location="link1_mid")
    lines = sim.branch_polylines()
    assert [ln.shape for ln in lines] == [(11, 9, 3), (11, 8, 3), (11, 8, 3)]
    k = model.link_index(_location(model, "link1_mid").link)
    np.testing.assert_allclose(lines[0][:, 1 + k], sim.backup_points)
    # the platform end of every branch is its platform corner
    corners = model.platform_points(poses)
    for i, ln in enumerate(lines):
        np.testing.assert_allclose(ln[:, -1], corners[:, i], atol=1e-12)
