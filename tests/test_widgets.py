"""The classroom notebook's widgets, without a browser: they build and follow the controls."""

from __future__ import annotations

import matplotlib
import pytest

from ftjam.interactive import POSE_NAMES, SLIDER_RANGES, interactive_state
from ftjam.model import example_manipulator
from ftjam.widgets import build_widgets

matplotlib.use("Agg")
MODEL = example_manipulator()


def _shown_text(box):
    """The text the widget's output area shows (its stream outputs)."""
    return "".join(o.get("text", "") for o in box.children[-1].outputs if o.get("name") == "stdout")


def test_widgets_build_and_update_without_a_browser():
    box = build_widgets(model=MODEL)
    sliders = [w for row in box.children[:2] for w in row.children]
    assert [w.description for w in sliders] == list(POSE_NAMES)
    for w in sliders:
        lo, hi, _ = SLIDER_RANGES[w.description]
        assert w.min == lo and w.max == hi and lo <= w.value <= hi
    assert "joint 1 of branch 1" in _shown_text(box)
    assert [o["output_type"] for o in box.children[-1].outputs] == ["display_data", "stream"]
    assert box.children[-1].outputs[0]["data"]["image/png"]
    sliders[5].value = SLIDER_RANGES["p_z"][1]  # the highest platform: reachable, so f shows
    out = _shown_text(box)
    assert "f     =" in out and "not available" not in out
    assert "p_z" not in out or "0.480" in out  # the view follows the slider
    assert interactive_state(p_z=SLIDER_RANGES["p_z"][1], model=MODEL).f > 0
    jam = box.children[2].children[0]
    jam.value = 2
    assert "joint 3 of branch 1" in _shown_text(box)
    assert "joint 1 of branch 1" not in _shown_text(box)  # replaced, not appended
    with pytest.raises(ValueError, match="unknown control"):
        build_widgets(model=MODEL, speed=3)
