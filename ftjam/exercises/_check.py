"""``check``: the answer to an exercise against its key, in words."""

from __future__ import annotations

import json
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

import numpy as np

from ._keys import _as_values, matches

__all__ = ["VERDICTS", "UNIT_FACTORS", "CheckResult", "check", "load_keys"]

#: What a check can answer, and the words it says.
VERDICTS = {
    "correct": "correct",
    "close": "close: check the last digits or the units",
    "wrong sign": "the right size, wrong sign",
    "not yet": "not yet",
    "not answered": "not answered yet",
}

#: The slips of units a "close" answer is tried for: metres and millimetres, radians and
#: degrees (a value off by one of these factors is the answer in another unit).
UNIT_FACTORS = (1e-3, 1e3, np.pi / 180.0, 180.0 / np.pi)

#: The data file of the keys, in this package (written by ``scripts/make_exercise_keys.py``).
KEYS_FILE = "keys.json"


@dataclass(frozen=True)
class CheckResult:
    """What :func:`check` says about an answer (never the expected value).

    Attributes
    ----------
    label : str
        The exercise.
    verdict : str
        One of :data:`VERDICTS`: ``"correct"``, ``"close"``, ``"wrong sign"``, ``"not yet"``
        or ``"not answered"``.
    message : str
        The verdict in words, with the exercise's tolerance or the form of its answer.
    """

    label: str
    verdict: str
    message: str

    @property
    def correct(self):
        """True when the verdict is ``"correct"``."""
        return self.verdict == "correct"

    def __str__(self):
        return f"{self.label}: {self.message}"

    __repr__ = __str__

    def _repr_pretty_(self, printer, cycle):
        printer.text(str(self))


@lru_cache(maxsize=1)
def _package_keys():
    text = resources.files(__package__).joinpath(KEYS_FILE).read_text(encoding="utf-8")
    return json.loads(text)["exercises"]


def load_keys():
    """The keys of every checked exercise, ``{label: key}`` (a copy of the package's file)."""
    return {label: dict(key) for label, key in _package_keys().items()}


def _form(key):
    """The form of an exercise's answer in words: how many numbers, which sense."""
    size = key["size"]
    what = "one number" if size == 1 else f"{size} numbers"
    if key["sense"] == "free":
        what += " (an axis: either sense is right)"
    return what


def _tolerance(key):
    return f"{100 * key['rtol']:.2g} %"


def check(label, answer, keys=None):
    """Check an answer to the exercise ``label`` without giving the expected value away.

    Parameters
    ----------
    label : str
        The exercise's label, as in the book (``"ex-sc-actuator"``).
    answer : float or array_like, shape (n,), or ``...``
        Your answer: a number, or a vector as the exercise asks (an axis, a column, a pair of
        ratios). ``...`` (or ``None``) is the placeholder of an unanswered exercise.
    keys : dict, optional
        ``{label: key}``; by default the package's keys (:func:`load_keys`).

    Returns
    -------
    CheckResult
        ``"correct"`` when the answer is within the exercise's tolerance (relative, in its
        length and in each component of its direction; either sense for an axis);
        ``"close"`` within ten times it, or within it in other units (millimetres for
        metres, degrees for radians); ``"wrong sign"`` when its opposite is correct or close
        and the sign matters (rates, signed lengths); ``"not yet"`` otherwise;
        ``"not answered"`` for the placeholder. It shows its message when displayed.

    Raises
    ------
    ValueError
        For an unknown label, or an answer that is not finite numbers of the exercise's size.

    Examples
    --------
    >>> from ftjam.exercises import check
    >>> check("ex-sc-ratio", ...).verdict
    'not answered'
    """
    keys = _package_keys() if keys is None else keys
    if not isinstance(label, str) or label not in keys:
        known = ", ".join(sorted(keys)[:6])
        raise ValueError(f"label {label!r} is not a checked exercise (they are {known}, ...)")
    key = keys[label]
    if answer is Ellipsis or answer is None:
        message = f"{VERDICTS['not answered']}: replace ... with your answer, {_form(key)}"
        return CheckResult(label, "not answered", message)
    value = _as_values(answer, "answer")
    if value.size != key["size"]:
        raise ValueError(f"answer to {label} must be {_form(key)}, got {value.size}")
    if not np.any(value):
        return CheckResult(label, "not yet", _not_yet(key))
    senses = (value, -value) if key["sense"] == "free" else (value,)

    def at(level, candidates):
        return any(matches(key, label, v, level) for v in candidates)

    if at("correct", senses):
        return CheckResult(label, "correct", f"correct (within {_tolerance(key)})")
    scaled = [factor * v for factor in UNIT_FACTORS for v in senses]
    if at("close", senses) or at("correct", scaled):
        return CheckResult(label, "close", VERDICTS["close"])
    if key["sense"] == "fixed" and at("close", (-value,)):
        return CheckResult(label, "wrong sign", VERDICTS["wrong sign"])
    return CheckResult(label, "not yet", _not_yet(key))


def _not_yet(key):
    return (
        f"{VERDICTS['not yet']}: an answer within {_tolerance(key)} of the solution's is "
        f"correct ({_form(key)})"
    )
