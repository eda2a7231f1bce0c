"""The sense rule of ftjam.checks._rules (the tie rule is tested with its users)."""

import numpy as np
import pytest

from ftjam.checks import TOL, canonical_sign, lexicographic_first, lexicographic_largest


def test_canonical_sign_is_sign_invariant_and_ignores_noise():
    rng = np.random.default_rng(0)
    for _ in range(50):
        v = rng.normal(size=6)
        v[rng.integers(6)] = 0.0
        np.testing.assert_array_equal(canonical_sign(v), canonical_sign(-v))
    # a component at rounding level does not decide the sign
    assert canonical_sign([1e-17, -0.5, 0.1])[1] > 0


def test_canonical_sign_signs_each_row_of_a_batch_on_its_own():
    rng = np.random.default_rng(1)
    V = rng.normal(size=(40, 6))
    V[::3, 0] = 1e-15  # negligible leading entries must be skipped
    V[5] = 0.0
    signed = canonical_sign(V)
    for v, s in zip(V, signed, strict=True):
        nonzero = np.flatnonzero(np.abs(v) > TOL * np.abs(v).max()) if v.any() else []
        expected = v if not len(nonzero) or v[nonzero[0]] > 0 else -v
        np.testing.assert_array_equal(s, expected + 0.0)
    assert canonical_sign(np.zeros((2, 0))).shape == (2, 0)


def test_lexicographic_largest_returns_the_largest_row_and_the_old_name_warns():
    """The tie rule's pick is the lexicographically largest row (its name says so); the old
    name ``lexicographic_first`` still works, warns, and returns the same index."""
    rows = np.array([[0.5, -0.8, 0.1], [0.5, 0.8, 0.1], [0.4, 0.9, 0.0]])
    k = lexicographic_largest(rows)
    assert k == 1
    assert tuple(rows[k]) == max(tuple(r) for r in rows)  # largest, not first
    with pytest.warns(DeprecationWarning, match="lexicographic_largest"):
        assert lexicographic_first(rows) == k
