r"""Actuation singularities between the instants of a path: where following must stop.

A manipulator does not pass an actuation singularity under control: there the stacked active
rows ``J_a^{-1}`` of eq. (6) lose rank and the platform can move with every actuator locked, so
which way it goes on is not the controller's to choose. The jam simulation therefore stops
following at the **first** instant whose continuation from the last one followed reaches or
crosses one, and reports that instant and every later one (:class:`RecoveryStatus`
``ACTUATION_SINGULAR``).

A crossing need not change the sign of ``det J_a`` between two instants: a path can cross and
cross back within one interval. The measure is the signed smallest singular value of the
unit-free rows (:func:`ftjam.screws.unit_free_inverse` with the model's ``length_scale``),

.. math::

    g = \operatorname{sign}\big(\det \tilde J_a^{-1}\big)\,\operatorname{sign}_{jam}\;
    \frac{\sigma_{\min}(\tilde J_a^{-1})}{\max\big(\sigma_{\max}(\tilde J_a^{-1}), 1\big)},

positive at the jam; the instant is lost when ``g <= TOL`` (the criterion of
:func:`ftjam.jacobians.actuation_singular`, or the other sign) at a continuation step, or at
the smallest ``g`` between the steps: wherever the steps' ``g`` has an interior local minimum,
a search between its neighbours (:data:`CROSSING_ZOOMS` rounds of :data:`CROSSING_PROBES`
probes, each a Newton solve of the new chain from the nearest step) finds the smallest ``g``
there, so that a path that crosses and crosses back within one interval is caught.
"""

from __future__ import annotations

import numpy as np

from ..checks import TOL
from ..screws import unit_free_inverse

__all__ = ["CROSSING_PROBES", "CROSSING_ZOOMS"]

#: Poses at which the search for the smallest ``g`` between continuation steps evaluates it
#: at once (one batched inverse kinematics of the healthy branches).
CROSSING_PROBES = 7
#: Times the search narrows its bracket to the neighbours of the smallest probe (by
#: ``(CROSSING_PROBES - 1) / 2 = 3`` each: 3 zooms resolve 1/27 of the two intervals).
CROSSING_ZOOMS = 3


def _stacked_rows(inv, active):
    """The rows of ``J_a^{-1}`` (eq. 6) from the branch inverses ``inv`` (T, nb, 6, 6)."""
    return np.concatenate([inv[:, i, list(a), :] for i, a in enumerate(active)], axis=1)


def _service_rows(inv_h, inv_n, active, branch, joint, order):
    """``J_a^{-1}`` in service: the healthy rows, with the jammed branch's from its new chain.

    ``inv_h`` (n, nb, 6, 6) are the healthy branch inverses, ``inv_n`` (n, 6, 6) the new
    chain's (rows in chain ``order``); the branch's other active joints keep their slots and
    the backup (``-1`` in ``order``) takes the jammed joint's.
    """
    rows = _stacked_rows(inv_h, active)
    first = sum(len(a) for a in active[:branch])
    for a_idx, j in enumerate(active[branch]):
        src = order.index(-1) if j == joint else order.index(j)
        rows[:, first + a_idx] = inv_n[:, src]
    return rows


class ServiceRows:
    """``J_a^{-1}`` of the manipulator in service and its measure ``g`` (module notes)."""

    def __init__(self, model, chain, prismatic):
        self.model = model
        self.chain = chain
        self.prismatic = prismatic  # the prismatic rows in service (the backup's slot included)
        self.sign = 1.0

    def rows(self, poses, J_new, inv_h=None):
        """``J_a^{-1}`` in service (n, 6, 6) at poses (n, 6) with the new chain's Jacobians.

        ``inv_h`` (n, nb, 6, 6): the healthy branch inverses there, if already computed.
        """
        if inv_h is None:
            inv_h = np.linalg.inv(self.model.branch_jacobians(poses))
        c = self.chain
        return _service_rows(
            inv_h, np.linalg.inv(J_new), self.model.active, c.branch, c.joint, c.order
        )

    def unit_free(self, rows):
        """The rows made pure numbers by the model's length (:func:`unit_free_inverse`)."""
        return unit_free_inverse(rows, self.model.length_scale, self.prismatic)

    def measure(self, poses, J_new, inv_h=None):
        """``g`` (n,) at poses (n, 6) with the new chain's Jacobians (n, 6, 6)."""
        Ju = self.unit_free(self.rows(poses, J_new, inv_h))
        s = np.linalg.svd(Ju, compute_uv=False)
        return self.sign * np.sign(np.linalg.det(Ju)) * s[:, -1] / np.maximum(s[:, 0], 1.0)

    def _probes(self, poses, thetas):
        """``g`` at poses (n, 6), each by Newton's method of the new chain from its ``thetas``
        row (``inf`` where it fails, or where the healthy branches miss the pose)."""
        g = np.full(len(poses), np.inf)
        solved = [self.chain.solve(th, pose) for th, pose in zip(thetas, poses, strict=True)]
        ok = [i for i, out in enumerate(solved) if out is not None]
        if ok:
            J_new = np.array([solved[i][1] for i in ok])
            try:
                g[ok] = self.measure(poses[ok], J_new)
            except ValueError:  # the healthy branches do not reach a probe: no evidence there
                pass
        return g

    def smallest_between(self, poses, thetas, g):
        """The smallest ``g`` about an interior minimum: three points (3, 6), (3, 6), (3,).

        Over the two segments of poses from ``poses[0]`` through ``poses[1]`` to ``poses[2]``
        (parameter ``u`` in ``[0, 2]``), :data:`CROSSING_ZOOMS` times: ``g`` at
        :data:`CROSSING_PROBES` evenly spread values of ``u`` in the bracket, then the bracket
        narrowed to the neighbours of the smallest; it stops early once ``g <= TOL``.
        """
        lo, hi = 0.0, 2.0
        best = float(np.min(g))
        for _ in range(CROSSING_ZOOMS):
            u = np.linspace(lo, hi, CROSSING_PROBES)
            i = (u >= 1.0).astype(int)  # the segment of each probe
            w = (u - i)[:, None]
            probe = (1.0 - w) * poses[i] + w * poses[i + 1]
            vals = self._probes(probe, thetas[np.rint(u).astype(int)])
            j = int(np.argmin(vals))
            best = min(best, float(vals[j]))
            if best <= TOL or not np.isfinite(vals[j]):
                break
            step = (hi - lo) / (CROSSING_PROBES - 1)
            lo, hi = max(0.0, u[j] - step), min(2.0, u[j] + step)
        return best


def crossed(service, trail, fresh):
    """Whether the continuation steps ``fresh`` reach or cross an actuation singularity.

    Parameters
    ----------
    service : ServiceRows
    trail : list of (pose, theta, g)
        The last points of the path followed so far (at most two are used).
    fresh : list of (pose, theta, g)
        The new instant's continuation steps, its own pose last.

    Returns
    -------
    bool
    """
    if any(p[2] <= TOL for p in fresh):
        return True
    points = trail[-2:] + fresh
    g = np.array([p[2] for p in points])
    first = max(1, len(trail[-2:]) - 1)
    for i in range(first, len(points) - 1):
        if g[i] < g[i - 1] and g[i] <= g[i + 1]:
            triple = points[i - 1 : i + 2]
            poses = np.array([p[0] for p in triple])
            thetas = np.array([p[1] for p in triple])
            if service.smallest_between(poses, thetas, g[i - 1 : i + 2]) <= TOL:
                return True
    return False
