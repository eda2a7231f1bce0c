"""Check your answer: a self-check for the book's exercises that does not give the answer away.

Every exercise with a numeric answer (a number, a vector, an axis up to its sense) has a key,
made by ``scripts/make_exercise_keys.py`` from the answer its solution computes, and
:func:`check` compares a student's value with it::

    from ftjam.exercises import check
    check("ex-sc-actuator", 0.5)

It says "correct", "close: check the last digits or the units", "the right size, wrong
sign" or "not yet", and never prints or returns the expected value: the keys are salted
hashes of the answer rounded at two levels (the exercise's tolerance and ten times it), and
the value is compared with the cells of those grids next to it, so an answer near a rounding
boundary is still recognised. An axis is compared up to its sense (the sense rule of
:func:`ftjam.checks.canonical_sign`). The check is for learning, not for grading: the keys
are public, and a student who wants to can enumerate rounded values until one is "correct".
"""

from ._check import KEYS_FILE, UNIT_FACTORS, VERDICTS, CheckResult, check, load_keys
from ._keys import LEVELS, MAX_SIZE, SENSES, Answer, as_answer, make_key

__all__ = [
    "check",
    "CheckResult",
    "Answer",
    "as_answer",
    "make_key",
    "load_keys",
    "VERDICTS",
    "UNIT_FACTORS",
    "LEVELS",
    "MAX_SIZE",
    "SENSES",
    "KEYS_FILE",
]
