"""The keys of the exercises: an answer, the grid it is rounded to, its salted hashes.

A key never holds the answer. The answer ``x`` (a number or a vector of at most
:data:`MAX_SIZE` numbers) is written as its length ``r = |x|`` and its direction ``u = x / r``;
at a rounding level of relative step ``h`` its *cell* is the tuple of integers

``(round(log r / log(1 + h)), round(u_1 / h), ..., round(u_n / h))``,

a grid that is relative in the length (so the key does not say the order of magnitude of the
answer) and absolute in the direction (so a zero component is rounded like any other). The key
stores the hash of the cell at two levels, the exercise's tolerance ``h = rtol`` ("correct") and
``EXERCISE_CLOSE * rtol`` ("close"), each made with a salt of its exercise. A value is
compared by hashing its own cell and the cells next to it (one step either way in every
integer): a value within one step of the answer is always recognised, even when the answer
lies on a rounding boundary, and a value more than two steps away never is.
"""

from __future__ import annotations

import hashlib
import itertools
import math
from dataclasses import dataclass

import numpy as np

from ..checks import EXERCISE_CLOSE, EXERCISE_RTOL, canonical_sign

__all__ = [
    "MAX_SIZE",
    "SENSES",
    "LEVELS",
    "Answer",
    "as_answer",
    "cell",
    "cell_hash",
    "exercise_salt",
    "make_key",
    "matches",
]

#: Largest number of components of a checked answer (``3 ** (MAX_SIZE + 1)`` cells are hashed
#: at a comparison).
MAX_SIZE = 6

#: ``"fixed"``: the sign of the answer is part of it (a rate, a signed length); ``"free"``: the
#: answer is an axis line, either sense is right (the sense rule of ``ftjam.checks``).
SENSES = ("fixed", "free")

#: The rounding levels of a key, finest first, as multiples of the exercise's tolerance.
LEVELS = {"correct": 1.0, "close": EXERCISE_CLOSE}

#: Largest tolerance an exercise may state (relative): coarser than this a check tells nothing.
_MAX_RTOL = 0.05


@dataclass(frozen=True)
class Answer:
    """The computed answer of an exercise, in the form the key script reads.

    The solution of a checked exercise assigns it to the name ``answer`` (a plain number or
    array is read as ``Answer(value)``)::

        answer = ftjam.exercises.Answer(a_opt, sense="free")

    Parameters
    ----------
    value : float or array_like, shape (n,) with ``1 <= n <= MAX_SIZE``
        The answer, computed by the solution, nonzero.
    sense : {"fixed", "free"}, optional
        ``"free"`` when either sense of the vector is right (an axis line); ``"fixed"`` (the
        default) when the sign matters, and then the check says "the right size, wrong sign"
        to an answer of the wrong sign.
    rtol : float, optional
        The exercise's tolerance, relative (default :data:`ftjam.checks.EXERCISE_RTOL`).
    """

    value: np.ndarray
    sense: str = "fixed"
    rtol: float = EXERCISE_RTOL

    def __post_init__(self):
        value = _as_values(self.value, "value")
        if not np.any(value):
            raise ValueError("value must be nonzero: a zero answer has no relative tolerance")
        if self.sense not in SENSES:
            raise ValueError(f"sense must be one of {SENSES}, got {self.sense!r}")
        rtol = self.rtol
        if isinstance(rtol, bool) or not isinstance(rtol, int | float | np.floating):
            raise ValueError(f"rtol must be a number, got {rtol!r}")
        if not 0.0 < float(rtol) <= _MAX_RTOL:
            raise ValueError(f"rtol must be in (0, {_MAX_RTOL}], got {rtol!r}")
        object.__setattr__(self, "value", value)
        object.__setattr__(self, "rtol", float(rtol))


