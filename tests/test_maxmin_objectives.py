import numpy as np
import pytest

from ftjam.maxmin import (
    global_max_method,
    hemisphere_triangles,
    log_weight_bounds,
    log_weight_of,
    worst_ratio_of,
)
from ftjam.methods import compare_methods


def test_objectives_and_errors():
    B = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])
    assert log_weight_of(B, [1, 1], [0, 1, 0]) == -np.inf
    assert log_weight_of(B, [1, 1], [1e-12, 1, 0]) == -np.inf  # |cos| <= TOL counts as zero
    s = np.array([1.0, 1.0, 0.0]) / 2**0.5
    assert log_weight_of(B, [1, 1], s) == pytest.approx(np.log(0.5))
    assert worst_ratio_of(B, [1, 2], s) == pytest.approx(0.5**0.5 / 2)
    with pytest.raises(ValueError, match="nonzero axis"):
        log_weight_of(B, [1, 1], [0, 0, 0])
    with pytest.raises(ValueError, match="unknown method"):
        compare_methods(B, [1, 1], methods=["paper", "newton"])
    with pytest.raises(ValueError, match="level must be"):
        hemisphere_triangles(12)
    with pytest.raises(ValueError, match="rho must lie"):
        log_weight_bounds(B, [1, 1], [[0, 0, 1.0]], [2.0])
    with pytest.raises(ValueError, match="B\\[0\\] is zero"):
        global_max_method([[0, 0, 0], [1.0, 0, 0]], [1, 1])
