r"""The two objectives at any unit axis, and the result of a method that chose one.

For the failure cases ``(B, d)`` of one branch and location, with ``f_g(s) = |B_g . s| / d_g``:
the log weight ``log w(s) = sum_g log f_g(s)`` (eq. 20 at ``s``, :func:`log_weight_of`) and the
worst-case ratio ``min_g f_g(s)`` (:func:`worst_ratio_of`). A :class:`MethodResult` holds an
axis, both values and the time its method took.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..checks import TOL, canonical_axis, check_array, check_cases
from ..failure import axis_ratios, log_weight

__all__ = ["MethodResult", "log_weight_of", "worst_ratio_of"]


@dataclass(frozen=True, eq=False)
class MethodResult:
    """One method's backup axis and how good it is on the failure cases.

    Attributes
    ----------
    name : str
    axis : numpy.ndarray, shape (3,)
        Unit axis (it stands for both senses).
    log_w : float
        ``sum_g log f_g(axis)``: eq. (20) at the axis (``-inf`` if a ratio is zero).
    min_f : float
        The worst-case ratio ``min_g f_g(axis)``.
    seconds : float
        Wall time of the method.
    upper_bound : float or None
        For ``global_max``: a certified upper bound on the largest ``log w`` over the sphere;
        for ``max_min``: on the largest worst-case ratio. ``None`` for the other methods.
    details : dict
        Method-specific information (iterations, triangles evaluated, ...).
    alternatives : tuple of numpy.ndarray, each shape (3,)
        Every axis tied with the method's answer by the tie rule (:mod:`ftjam.checks`), the
        answer first; a single entry when there is no tie.
    """

    name: str
    axis: np.ndarray
    log_w: float
    min_f: float
    seconds: float
    upper_bound: float | None = None
    details: dict = field(default_factory=dict)
    alternatives: tuple = ()

    def __post_init__(self):
        axis = canonical_axis(self.axis)
        object.__setattr__(self, "axis", axis)
        alts = tuple(canonical_axis(a, "alternatives") for a in self.alternatives)
        if not alts or 1.0 - abs(float(alts[0] @ axis)) > TOL:
            alts = (axis,) + alts
        object.__setattr__(self, "alternatives", alts)

    @property
    def tie(self):
        """Whether the answer was chosen among tied axes by the tie rule."""
        return len(self.alternatives) > 1

    @property
    def gap(self):
        """``upper_bound`` minus the method's own objective value (``None`` without a bound)."""
        if self.upper_bound is None:
            return None
        own = self.min_f if self.name == "max_min" else self.log_w
        return float(self.upper_bound - own)

    def to_dict(self):
        """A JSON-ready row (``-inf`` becomes ``None``)."""

        def num(x):
            return None if x is None or not np.isfinite(x) else float(x)

        return {
            "method": self.name,
            "axis": [float(x) for x in self.axis],
            "tie": self.tie,
            "alternatives": [[float(x) for x in a] for a in self.alternatives],
            "log_w": num(self.log_w),
            "min_f": float(self.min_f),
            "seconds": float(self.seconds),
            "upper_bound": num(self.upper_bound),
            "gap": num(self.gap),
        }


# ------------------------------------------------------------------------------------------
# Objectives
# ------------------------------------------------------------------------------------------


def _unit(s, name="s"):
    s = check_array(s, name, shape=(3,))
    n = float(np.linalg.norm(s))
    if n <= TOL:
        raise ValueError(f"{name} must be a nonzero axis")
    return s / n


def log_weight_of(B, d, s):
    r"""``log w(s) = sum_g log f_g(s)``: the log weight of eq. (20) at any unit axis ``s``.

    .. math::

        \log {}^{i}w(\mathbf{s}) = \sum_{g} \log\frac{|B_g\,\mathbf{s}|}{d_g}

    A ratio with ``|cos(B_g, s)| <= TOL`` counts as zero (``-inf``), the rule of
    :func:`ftjam.combination.log_weights`.

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10), one per case.
    d : array_like, shape (K,)
        The positive ``d_g = |N^T c_j|`` of the cases (the denominators of eq. 12).
    s : array_like, shape (3,)
        A unit backup axis (direction only; world frame of the design pose).

    Examples
    --------
    >>> float(log_weight_of([[0, 1.0, 0], [0, 0, 1.0]], [1, 1], [0, 1, 1]))
    -0.693147...
    """
    B, d = check_cases(B, d)
    return float(log_weight(B, d, _unit(s)))  # the one zero rule (ftjam.failure)


def worst_ratio_of(B, d, s):
    """The worst-case ratio ``min_g |B_g . s| / d_g`` at a unit axis ``s``.

    Parameters
    ----------
    B : array_like, shape (K, 3)
        The rows ``B_g`` of the failure cases (eq. 10), one per case.
    d : array_like, shape (K,)
        The positive ``d_g = |N^T c_j|`` of the cases (the denominators of eq. 12).
    s : array_like, shape (3,)
        A unit backup axis (direction only; world frame of the design pose).

    Examples
    --------
    >>> worst_ratio_of([[0, 2.0, 0], [0, 0, 1.0]], [1, 1], [0, 1, 0])
    0.0
    """
    B, d = check_cases(B, d)
    return float(np.min(axis_ratios(B, d, _unit(s))))  # the one zero rule (ftjam.failure)


def _result(name, B, d, s, t0, **kw):
    return MethodResult(
        name=name,
        axis=np.asarray(s, dtype=float) + 0.0,
        log_w=log_weight_of(B, d, s),
        min_f=worst_ratio_of(B, d, s),
        seconds=time.perf_counter() - t0,
        **kw,
    )
