"""``ftjam.exercises``: the check of an answer against its key, and the key script's parts.

Properties on random answers: the solution's own value, and any value within a fraction of the
tolerance of it, is "correct", even when the answer lies on a rounding boundary; a value a few
tolerances away is "close", one farther "not yet"; the opposite of a signed answer is "the
right size, wrong sign", of an axis "correct"; a slip of units is "close". Neither the result
of a check nor the key holds the expected value. The full run of every solution, which compares
the keys with the stored file, is in ``tests/test_exercises.py``.
"""

from __future__ import annotations

import math
import re

import make_exercise_keys as script
import nbformat
import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from conftest import arrays, bounded, fewer_examples
from ftjam.checks import EXERCISE_CLOSE, EXERCISE_RTOL
from ftjam.exercises import (
    LEVELS,
    MAX_SIZE,
    VERDICTS,
    Answer,
    CheckResult,
    check,
    load_keys,
    make_key,
)
from ftjam.exercises._keys import cell

LABEL = "ex-test"

sizes = st.integers(1, MAX_SIZE)
rtols = st.sampled_from([1e-3, EXERCISE_RTOL, 0.02, 0.05])
senses = st.sampled_from(["fixed", "free"])


@st.composite
def answers(draw):
    """A nonzero answer of any size with a scale between 1e-4 and 1e4."""
    n = draw(sizes)
    value = draw(arrays((n,)))
    assume(np.linalg.norm(value) > 0.1)
    scale = 10.0 ** draw(bounded(-4.0, 4.0))
    return Answer(value * scale, sense=draw(senses), rtol=draw(rtols))


def _keys(answer, label=LABEL):
    return {label: make_key(label, answer)}


def _verdict(answer, value, label=LABEL):
    return check(label, value, keys=_keys(answer, label)).verdict


@given(answers())
def test_the_solution_is_correct(answer):
    assert _verdict(answer, answer.value) == "correct"
    assert _verdict(answer, answer.value.tolist()) == "correct"


@given(answers(), bounded(-0.3, 0.3), arrays((MAX_SIZE,), -0.1, 0.1))
def test_a_value_within_half_the_tolerance_is_correct(answer, s, noise):
    """A length off by at most about half a step and a direction by less than one step are
    always recognised, wherever the answer lies on the grid (rounding boundaries included)."""
    x = answer.value
    y = x * (1.0 + s * answer.rtol) + np.linalg.norm(x) * answer.rtol * noise[: x.size]
    assert _verdict(answer, y) == "correct"


@fewer_examples(3)
@given(answers(), st.sampled_from([-1.0, 1.0]))
def test_a_value_some_tolerances_away_is_close_and_farther_not_yet(answer, direction):
    x = answer.value
    step = math.log1p(answer.rtol)
    close_step = math.log1p(EXERCISE_CLOSE * answer.rtol)
    # 3.5 steps of the correct level and at most half a step of the close one
    factor = math.exp(direction * 3.5 * step)
    assume(3.5 * step < 0.5 * close_step)
    assert _verdict(answer, x * factor) == "close"
    far = math.exp(direction * 3.5 * close_step)
    assert _verdict(answer, x * far) == "not yet"


@fewer_examples(3)
@given(answers())
def test_the_opposite_sign(answer):
    expected = "correct" if answer.sense == "free" else "wrong sign"
    assert _verdict(answer, -answer.value) == expected


@fewer_examples(3)
@given(answers(), st.sampled_from([1e-3, 1e3, np.pi / 180.0, 180.0 / np.pi]))
def test_a_slip_of_units_is_close(answer, factor):
    assert _verdict(answer, answer.value / factor) == "close"


def test_an_answer_on_a_rounding_boundary_is_recognised_on_both_sides():
    """The weakness of one hash of a value rounded to three digits: 1.2349 and 1.2351 round to
    1.23 and 1.24. Here the answer is put exactly on a boundary of the grid."""
    step = math.log1p(EXERCISE_RTOL)
    x = math.exp(400.5 * step)  # halfway between two cells of the length
    assert cell(np.array([x]), EXERCISE_RTOL)[0] in (400, 401)
    answer = Answer(x)
    for y in (x * (1 - 1e-9), x * (1 + 1e-9), x * (1 - 0.4 * EXERCISE_RTOL), x * 1.004):
        assert _verdict(answer, y) == "correct", y


