r"""The restoration rule: a zero within the input's precision, the actuator band, three classes.

The paper calls a case restored when its ratio of eq. (12) is not zero. Two things make that
answer one a designer cannot act on by itself, and :class:`RestorationRule` adds both.

**The zero rule within the input's precision.** A description's numbers are rounded
(:class:`ftjam.description.Precision`: six significant digits unless it says otherwise), so
every point may lie up to ``delta`` from the point meant and every direction may turn by an
angle ``theta``. A backup point on a leg's line of force by construction then lies off the line
by up to about ``delta``, and its ratio is rounding noise: tiny and positive on some legs,
exactly zero on their mirror images. The row of eq. (10) of a revolute backup at the point
``A`` is the moment of the constraint wrench ``N = [n; F]`` about ``A``; for a constraint force
along a line through a point ``X`` with direction ``u``, ``|B| = |F| dist(A, line)``, and when
every point moves by at most ``delta``:

* the backup's point moves by at most ``delta``;
* the line moves by at most ``delta`` between the two points that define it;
* its direction turns by at most ``2 delta / l`` for two points ``l`` apart, which moves it by at
  most ``2 delta`` over a lever of ``l`` along it;

so ``|B s|`` moves by at most ``lambda delta |F|`` with ``lambda`` =
:data:`~ftjam.checks.PRECISION_LEVER` (4) for every unit axis ``s``, and by at most
``theta |B|`` by a turn of the wrench. The rule:

.. math::

    f_g(\mathbf{s}) = 0 \iff |B_g\,\mathbf{s}| \le \theta\,\lVert B_g\rVert
    + \lambda\,\delta\,\lVert F_g\rVert

(``theta`` at least :data:`~ftjam.checks.TOL`; the ``delta`` term is 0 for a prismatic backup,
whose row ``B = F^T R_r`` does not depend on its point). A case whose row meets it for every
axis (``|B_g| (1 - theta) <= lambda delta |F_g|``) is unrestorable at that location. Unit-free: a
ratio below ``lambda delta / L`` (``L`` the model's length scale) is zero for a jammed prismatic leg
(whose ``d = |F|``), about ``1e-4`` for a catalogue model at six digits. The tests check the bound
by perturbing every number of a description within its precision.

**The actuator band.** By the rate equation of the chapter "After the jam" the backup turns
at ``1/f`` of the rate the jammed joint needed for the same motion, and by eq. (23) it carries
``tau_r = f_s tau_j + sum_l alpha_l tau_l``, with ``alpha_l = (iJ^{-1})_l c_r`` for the
branch's other active joints ``l``. Row ``l`` of ``iJ^{-1}`` is ``N_l^T / (N_l^T c_l)``, with
``N_l`` the constraint wrench of a jam of ``l`` (reciprocal to every column but ``c_l``), so by
the branch identity ``|alpha_l|`` *is* the ratio of eq. (12) of the case "joint ``l`` jams" at
the same pose, location and axis: the study has it already. When the branch's actuators carry
at most ``tau`` each, the backup carries at most ``(f_j + sum_l f_l) tau``; that sum, over the
pose's cases, is the *torque ratio* (``f_j`` for a branch with one active joint). With every
ratio made unit-free by the model's length scale (``f / L^e``, :func:`unit_free_ratios`; the
same in any unit of length), a case is

* **restored** when its speed ratio ``1 / f`` is at most ``max_speed_ratio`` and its torque
  ratio at most ``max_torque_ratio`` (defaults :data:`~ftjam.checks.MAX_SPEED_RATIO` and
  :data:`~ftjam.checks.MAX_TORQUE_RATIO`, 10 each, justified there);
* **marginal** when it is restored in the paper's sense (``f > 0`` by the rule above) but
  outside the band;
* **unrestorable** when ``f = 0``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..checks import (
    MAX_SPEED_RATIO,
    MAX_TORQUE_RATIO,
    PRECISION_LEVER,
    TOL,
    check_array,
    zero_rows,
)
from ..regions import UNIT_EXPONENTS

__all__ = [
    "CASE_CLASSES",
    "UNRESTORABLE",
    "MARGINAL",
    "RESTORED",
    "RestorationRule",
    "unit_free_ratios",
    "torque_ratios",
    "class_counts",
]

#: The classes of a case, by their code: ``CASE_CLASSES[code]``.
CASE_CLASSES = ("unrestorable", "marginal", "restored")
#: Class codes (:data:`CASE_CLASSES`): not restored (``f = 0``), restored outside the actuator
#: band, restored within it.
UNRESTORABLE, MARGINAL, RESTORED = 0, 1, 2


def class_counts(classes):
    """How many cases fall in each class (:data:`CASE_CLASSES`).

    Parameters
    ----------
    classes : array_like of int, shape (K,)
        Class codes (``UNRESTORABLE``, ``MARGINAL``, ``RESTORED``).

    Returns
    -------
    dict of str to int
        ``n_restored``, ``n_marginal`` and ``n_unrestorable``.

    Examples
    --------
    >>> class_counts([RESTORED, MARGINAL, RESTORED, UNRESTORABLE])
    {'n_restored': 2, 'n_marginal': 1, 'n_unrestorable': 1}
    """
    n = np.bincount(np.asarray(classes, dtype=int).ravel(), minlength=len(CASE_CLASSES))
    return {
        "n_restored": int(n[RESTORED]),
        "n_marginal": int(n[MARGINAL]),
        "n_unrestorable": int(n[UNRESTORABLE]),
    }


def unit_free_ratios(f, units, length):
    r"""Ratios of eq. (12) made pure numbers by a length: ``f / L^e``.

    .. math::

        \tilde f_g = \frac{f_g}{L^{e_g}}

    with ``e_g`` the exponent of case ``g``'s unit (:data:`ftjam.regions.UNIT_EXPONENTS`:
    0 for ``"1"``, 1 for ``"m"``, -1 for ``"1/m"``).

    Parameters
    ----------
    f : array_like, shape (..., K)
    units : sequence of str, length K
    length : float
        Positive, in the description's unit.

    Returns
    -------
    numpy.ndarray, shape (..., K)

    Examples
    --------
    >>> unit_free_ratios([0.1, 2.0], ["m", "1"], 0.2)
    array([0.5, 2. ])
    """
    f = check_array(f, "f")
    length = float(length)
    if not (math.isfinite(length) and length > 0):
        raise ValueError(f"length must be a positive length, got {length!r}")
    try:
        e = np.array([UNIT_EXPONENTS[u] for u in units], dtype=float)
    except KeyError as exc:
        raise ValueError(f"units must be '1', 'm' or '1/m', got {exc.args[0]!r}") from None
    if f.shape[-1:] != e.shape:
        raise ValueError(f"units must give one unit per case ({f.shape[-1]}), got {e.size}")
    return f / length**e


def torque_ratios(f_free, pose_index, n_active):
    r"""The torque ratio of eq. (23) of every case: the sum of its pose's unit-free ratios.

    .. math::

        \frac{|\tau_r|}{\max(|\tau_j|, |\tau_l|)} \le \tilde f_j + \sum_{l \ne j}|\tilde\alpha_l|
        = \sum_{l\ \text{active}} \tilde f_l

    (module notes: ``|alpha_l|`` is the ratio of the case "joint ``l`` jams" of the same pose).

    Parameters
    ----------
    f_free : array_like, shape (K,)
        Unit-free ratios at one axis (:func:`unit_free_ratios`).
    pose_index : array_like of int, shape (K,)
        The pose of each case.
    n_active : int
        Active joints of the branch: every pose must have that many cases (the torque of eq. 23
        needs every active joint's ratio).

    Returns
    -------
    numpy.ndarray, shape (K,)

    Examples
    --------
    >>> torque_ratios([0.5, 0.25, 2.0, 1.0], [0, 0, 1, 1], 2)
    array([0.75, 0.75, 3.  , 3.  ])
    """
    f_free = check_array(f_free, "f_free", ndim=1)
    pose_index = np.asarray(pose_index)
    if pose_index.shape != f_free.shape:
        raise ValueError(f"pose_index must have shape {f_free.shape}, got {pose_index.shape}")
    _, inverse, counts = np.unique(pose_index, return_inverse=True, return_counts=True)
    if np.any(counts != n_active):
        raise ValueError(
            f"every pose must have the cases of all {n_active} active joints of the branch "
            f"(the torque of eq. 23 needs each one's ratio), got {sorted(set(counts.tolist()))}"
        )
    return np.bincount(inverse, weights=np.abs(f_free))[inverse]


def _positive_ratio(value, name):
    try:
        value = float(value)
    except (TypeError, ValueError):
        value = float("nan")
    if not value > 0:  # inf is allowed: no bound
        raise ValueError(f"{name} must be a positive number (inf: no bound), got {value!r}")
    return value


@dataclass(frozen=True)
class RestorationRule:
    r"""When a case counts as restored: the zero rule within a precision, and the actuator band.

    Module notes: the rule, its derivation and the three classes.

    Attributes
    ----------
    point_error : float
        ``delta``: how far a point of the description may lie from the point meant (its unit of
        length; :attr:`ftjam.description.ManipulatorDescription.point_error`). 0: exact.
    angle_error : float
        ``theta``: how far a direction may turn, radians (at least
        :data:`~ftjam.checks.TOL` is used).
    length : float
        ``L``, the model's length scale: it makes ratios in metres or inverse metres pure
        numbers for the band.
    max_speed_ratio, max_torque_ratio : float
        The actuator band (positive; ``inf`` for no bound).

    Examples
    --------
    >>> rule = RestorationRule(point_error=1e-6, length=0.2)
    >>> rule.classify([0.5, 0.05, 0.0], ["1", "1", "1"], [0, 1, 2], 1).tolist()
    [2, 1, 0]
    """

    point_error: float = 0.0
    angle_error: float = TOL
    length: float = 1.0
    max_speed_ratio: float = MAX_SPEED_RATIO
    max_torque_ratio: float = MAX_TORQUE_RATIO

    def __post_init__(self):
        for name, high in (("point_error", math.inf), ("angle_error", 1.0)):
            try:
                value = float(getattr(self, name))
            except (TypeError, ValueError):
                value = float("nan")
            if not 0 <= value < high:
                raise ValueError(
                    f"{name} must be a number >= 0 and below {high}, got {getattr(self, name)!r}"
                )
            object.__setattr__(self, name, value)
        length = float(self.length)
        if not (math.isfinite(length) and length > 0):
            raise ValueError(f"length must be a positive length, got {self.length!r}")
        object.__setattr__(self, "length", length)
        for name in ("max_speed_ratio", "max_torque_ratio"):
            object.__setattr__(self, name, _positive_ratio(getattr(self, name), name))

    @classmethod
    def for_model(cls, model, max_speed_ratio=MAX_SPEED_RATIO, max_torque_ratio=MAX_TORQUE_RATIO):
        """The rule of a model: its description's precision and its length scale.

        Parameters
        ----------
        model : ftjam.kinematics.ParallelManipulator
        max_speed_ratio, max_torque_ratio : float, optional
            The actuator band.

        Returns
        -------
        RestorationRule
        """
        d = model.description
        return cls(d.point_error, d.angle_error, model.length_scale, max_speed_ratio,
                   max_torque_ratio)  # fmt: skip

    @property
    def angle(self):
        """The zero rule's angle ``theta``, :attr:`angle_error` but at least ``TOL``."""
        return max(TOL, self.angle_error)

    def floors(self, F_norm, backup="R"):
        """The point term ``lambda delta |F_g|`` of the zero rule (0 for a prismatic backup).

        Parameters
        ----------
        F_norm : array_like, shape (K,)
            ``|F_g|``: the force part of each case's constraint wrench (eq. 7).
        backup : {"R", "P"}, optional

        Returns
        -------
        numpy.ndarray, shape (K,)
        """
        F_norm = np.abs(check_array(F_norm, "F_norm"))
        if backup not in ("R", "P"):
            raise ValueError(f"backup must be a joint type 'R' or 'P', got {backup!r}")
        if backup == "P":
            return np.zeros_like(F_norm)
        return PRECISION_LEVER * self.point_error * F_norm

    def zero_rows(self, B, floors):
        """The cases that no axis restores within the precision: ``|B_g| (1 - theta) <= floor``.

        Also every row zero by :func:`ftjam.checks.zero_rows` (rounding noise).

        Parameters
        ----------
        B : array_like, shape (K, 3)
        floors : array_like, shape (K,)
            :meth:`floors`.

        Returns
        -------
        numpy.ndarray of bool, shape (K,)
        """
        B = check_array(B, "B", shape=(None, 3))
        floors = check_array(floors, "floors", shape=(B.shape[0],))
        if B.shape[0] == 0:
            return np.zeros(0, dtype=bool)
        norms = np.linalg.norm(B, axis=1)
        return zero_rows(B) | (norms * (1.0 - self.angle) <= floors)

    def zero_ratios(self, proj, norms, floors):
        r"""The zero rule of a ratio: ``|B_g s| <= theta |B_g| |s| + floor_g |s|``.

        Parameters
        ----------
        proj : array_like, shape (..., K)
            ``|B_g . s|`` (``s`` of length ``|s|``, 1 for a unit axis).
        norms : array_like, shape (K,) or (..., K)
            ``|B_g| |s|``.
        floors : array_like, shape (K,) or (..., K)
            :meth:`floors` times ``|s|``.

        Returns
        -------
        numpy.ndarray of bool
        """
        return np.asarray(proj) <= self.angle * np.asarray(norms) + np.asarray(floors)

    def ratios(self, B, d, floors, s):
        """The ratios ``|B_g s| / d_g`` at unit axes ``s``, this zero rule applied.

        Parameters
        ----------
        B : array_like, shape (K, 3)
        d : array_like, shape (K,)
        floors : array_like, shape (K,)
        s : array_like, shape (..., 3)
            Unit axes.

        Returns
        -------
        numpy.ndarray, shape s.shape[:-1] + (K,)
        """
        B = check_array(B, "B", shape=(None, 3))
        d = check_array(d, "d", shape=(B.shape[0],))
        s = check_array(s, "s")
        proj = np.abs(s @ B.T)
        zero = self.zero_ratios(proj, np.linalg.norm(B, axis=1), floors)
        return np.where(zero, 0.0, proj) / d

    def classify(self, f, units, pose_index, n_active):
        """The class of every case (:data:`CASE_CLASSES` codes) from its ratio at one axis.

        Parameters
        ----------
        f : array_like, shape (K,)
            Ratios of eq. (12) at the axis, in their units, this zero rule applied (0: not
            restored).
        units : sequence of str, length K
        pose_index : array_like of int, shape (K,)
        n_active : int
            Active joints of the branch (:func:`torque_ratios`).

        Returns
        -------
        numpy.ndarray of int, shape (K,)
        """
        f = check_array(f, "f", ndim=1)
        free = unit_free_ratios(f, units, self.length)
        torque = torque_ratios(free, pose_index, n_active)
        with np.errstate(divide="ignore", over="ignore"):  # a tiny ratio: an infinite rate
            speed = np.where(free > 0, 1.0 / np.where(free > 0, free, 1.0), np.inf)
        band = (speed <= self.max_speed_ratio) & (torque <= self.max_torque_ratio)
        return np.where(f > 0, np.where(band, RESTORED, MARGINAL), UNRESTORABLE)

    def describe(self):
        """One line that states the rule, for a report.

        Returns
        -------
        str
        """
        return (
            f"restored: f > 0 beyond the input's precision (points within "
            f"{self.point_error:.2g}, directions within {self.angle:.2g} rad) and a backup rate "
            f"<= {self.max_speed_ratio:g} x, torque <= {self.max_torque_ratio:g} x the jammed "
            f"joint's (eq. 23; unit-free, L = {self.length:.4g}); marginal: f > 0 outside that "
            "band; unrestorable: f = 0"
        )
