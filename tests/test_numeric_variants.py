"""scripts/numeric_variants.py: the numeric environments of the portable check."""

from __future__ import annotations

import sys

import numeric_variants  # scripts/ (the pytest configuration puts it on the path)
import pytest

OFFERED = {
    "no-top-simd": {"NPY_DISABLE_CPU_FEATURES": "X86_V3"},
    "one-thread": {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"},
    "blas-avx": {"OPENBLAS_CORETYPE": "Sandybridge"},
}

_PRINT_ENV = (
    "import os; print(sorted((k, v) for k, v in os.environ.items() "
    "if k.startswith(('NPY_DISABLE', 'OPENBLAS_', 'OMP_NUM'))))"
)


def test_joined_variants_set_every_variable_of_each():
    extra = numeric_variants.combined(["no-top-simd", "one-thread"], OFFERED)
    assert extra == {**OFFERED["no-top-simd"], **OFFERED["one-thread"]}
    assert numeric_variants.combined(["one-thread"], OFFERED) == OFFERED["one-thread"]


def test_joined_variants_refuse_an_unknown_name_or_two_values_of_one_variable():
    with pytest.raises(ValueError, match=r"\['fast'\] not offered here"):
        numeric_variants.combined(["one-thread", "fast"], OFFERED)
    clash = {**OFFERED, "two-threads": {"OPENBLAS_NUM_THREADS": "2"}}
    with pytest.raises(ValueError, match="one-thread\\+two-threads: two values for OPENBLAS"):
        numeric_variants.combined(["one-thread", "two-threads"], clash)


def test_a_joined_variant_runs_the_command_once_with_both_environments(capfd, monkeypatch):
    """``--only a+b`` is one run whose environment has a's and b's settings; ``a,b`` two runs."""
    for name in ("NPY_DISABLE_CPU_FEATURES", "OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS"):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.delenv("OPENBLAS_CORETYPE", raising=False)
    offered = numeric_variants.variants()
    names = [n for n in ("no-top-simd", "one-thread") if n in offered]
    command = [sys.executable, "-c", _PRINT_ENV]
    status = numeric_variants.main(["--only", "+".join(names), "--", *command])
    out = capfd.readouterr().out
    assert status == 0, out
    expected = sorted({**offered[names[0]], **offered[names[-1]]}.items())
    assert out.count("=== ") == 2, out  # the command's heading and its verdict: one run
    assert str(expected) in out, out
    assert f"=== {'+'.join(names)}: passed in " in out