def test_axes_are_compared_up_to_their_sense_with_the_sense_rule():
    axis = Answer([0.972, 0.0, -0.234], sense="free")
    for value in ([0.972, 0.0, -0.234], [-0.972, 0.0, 0.234], [0.97, 0.0, -0.23]):
        assert _verdict(axis, value) == "correct", value
    # the key is made from the canonical sense: the same key for either sense given
    assert make_key(LABEL, axis) == make_key(LABEL, Answer([-0.972, 0.0, 0.234], sense="free"))
    signed = Answer([0.972, 0.0, -0.234])
    assert _verdict(signed, [-0.972, 0.0, 0.234]) == "wrong sign"
    assert make_key(LABEL, signed) != make_key(LABEL, Answer([-0.972, 0.0, 0.234]))


def test_a_wrong_value_is_not_yet_and_zero_is_not_yet():
    answer = Answer([2.0, 1.2, 0.0])
    assert _verdict(answer, [1.2, 2.0, 0.0]) == "not yet"
    assert _verdict(answer, [0.0, 0.0, 0.0]) == "not yet"


@fewer_examples(3)
@given(answers())
def test_the_result_and_the_key_never_hold_the_expected_value(answer):
    key = make_key(LABEL, answer)
    assert set(key) == {"size", "sense", "rtol", "salt", *LEVELS}
    assert (key["size"], key["sense"], key["rtol"]) == (
        answer.value.size,
        answer.sense,
        answer.rtol,
    )
    assert all(re.fullmatch("[0-9a-f]{32}", key[name]) for name in ("salt", *LEVELS))
    for value in (answer.value, -answer.value, 2 * answer.value, ...):
        result = check(LABEL, value, keys={LABEL: key})
        assert isinstance(result, CheckResult)
        assert set(vars(result)) == {"label", "verdict", "message"}
        assert result.verdict in VERDICTS
        # the only number a message may hold is the stated tolerance or the answer's size
        allowed = {f"{100 * answer.rtol:.2g}", str(answer.value.size)}
        numbers = set(re.findall(r"\d+(?:\.\d+)?", result.message))
        assert numbers <= allowed, result.message


def test_the_salt_makes_the_keys_of_two_exercises_different():
    answer = Answer(1.5)
    assert make_key("ex-a", answer)["correct"] != make_key("ex-b", answer)["correct"]
    assert make_key("ex-a", answer) == make_key("ex-a", Answer(1.5))  # deterministic
    # a key of one exercise does not recognise its answer under another label
    assert check("ex-b", 1.5, keys={"ex-b": make_key("ex-a", answer)}).verdict == "not yet"


def test_the_placeholder_says_not_answered_yet_and_the_form():
    keys = _keys(Answer([0.5, 0.2, 0.1], sense="free"))
    for placeholder in (..., None):
        result = check(LABEL, placeholder, keys=keys)
        assert result.verdict == "not answered" and not result.correct
        assert "not answered yet" in str(result) and "3 numbers" in str(result)
        assert "either sense" in str(result)
    assert repr(result) == str(result) == f"{LABEL}: {result.message}"


def test_bad_input_is_a_clear_value_error():
    keys = _keys(Answer([1.0, 2.0]))
    with pytest.raises(ValueError, match="label 'ex-nothing' is not a checked exercise"):
        check("ex-nothing", 1.0, keys=keys)
    with pytest.raises(ValueError, match="answer to ex-test must be 2 numbers, got 3"):
        check(LABEL, [1.0, 2.0, 3.0], keys=keys)
    for bad in (float("nan"), [1.0, float("inf")]):
        with pytest.raises(ValueError, match="answer must be finite"):
            check(LABEL, bad, keys=keys)
    for bad in ("1.0", True, [[1.0, "x"]]):
        with pytest.raises(ValueError, match="answer must be a number or a vector"):
            check(LABEL, bad, keys=keys)
    with pytest.raises(ValueError, match="value must be nonzero"):
        Answer([0.0, 0.0])
    with pytest.raises(ValueError, match="sense must be one of"):
        Answer(1.0, sense="up")
    with pytest.raises(ValueError, match=r"rtol must be in \(0, 0.05\]"):
        Answer(1.0, rtol=0.5)
    with pytest.raises(ValueError, match="value must have 1 to 6 numbers"):
        Answer(np.ones(7))


