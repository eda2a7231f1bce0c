"""Actuation singularities between instants (ftjam.recovery._crossing): following stops at the
first one, wherever it lies, and a crossing that comes back is still reported.

Checked against an independent continuation of the new chain (its stacked rows computed here)
and against a measure known in closed form.
"""

from __future__ import annotations

import numpy as np
import pytest
from recovery_helpers import MODELS

from ftjam.checks import TOL
from ftjam.recovery import RecoveryStatus, circle_path, simulate_jam
from ftjam.recovery._crossing import ServiceRows, crossed
from ftjam.study import study_location


def _rows_in_service(model, sim, pose, J_new):
    """``J_a^{-1}`` of the manipulator in service, stacked here from the branch inverses."""
    inv = [np.linalg.inv(J) for J in model.branch_jacobians(pose)]
    inv_new = np.linalg.inv(J_new)
    rows = []
    for i, act in enumerate(model.active):
        for j in act:
            if i != sim.branch:
                rows.append(inv[i][j])
            else:
                rows.append(inv_new[sim.chain.order.index(-1 if j == sim.joint else j)])
    return np.array(rows)


@pytest.fixture(scope="module")
def there_and_back():
    """The paper's s_opt at A and a jam of joint 3 at t = 5 s: the path crosses an actuation
    singularity and, later, crosses back."""
    model = MODELS["paper-3rrrs"]
    poses, times = circle_path(model, n=201, fraction=0.3)
    loc = model.backup_locations[0]
    axis = study_location(model, poses, 0, loc).combined.paper_s_opt
    sim = simulate_jam(model, poses, times, branch=0, joint=2, at=5.0, location="A", axis=axis)
    return model, poses, sim


def test_following_stops_at_the_first_crossing_even_when_the_path_crosses_back(there_and_back):
    model, poses, sim = there_and_back
    first = sim.stopped_at
    assert first is not None and first > sim.jam_index
    assert sim.followed[:first].all()
    assert np.all(sim.status[first:] == RecoveryStatus.ACTUATION_SINGULAR)
    assert np.isnan(sim.det_ratio[first:]).all() and np.isnan(sim.active_rates[first:]).all()
    assert "stops following at the first" in sim.reason(sim.T - 1)
    # an independent continuation beyond the stop: det J_a^-1 in service changes sign at the
    # crossing and takes the jam's sign again later (a comparison of signs would resume there)
    chain = sim.chain
    J_jam = chain.kinematics(np.zeros((1, 6))).J[0]
    sign_jam = np.sign(np.linalg.det(_rows_in_service(model, sim, sim.jam_pose, J_jam)))
    th = chain.theta(sim.backup_angle[first - 1], sim.joint_values[first - 1, 0])
    start, signs = poses[first - 1], []
    for k in range(first, sim.T):
        th, J = chain.follow(th, start, poses[k])
        start = poses[k]
        signs.append(np.sign(np.linalg.det(_rows_in_service(model, sim, poses[k], J))))
    signs = np.array(signs)
    assert signs[0] != sign_jam  # crossed at the stop
    back = np.flatnonzero(signs == sign_jam)
    assert back.size > 10 and back[0] > 5  # and back again, well after it
    assert sim.to_dict(arrays=False)["stopped_at"] == first


def test_the_stop_is_the_first_instant_whose_rows_change_sign(there_and_back):
    model, poses, sim = there_and_back
    first = sim.stopped_at
    chain = sim.chain
    J_jam = chain.kinematics(np.zeros((1, 6))).J[0]
    sign_jam = np.sign(np.linalg.det(_rows_in_service(model, sim, sim.jam_pose, J_jam)))
    for k in (sim.jam_index, first - 1):
        J = chain.jacobian(sim.backup_angle[k], sim.joint_values[k, 0])
        assert np.sign(np.linalg.det(_rows_in_service(model, sim, poses[k], J))) == sign_jam
    # det_ratio by itself grows before the crossing: a large ratio, not a good one
    assert sim.det_ratio[first - 1] > 10 * sim.det_ratio[sim.jam_index]


class _Closed(ServiceRows):
    """A measure ``g`` known in closed form along the first pose coordinate ``u``."""

    def __init__(self, g):
        self.g = g
        self.sign = 1.0
        self.calls = 0

    def _probes(self, poses, thetas):
        self.calls += 1
        return self.g(poses[:, 0])


def _points(g, u):
    return [(np.r_[x, np.zeros(5)], np.zeros(6), float(g(np.array([x]))[0])) for x in u]


@pytest.mark.parametrize("width", [0.05, 0.02])
def test_a_dip_below_zero_between_samples_is_found(width):
    """``g`` positive at every sample and negative only between two of them: a crossing and a
    crossing back within one interval, which no sign at the instants shows."""

    def g(u):
        return np.abs(u - 1.3712) - width / 2

    service = _Closed(g)
    trail = _points(g, [0.0, 1.0])
    fresh = _points(g, [1.5, 2.0])
    assert all(p[2] > TOL for p in trail + fresh)
    assert crossed(service, trail, fresh)
    assert service.calls >= 1


def test_a_dip_that_stays_positive_is_not_a_crossing():
    def g(u):
        return np.abs(u - 1.37) + 0.01

    service = _Closed(g)
    assert not crossed(service, _points(g, [0.0, 1.0]), _points(g, [1.5, 2.0]))
    # and a sample at or below zero is a crossing without any search
    assert crossed(_Closed(g), _points(g, [0.0]), [(np.zeros(6), np.zeros(6), -1e-3)])