def as_answer(answer):
    """An :class:`Answer` from an ``Answer`` or a plain number or array (sense fixed).

    Parameters
    ----------
    answer : Answer or float or array_like, shape (n,)
        A solution's answer: an :class:`Answer` is returned as it is; a number or a vector of
        1 to :data:`MAX_SIZE` numbers becomes an ``Answer`` whose sign is part of the answer.

    Returns
    -------
    Answer
    """
    return answer if isinstance(answer, Answer) else Answer(answer)


def _as_values(x, name):
    """``x`` as a flat float array of 1 to :data:`MAX_SIZE` finite numbers."""
    if isinstance(x, bool | str | bytes) or x is None:
        raise ValueError(f"{name} must be a number or a vector of numbers, got {x!r}")
    try:
        arr = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number or a vector of numbers, got {x!r}") from None
    if arr.dtype == object or np.asarray(x).dtype == bool:
        raise ValueError(f"{name} must be a number or a vector of numbers, got {x!r}")
    arr = arr.reshape(-1)
    if not 1 <= arr.size <= MAX_SIZE:
        raise ValueError(f"{name} must have 1 to {MAX_SIZE} numbers, got {arr.size}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {arr.tolist()}")
    return arr


def cell(value, step):
    """The grid cell of a nonzero ``value`` at the relative ``step`` (module docstring).

    Parameters
    ----------
    value : numpy.ndarray, shape (n,)
        A nonzero finite vector.
    step : float
        The rounding step, relative, in (0, 1).

    Returns
    -------
    tuple of int, length n + 1
        The rounded logarithm of the length, then the rounded components of the direction.

    Examples
    --------
    >>> cell(np.array([2.0]), 0.5), cell(np.array([-2.0]), 0.5)
    ((2, 2), (2, -2))
    """
    r = float(np.linalg.norm(value))
    u = value / r
    return (round(math.log(r) / math.log1p(step)), *(round(float(c) / step) for c in u))


def exercise_salt(label):
    """The salt of an exercise's key: made from its label, so a regenerated key is the same.

    It is no secret (anyone can compute it); it makes the hashes of one exercise useless for
    another, so that a table of hashed rounded numbers serves one exercise at a time.
    """
    return hashlib.blake2b(f"ftjam exercise {label}".encode(), digest_size=16).hexdigest()


def cell_hash(salt, label, level, cell_):
    """The salted hash of one cell of one exercise at one level (hexadecimal)."""
    text = f"{label}|{level}|" + ",".join(str(k) for k in cell_)
    return hashlib.blake2b(text.encode(), key=bytes.fromhex(salt), digest_size=16).hexdigest()


def make_key(label, answer):
    """The key of an exercise: shape, sense, tolerance, salt and the hash at every level.

    Parameters
    ----------
    label : str
        The exercise's label (``"ex-sc-actuator"``).
    answer : Answer or float or array_like
        The solution's computed answer (:func:`as_answer`).

    Returns
    -------
    dict
        ``size``, ``sense``, ``rtol``, ``salt`` and one hash per level of :data:`LEVELS`; no
        value of the answer.
    """
    answer = as_answer(answer)
    value = canonical_sign(answer.value) if answer.sense == "free" else answer.value
    salt = exercise_salt(label)
    key = {"size": int(value.size), "sense": answer.sense, "rtol": answer.rtol, "salt": salt}
    for level, factor in LEVELS.items():
        key[level] = cell_hash(salt, label, level, cell(value, answer.rtol * factor))
    return key


def matches(key, label, value, level):
    """Whether ``value`` lies in the answer's cell at ``level`` or one next to it.

    Parameters
    ----------
    key : dict
        The exercise's key (:func:`make_key`).
    label : str
        The exercise's label.
    value : numpy.ndarray, shape (n,)
        A nonzero finite vector of the key's size.
    level : str
        One of :data:`LEVELS`.

    Returns
    -------
    bool
    """
    base = cell(value, key["rtol"] * LEVELS[level])
    target = key[level]
    for offset in itertools.product((-1, 0, 1), repeat=len(base)):
        shifted = tuple(b + o for b, o in zip(base, offset, strict=True))
        if cell_hash(key["salt"], label, level, shifted) == target:
            return True
    return False
