"""The one core of the failure cases, batched over branches: N, d and B of many branches at
once equal the single-case functions, a singular member is named, the backup types are checked.

The room ``ftjam.failure._batched``.
"""

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

import ftjam
from conftest import (
    MAX_COND,
    arrays,
    branch_jacobians,
    rotations,
    unit_rows,
)
from ftjam.checks import TOL
from ftjam.failure import batched_backup_rows, batched_constraint_wrenches


def _mixed_branch(data, P):
    """A branch of revolute and prismatic joints drawn by hypothesis (kinds, axes, points)."""
    kinds = data.draw(st.lists(st.sampled_from("RP"), min_size=6, max_size=6), label="kinds")
    axes, points = data.draw(unit_rows(6), label="axes"), data.draw(arrays((6, 3)), label="points")
    columns = [
        ftjam.revolute_column(axes[k], P - points[k])
        if kind == "R"
        else ftjam.prismatic_column(axes[k])
        for k, kind in enumerate(kinds)
    ]
    return np.column_stack(columns)


@given(st.data(), st.integers(1, 5), st.booleans())
def test_batched_failure_cases_equal_the_single_case_functions(data, M, moving_link):
    """Any branch (revolute and prismatic joints), any jammed joint, base or moving link."""
    P = data.draw(arrays(3), label="P")
    J = np.array([_mixed_branch(data, P) for _ in range(M)])
    assume(max(np.linalg.cond(Jm) for Jm in J) < MAX_COND)
    j = data.draw(st.integers(0, 5), label="j")
    p = data.draw(arrays((M, 3)), label="p")
    R = np.array([data.draw(rotations, label="R") for _ in range(M)]) if moving_link else None
    axes = data.draw(unit_rows(M), label="backup axes")
    B, d = ftjam.batched_failure_cases(J, j, p, R)
    N, d2 = ftjam.batched_constraint_wrenches(J, j)
    np.testing.assert_array_equal(d, d2)
    np.testing.assert_array_equal(B, ftjam.batched_backup_rows(N, p, R))
    np.testing.assert_array_equal(d, ftjam.batched_jammed_projections(J, j, N))
    for m in range(M):
        Rm = None if R is None else R[m]
        Bm, dm = ftjam.failure_case(J[m], j, p[m], Rm)
        np.testing.assert_allclose(B[m], Bm, atol=1e-12)
        assert d[m] == pytest.approx(dm, rel=1e-12)
        np.testing.assert_allclose(N[m], ftjam.constraint_wrench(J[m], j), atol=1e-12)
        np.testing.assert_allclose(B[m], ftjam.backup_row(N[m], p[m], Rm), atol=1e-12)
        # and (B, d) gives the ratio of eq. (12) of a backup column at that location
        a = axes[m]
        axis = a if Rm is None else Rm @ a
        f = ftjam.fault_tolerance_ratio(J[m], j, ftjam.revolute_column(axis, p[m]))
        assert ftjam.axis_ratio(B[m], d[m], a) == pytest.approx(f, rel=1e-9, abs=1e-12)
        # the literal determinant ratio of a one-branch manipulator with every joint active
        # but the backup's: the branch identity holds whatever the joint kinds
        column = ftjam.revolute_column(axis, p[m])
        literal = ftjam.fault_tolerance_ratio_det([J[m]], [list(range(6))], 0, j, column)
        # the literal path's zero rule (|N . c_r| <= TOL |c_r| is exactly 0) reaches this far
        zero_rule = TOL * np.linalg.norm(column) / d[m]
        assert literal == pytest.approx(f, rel=1e-8, abs=max(1e-12, zero_rule))


def test_batched_core_names_the_singular_member():
    J = np.array([np.eye(6), np.eye(6), np.eye(6)])
    J[2][:, 3] = J[2][:, 2]
    with pytest.raises(ValueError, match=r"J\[2\] is singular: .* dimension 2"):
        ftjam.batched_failure_cases(J, 0, np.zeros((3, 3)))
    J = np.array([np.eye(6), np.eye(6)])
    J[1][:, 0] = J[1][:, 1]  # singular through the jammed column only: N exists, d = 0
    assert ftjam.constraint_wrench(J[1], 0) @ J[1][:, 0] == 0.0
    with pytest.raises(ValueError, match=r"J\[1\] is singular: N\^T c_j = 0 for j=0"):
        ftjam.batched_constraint_wrenches(J, 0)
    with pytest.raises(ValueError, match=r"^J is singular: N\^T c_j = 0"):
        ftjam.jammed_projection(J[1], 0)
    with pytest.raises(ValueError, match=r"J must have shape \(M, 6, n\)"):
        ftjam.batched_constraint_wrenches(np.eye(6)[None, :5], 0)
    with pytest.raises(ValueError, match="at least one branch"):
        ftjam.batched_constraint_wrenches(np.zeros((0, 6, 6)), 0)
    with pytest.raises(ValueError, match="p must have shape"):
        ftjam.batched_failure_cases(np.eye(6)[None], 0, np.zeros((2, 3)))
    with pytest.raises(ValueError, match="j = 6 is out of range"):
        ftjam.batched_failure_cases(np.eye(6)[None], 6, np.zeros((1, 3)))


def test_prismatic_backup_units_and_bad_types():
    assert ftjam.ratio_unit("R", "P") == "1/m" and ftjam.ratio_unit("P", "P") == "1"
    with pytest.raises(ValueError, match="backup must be a joint type"):
        ftjam.failure_case(np.eye(6), 0, [0, 0, 0], backup="S")
    with pytest.raises(ValueError, match="backup must be a joint type"):
        ftjam.batched_backup_rows([[0, 0, 0, 0, 1, 0]], [[0, 0, 0]], backup="U")


# -- the batched wrenches, rows and signs against the per-pose core functions --------------


@given(st.lists(branch_jacobians(), min_size=4, max_size=4), st.integers(0, 5))
def test_batched_constraint_wrenches_equal_the_core_function(branches, j):
    J = np.array(branches)  # well-conditioned by construction: no early exit
    N, d = batched_constraint_wrenches(J, j)
    for m in range(4):
        np.testing.assert_allclose(N[m], ftjam.constraint_wrench(J[m], j), atol=1e-10)
        assert d[m] == pytest.approx(ftjam.jammed_projection(J[m], j), rel=1e-10)


@given(
    arrays((5, 6), -2.0, 2.0),
    arrays((5, 3), -2.0, 2.0),
    st.lists(rotations, min_size=5, max_size=5),
)
def test_batched_rows_and_signs_equal_the_core_functions(N, p, rotations_):
    N[0, 0] = 0.0  # the sign rule skips negligible leading entries
    R = np.array([ftjam.relative_rotation(Rm) for Rm in rotations_])
    B = batched_backup_rows(N, p, R)
    signed = ftjam.checks.canonical_sign(N)
    for m in range(5):
        np.testing.assert_allclose(B[m], ftjam.backup_row(N[m], p[m], R[m]), atol=1e-12)
        np.testing.assert_array_equal(signed[m], ftjam.checks.canonical_sign(N[m]))
    np.testing.assert_allclose(batched_backup_rows(N, p), N[:, :3] - np.einsum(
        "mi,mij->mj", N[:, 3:], np.array([ftjam.skew(x) for x in p])
    ), atol=1e-12)  # fmt: skip


def test_batched_wrench_rejects_a_singular_branch():
    J = np.array([np.eye(6), np.eye(6)])
    J[1][:, 3] = J[1][:, 2]
    with pytest.raises(ValueError, match=r"J\[1\] is singular"):
        batched_constraint_wrenches(J, 0)
