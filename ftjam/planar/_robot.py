"""A planar 3-RRR parallel manipulator: its geometry, inverse kinematics, Jacobians and cases."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..checks import TOL, check_array, check_index, check_vector
from ..jacobians import branch_jacobian, parallel_jacobian
from ._lines import planar_failure_case

__all__ = ["Planar3RRR"]


def _rot2(phi):
    """The planar rotation by ``phi`` radians, (2, 2)."""
    c, s = np.cos(phi), np.sin(phi)
    return np.array([[c, -s], [s, c]])


@dataclass(frozen=True)
class Planar3RRR:
    r"""A planar 3-RRR parallel manipulator: three R-R-R branches, base joints active.

    Frame and dimensions (lengths in metres):

    * base joints ``A_1 = (0, 0)``, ``A_2 = (L, 0)``, ``A_3 = (L/2, L sqrt(3)/2)``: an
      equilateral triangle of side ``L = base_side``;
    * platform joints ``C_i = P + R(phi) r_p (cos beta_i, sin beta_i)`` with
      ``beta = 210, 330, 90`` degrees, ``r_p = platform_radius`` (at ``phi = 0`` each points
      like its base joint from the base's centre);
    * proximal links ``|A_i E_i| = l1``, distal links ``|E_i C_i| = l2`` (``E_i`` the elbow).

    The pose is ``(x, y, phi)``: the platform point P in metres and the platform's rotation in
    degrees. Joint ``k`` of branch ``i`` is 0 (base, active), 1 (elbow) or 2 (platform), all
    revolute about ``+z``.

    Elbow mode: ``elbow[i] = +1`` puts ``E_i`` to the left of the directed line from ``A_i`` to
    ``C_i`` (counterclockwise from it, seen from ``+z``), ``-1`` to the right.

    Parameters
    ----------
    base_side : float, optional
        Side ``L`` of the base triangle, in metres.
    platform_radius : float, optional
        Radius ``r_p`` of the platform joints' circle about P, in metres.
    l1, l2 : float, optional
        Lengths of the proximal and distal links, in metres.
    elbow : tuple of int, optional
        The elbow mode ``+1`` or ``-1`` of each branch (see above).
    active : tuple of tuple of int, optional
        The active joints of each branch (0-based); the base joints by default.

    Examples
    --------
    >>> robot = Planar3RRR()
    >>> robot.joint_points([0.7, 0.6, 60.0])[0].round(12) + 0.0
    array([[0. , 0. ],
           [0.3, 0.4],
           [0.7, 0.4]])
    """

    base_side: float = 1.2
    platform_radius: float = 0.2
    l1: float = 0.5
    l2: float = 0.4
    elbow: tuple = (1, 1, 1)
    active: tuple = ((0,), (0,), (0,))

    def __post_init__(self):
        for name in ("base_side", "platform_radius", "l1", "l2"):
            value = float(check_array(getattr(self, name), name, shape=()))
            if value <= 0:
                raise ValueError(f"{name} must be positive, got {value!r}")
        if len(self.elbow) != 3 or any(e not in (1, -1) for e in self.elbow):
            raise ValueError(f"elbow must be three entries +1 or -1, got {self.elbow!r}")

    def base_points(self):
        """The base joints ``A_i``, shape (3, 2)."""
        L = float(self.base_side)
        return np.array([[0.0, 0.0], [L, 0.0], [L / 2, L * np.sqrt(3) / 2]])

    def _pose(self, pose):
        pose = check_vector(pose, "pose", 3)
        return pose[:2], np.radians(pose[2])

    def platform_points(self, pose):
        """The platform joints ``C_i`` in the world frame at ``pose``, shape (3, 2).

        Parameters
        ----------
        pose : array_like, shape (3,)
            The pose ``(x, y, phi)``: P in metres, the platform's rotation in degrees.
        """
        P, phi = self._pose(pose)
        beta = np.radians([210.0, 330.0, 90.0])
        local = self.platform_radius * np.column_stack([np.cos(beta), np.sin(beta)])
        return P + local @ _rot2(phi).T

    def elbow_points(self, pose):
        r"""Inverse kinematics: the elbows ``E_i``, shape (3, 2), in the documented elbow modes.

        With ``D = C_i - A_i``, ``r = |D|``, the base angle is
        ``theta_1 = atan2(D) + elbow_i * alpha``, ``cos alpha = (l1^2 + r^2 - l2^2) / (2 l1 r)``
        (law of cosines), and ``E_i = A_i + l1 (cos theta_1, sin theta_1)``.

        Parameters
        ----------
        pose : array_like, shape (3,)
            The pose ``(x, y, phi)``: P in metres, the platform's rotation in degrees.

        Raises
        ------
        ValueError
            If a platform joint is out of reach of its branch (``r`` outside
            ``[|l1 - l2|, l1 + l2]``).
        """
        A = self.base_points()
        C = self.platform_points(pose)
        out = np.empty((3, 2))
        for i in range(3):
            D = C[i] - A[i]
            r = float(np.linalg.norm(D))
            lo, hi = abs(self.l1 - self.l2), self.l1 + self.l2
            if not (lo + TOL < r < hi - TOL):
                raise ValueError(
                    f"pose {list(np.round(np.asarray(pose, dtype=float), 6))} is unreachable for "
                    f"branch {i}: |C_{i + 1} - A_{i + 1}| = {r:.6g} must lie strictly between "
                    f"{lo:.6g} and {hi:.6g}"
                )
            cos_alpha = (self.l1**2 + r**2 - self.l2**2) / (2 * self.l1 * r)
            theta = np.arctan2(D[1], D[0]) + self.elbow[i] * np.arccos(np.clip(cos_alpha, -1, 1))
            out[i] = A[i] + self.l1 * np.array([np.cos(theta), np.sin(theta)])
        return out

    def joint_points(self, pose):
        """The joint centres ``[A_i, E_i, C_i]`` of each branch, shape (3, 3, 2).

        Parameters
        ----------
        pose : array_like, shape (3,)
            The pose ``(x, y, phi)``: P in metres, the platform's rotation in degrees.
        """
        A, E, C = self.base_points(), self.elbow_points(pose), self.platform_points(pose)
        return np.stack([A, E, C], axis=1)

    def joint_angles(self, pose):
        """Joint angles in radians, shape (3, 3): base, elbow (relative), platform (relative).

        Parameters
        ----------
        pose : array_like, shape (3,)
            The pose ``(x, y, phi)``: P in metres, the platform's rotation in degrees.
        """
        pts = self.joint_points(pose)
        _, phi = self._pose(pose)
        out = np.empty((3, 3))
        for i, (A, E, C) in enumerate(pts):
            t1 = np.arctan2(*(E - A)[::-1])
            t12 = np.arctan2(*(C - E)[::-1])
            out[i] = [t1, t12 - t1, phi - t12]
        return np.angle(np.exp(1j * out))

    def branch_jacobians(self, pose):
        """The 3x3 branch Jacobians at ``pose`` (twists of P), shape (3, 3, 3).

        Parameters
        ----------
        pose : array_like, shape (3,)
            The pose ``(x, y, phi)``: P in metres, the platform's rotation in degrees.
        """
        P, _ = self._pose(pose)
        return np.stack([branch_jacobian([1, 1, 1], pts, P) for pts in self.joint_points(pose)])

    def parallel_jacobian(self, pose):
        """``J_a`` of eq. (6) at ``pose``, shape (3, 3).

        Parameters
        ----------
        pose : array_like, shape (3,)
            The pose ``(x, y, phi)``: P in metres, the platform's rotation in degrees.
        """
        return parallel_jacobian(self.branch_jacobians(pose), self.active)

    def failure_case(self, pose, i=0, j=0):
        """The case ``(w, b, d)`` of a jam of joint ``j`` of branch ``i`` (backup on the base).

        Parameters
        ----------
        pose : array_like, shape (3,)
            The pose ``(x, y, phi)``: P in metres, the platform's rotation in degrees.
        i : int, optional
            The branch (0-based).
        j : int, optional
            The jammed joint of branch ``i`` (0-based; an active joint).
        """
        i = check_index(i, 3, "i")
        P, _ = self._pose(pose)
        return planar_failure_case(self.branch_jacobians(pose)[i], j, P)