def test_the_package_keys_are_read_from_its_data_file():
    keys = load_keys()
    assert len(keys) >= 40
    for label, key in keys.items():
        assert label.startswith("ex-") and key["source"].startswith(("book/", "notebooks/"))
        assert check(label, ...).verdict == "not answered"


# -- the key script's parts -----------------------------------------------------------------------

_CHAPTER = """\
---
file_format: mystnb
kernelspec:
  display_name: Python 3
  language: python
  name: python3
---
# A chapter

```{code-cell} ipython3
x = 3.0
```

:::{exercise} ★ · by hand
:label: ex-one
Twice x?
:::

```{code-cell} ipython3
:tags: [exercise-check]
from ftjam.exercises import check

check("ex-one", ...)
```

:::{solution-start} ex-one
:class: dropdown
:::

```{code-cell} ipython3
:tags: [solution]
answer = 2 * x
```

:::{solution-end}
:::

:::{exercise} ★ · by hand
:label: ex-two
No number.
:::

:::{solution-start} ex-two
:class: dropdown
:::

```{code-cell} ipython3
:tags: [solution]
y = 1
```

:::{solution-end}
:::
"""


def test_the_script_reads_each_solutions_answer_and_skips_the_check_cells(tmp_path):
    path = tmp_path / "chapter.md"
    path.write_text(_CHAPTER)
    nb = script.read_notebook(path)
    assert script.checked_labels(nb) == ["ex-one"]
    run = script.instrumented(nb)
    code = [c for c in run.cells if c.cell_type == "code"]
    assert not any("exercise-check" in c.metadata.get("tags", []) for c in code)
    assert sum(c.source == script._RESET for c in code) == 2  # one reset per gated solution
    found = script.run_solutions(path)
    assert found == {
        "ex-one": {"value": [6.0], "sense": "fixed", "rtol": EXERCISE_RTOL, "source": "chapter.md"}
    }
    keys = script.make_keys(found)["exercises"]
    assert check("ex-one", 6.0, keys=keys).correct
    assert check("ex-one", 6.1, keys=keys).verdict == "close"


def test_the_script_refuses_a_check_without_an_answer(tmp_path):
    path = tmp_path / "chapter.md"
    path.write_text(_CHAPTER.replace("answer = 2 * x", "z = 2 * x"))
    with pytest.raises(RuntimeError, match="ex-one: a check cell but no answer"):
        script.collect_answers([path], jobs=1)
    nb = nbformat.v4.new_notebook()
    assert script.checked_labels(nb) == []


def test_a_recording_run_gives_the_answers_of_the_scripts_own_run(tmp_path, monkeypatch):
    """A kernel started under the recording environment executes the chapter as it is
    (nothing added; its check cell here prints instead of checking an exercise the package
    does not have) and records the same answers as the script's instrumented run; the second
    exercise's solution, which assigns no ``answer``, records none (the first one's value is
    not carried over); a chapter that no kernel ran has no record."""
    import nbclient

    path = tmp_path / "chapter.md"
    path.write_text(_CHAPTER.replace('check("ex-one", ...)', 'print("checked")'))
    log = tmp_path / "log"
    for name, value in script.recording_environment(log).items():
        monkeypatch.setenv(name, value)
    nb = script.read_notebook(path)
    client = nbclient.NotebookClient(
        nb, kernel_name="python3", timeout=120, resources={"metadata": {"path": str(tmp_path)}}
    )
    client.execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert not any(o.get("output_type") == "error" for o in outputs)
    assert not any(o.get("name") == "stderr" for o in outputs)  # the recorder prints nothing
    assert len(list(log.glob("kernel-*.jsonl"))) == 1
    assert script.recorded_answers(path, log) == script.run_solutions(path)
    other = tmp_path / "other.md"
    other.write_text(path.read_text().replace("answer = 2 * x", "answer = 3 * x"))
    assert script.recorded_answers(other, log) is None  # its cells were never run
