"""Reproduction of Section 4: the table, the JSON output, the fit and the sensitivity."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

import ftjam
import ftjam.reproduction as rep
from ftjam.cli import main as cli_main
from ftjam.model import (
    ACTIVE,
    EXAMPLE_POSE,
    LOCATION_A,
    Geometry,
    example_manipulator,
)


@pytest.fixture(scope="module")
def quantities():
    return rep.example_quantities()


def _run(argv):
    return cli_main(argv)


def test_published_values_are_the_28_numbers_of_section_4_with_sources():
    assert sum(len(p.value) for p in rep.PUBLISHED) == 28
    assert [p.key for p in rep.PUBLISHED] == ["p_r", "N1", "N3", "a1", "a3", "f1", "f3",
                                              "s_opt", "f_opt"]  # fmt: skip
    for p in rep.PUBLISHED:
        assert p.source.startswith("Section 4")


def test_every_published_number_is_reproduced_within_tolerance(quantities):
    rows = rep.reproduction_table(quantities)
    assert len(rows) == 28
    assert rep.max_deviation(rows) <= rep.TOLERANCE
    # READING.md: most values to within 0.0005
    assert sum(r["deviation"] <= 0.0005 for r in rows) >= 24


def test_the_computed_senses_follow_the_sign_rules(quantities):
    rows = {(r["key"], r["quantity"]): r for r in rep.reproduction_table(quantities)}
    flipped = {key for (key, _), r in rows.items() if r["flipped"]}
    # N's sign rule (first non-negligible component positive) gives the printed senses of the
    # null vectors; every returned axis follows the same rule, so a1 = +-[0, -1, 0] comes out
    # as [0, 1, 0]; s_opt comes out as the paper's up to overall sign
    assert flipped == {"a1", "s_opt"}
    for key in ("N1", "N3", "a1", "a3", "s_opt"):
        v = quantities[key]
        assert v[np.argmax(np.abs(v) > 1e-9)] > 0


def test_ratios_by_identity_equal_the_determinants(quantities):
    np.testing.assert_allclose(quantities["f_det"], [quantities["f1"], quantities["f3"]], rtol=1e-9)
    model = example_manipulator()
    Js = model.branch_jacobians(EXAMPLE_POSE)
    p = LOCATION_A.p_r(model, EXAMPLE_POSE)
    s = quantities["s_opt"]
    for k, j in enumerate(ACTIVE[0]):
        column = ftjam.revolute_column(s, p)
        literal = ftjam.fault_tolerance_ratio_det(list(Js), ACTIVE, 0, j, column)
        assert literal == pytest.approx(quantities["f_opt"][k], rel=1e-9)


def test_degenerate_combination_and_its_mirror(quantities):
    result = quantities["result"]
    assert result.degenerate
    assert any("all weights are zero" in r for r in result.reasons)
    assert result.G[0, 1] == 0.0 and result.G[1, 0] == 0.0
    s_m, f_m = rep.mirror_axis(result)
    np.testing.assert_allclose(f_m, result.f_opt, rtol=1e-12)
    assert abs(s_m @ result.s_opt) < 1 - 1e-3  # a different axis, not the same one
    # flipping the sense of one row of B selects the mirror: the documented tie behaviour
    flipped = ftjam.combine(result.B * [[1], [-1]], result.d)
    assert min(np.linalg.norm(flipped.s_opt - s_m), np.linalg.norm(flipped.s_opt + s_m)) < 1e-12


def test_json_output_has_the_documented_keys(capsys, quantities):
    assert _run(["reproduce", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == set(rep.JSON_KEYS) | {"max_deviation"}
    assert isinstance(out["degenerate"], bool) and out["degenerate"]
    assert len(out["f_opt"]) == 2 and len(out["N1"]) == 6 and len(out["p_r"]) == 3
    for key in ("N1", "N3", "a1", "a3", "s_opt", "f_opt", "p_r"):
        np.testing.assert_allclose(out[key], quantities[key], rtol=0, atol=1e-15)
    assert out["f1"] == pytest.approx(quantities["f1"])
    assert out["max_deviation"] == pytest.approx(rep.max_deviation(rep.reproduction_table()))


def test_text_output_lists_every_value_and_passes(capsys):
    assert _run(["reproduce"]) == 0
    text = capsys.readouterr().out
    for p in rep.PUBLISHED:
        assert p.label in text
    assert "degenerate combination: True" in text and text.rstrip().endswith("PASS")
    assert "reconstruction" in text


def test_the_command_fails_when_a_value_deviates(capsys, monkeypatch):
    wrong = tuple(
        rep.Published(p.key, p.label, (p.value[0] + 0.01,), p.up_to_sign, p.source)
        if p.key == "f1"
        else p
        for p in rep.PUBLISHED
    )
    monkeypatch.setattr(rep, "PUBLISHED", wrong)
    assert _run(["reproduce"]) == 1
    assert capsys.readouterr().out.rstrip().endswith("FAIL")


def test_other_readings_of_figure_2_do_not_reproduce_the_paper():
    # READING.md: the inward elbow does not reproduce N1; the centre in P's plane is off by 0.005
    for g in (Geometry(elbow="inward"), Geometry(centre_offset=0.0)):
        rows = rep.reproduction_table(rep.example_quantities(example_manipulator(g)))
        assert rep.max_deviation(rows) > rep.TOLERANCE


def test_fit_of_the_uncertain_dimensions():
    fit = rep.fit_reading()
    assert fit.success and fit.names == rep.FIT_DIMENSIONS
    assert len(fit.residuals_fitted) == 28
    assert fit.max_residual <= np.max(np.abs(fit.residuals_reading)) <= rep.TOLERANCE
    # the fit stays within a millimetre of the reading: the reading is not a coincidence
    np.testing.assert_allclose(fit.fitted, fit.reading, atol=1e-3)
    refit = rep.fit_reading(fit.geometry)
    np.testing.assert_allclose(refit.fitted, fit.fitted, atol=1e-6)
    with pytest.raises(ValueError, match="names must be fields of Geometry"):
        rep.fit_reading(names=("L7",))
    assert "fitted" in rep.format_fit(fit)


def test_sensitivity_to_one_millimetre():
    rows = rep.sensitivity()
    assert [r["name"] for r in rows] == list(Geometry.LENGTHS)
    for r in rows:
        assert 0 < r["max_change"] < 0.02
    # halving the step roughly halves the change (the numbers depend smoothly on the dimensions)
    half = rep.sensitivity(step=0.0005, names=("forearm",))[0]["max_change"]
    assert half == pytest.approx(rows[4]["max_change"] / 2, rel=0.05)
    assert "forearm" in rep.format_sensitivity(rows)


def test_python_dash_m_ftjam_reproduce_from_a_subprocess():
    done = subprocess.run(
        [sys.executable, "-m", "ftjam", "reproduce", "--json"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["max_deviation"] <= rep.TOLERANCE


def test_align_to_published_flips_only_quantities_printed_up_to_sign():
    from ftjam.reproduction import align_to_published

    aligned, flipped = align_to_published([-0.3, 0.0, -0.416], "p_r")  # p_r has a sign
    assert not flipped and aligned.tolist() == [-0.3, 0.0, -0.416]
    aligned, flipped = align_to_published([0.0, 1.0, 0.0], "a1")
    assert flipped and aligned.tolist() == [0.0, -1.0, 0.0]
    with pytest.raises(ValueError, match="key must name"):
        align_to_published([1.0], "nope")
    with pytest.raises(ValueError, match="computed must have shape"):
        align_to_published([1.0, 2.0], "s_opt")


def test_the_mirror_axis_is_returned_in_the_canonical_sense(quantities):
    """Like every axis a public function returns, the mirror axis goes through the sense rule."""
    from ftjam.checks import canonical_sign

    s_m, _ = rep.mirror_axis(quantities["result"])
    np.testing.assert_array_equal(s_m, canonical_sign(s_m))
    np.testing.assert_array_equal(s_m, canonical_sign(-s_m))


def test_resolution_is_the_change_that_moves_a_number_by_the_printed_rounding():
    """Moving one dimension by its resolution moves its most changed number by the rounding of
    the printed digits, whatever the step the resolution was measured with."""
    for name in ("L1", "forearm"):
        row = rep.sensitivity(names=(name,))[0]
        assert row["resolution"] == pytest.approx(
            rep.PRINTED_ROUNDING * row["step"] / row["max_change"], rel=1e-12
        )
        # a step down gives the same resolution, a length
        down = rep.sensitivity(step=-row["step"], names=(name,))[0]
        assert down["resolution"] == pytest.approx(row["resolution"], rel=0.05)
        again = rep.sensitivity(step=row["resolution"], names=(name,))[0]
        assert again["max_change"] == pytest.approx(rep.PRINTED_ROUNDING, rel=0.05)
        assert again["resolution"] == pytest.approx(row["resolution"], rel=0.05)


def test_sensitivity_table_names_every_column():
    """The header of the sensitivity table says what each column is, with its unit."""
    rows = rep.sensitivity(names=("L0", "forearm"))
    head, unit, *body = rep.format_sensitivity(rows).splitlines()
    for words in (
        "dimension",
        "value (m)",
        "largest change",
        "of the printed number",
        "largest deviation",
        "resolution",
    ):
        assert words in head
    assert "per 1 mm" in unit and "(mm)" in unit
    for row, line in zip(rows, body, strict=True):
        assert line.startswith(row["name"]) and row["most_changed"] in line
        assert line.rstrip().endswith(f"{1e3 * row['resolution']:.2f}")
