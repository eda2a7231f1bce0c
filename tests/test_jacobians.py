import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

import ftjam
from conftest import MAX_COND, arrays, branch_jacobians


def test_branch_jacobian_columns_are_eq_5_columns(rng):
    axes, points, P = rng.normal(size=(6, 3)), rng.normal(size=(6, 3)), rng.normal(size=3)
    J = ftjam.branch_jacobian(axes, points, P)
    for k in range(6):
        np.testing.assert_allclose(J[:, k], ftjam.revolute_column(axes[k], P - points[k]))


def test_branch_jacobian_errors():
    with pytest.raises(ValueError, match="points must have shape"):
        ftjam.branch_jacobian(np.eye(3), np.zeros((2, 3)), np.zeros(3))
    with pytest.raises(ValueError, match="nonzero"):
        ftjam.branch_jacobian([[0, 0, 0]], [[0, 0, 0]], np.zeros(3))
    with pytest.raises(ValueError, match="at least one"):
        ftjam.branch_jacobian(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(3))


@given(branch_jacobians(), st.integers(0, 5))
def test_reduce_then_insert_restores_the_branch(J, j):
    Jr = ftjam.reduced_jacobian(J, j)
    assert Jr.shape == (6, 5)
    np.testing.assert_array_equal(ftjam.insert_backup_column(Jr, J[:, j], j), J)
    np.testing.assert_array_equal(ftjam.replace_column(J, j, J[:, j]), J)


@given(branch_jacobians(), st.integers(0, 5), arrays(5))
def test_admissibility_after_jam(J, j, rates):
    """After a jam the branch reaches exactly the twists orthogonal to the constraint wrench."""
    assume(np.linalg.norm(rates) > 0.1)
    Jr = ftjam.reduced_jacobian(J, j)
    N = ftjam.constraint_wrench(J, j)
    inside = Jr @ rates
    assert ftjam.is_twist_admissible(Jr, inside, tol=1e-8)
    assert not ftjam.is_twist_admissible(Jr, inside + 1e-3 * N, tol=1e-8)
    assert ftjam.is_twist_admissible(J, N)  # the healthy branch reaches every twist


def test_split_active_passive():
    J = np.arange(36.0).reshape(6, 6)
    Ja, Jp = ftjam.split_active_passive(J, [2, 0])
    np.testing.assert_array_equal(Ja, J[:, [2, 0]])
    np.testing.assert_array_equal(Jp, J[:, [1, 3, 4, 5]])
    with pytest.raises(ValueError, match="active"):
        ftjam.split_active_passive(J, [0, 6])


@given(st.lists(branch_jacobians(), min_size=3, max_size=3), arrays(6))
def test_parallel_jacobian_maps_active_rates_to_the_twist(Js, xdot):
    """Each branch, driven by its own joint rates, produces the twist J_a qdot_a."""
    active = [[0, 2], [0, 2], [1, 4]]
    # J_a^{-1} stacks the active rows of the branch inverses (eq. 6), computed here directly;
    # when it is well conditioned, parallel_jacobian must succeed (no early exit on an error)
    inverse = np.vstack([np.linalg.inv(J)[a] for J, a in zip(Js, active, strict=True)])
    assume(np.linalg.cond(inverse) < MAX_COND)
    Ja = ftjam.parallel_jacobian(Js, active)
    np.testing.assert_allclose(Ja @ inverse, np.eye(6), atol=1e-6)
    qa = np.linalg.solve(Ja, xdot)
    # the active rates read off each branch's own inverse equal qa
    stacked = np.concatenate([np.linalg.solve(J, xdot)[a] for J, a in zip(Js, active, strict=True)])
    np.testing.assert_allclose(stacked, qa, rtol=1e-8, atol=1e-10)
    Jinv = ftjam.parallel_jacobian_inverse(Js, active)
    np.testing.assert_allclose(Jinv @ Ja, np.eye(6), atol=1e-8)


def test_parallel_jacobian_errors():
    eye = np.eye(6)
    with pytest.raises(ValueError, match="six actuated joints"):
        ftjam.parallel_jacobian([eye, eye], [[0, 1], [2, 3]])
    with pytest.raises(ValueError, match="one index list per branch"):
        ftjam.parallel_jacobian([eye, eye], [[0, 1, 2]])
    singular = eye.copy()
    singular[:, 5] = singular[:, 4]
    with pytest.raises(ValueError, match=r"branch_jacobians\[1\] is singular"):
        ftjam.parallel_jacobian([eye, singular], [[0, 1, 2], [3, 4, 5]])
    with pytest.raises(ValueError, match="J_a\\^-1"):
        ftjam.parallel_jacobian([eye, eye], [[0, 1, 2], [0, 1, 2]])
    with pytest.raises(ValueError, match=r"active\[0\]"):
        ftjam.parallel_jacobian([eye, eye], [[0, 1, 9], [3, 4, 5]])
    with pytest.raises(ValueError, match="at least one"):
        ftjam.parallel_jacobian([], [])


def test_actuation_singular_is_relative_above_one_and_absolute_below():
    """sigma_min <= TOL max(sigma_max, 1): just below the bound it is singular, just above it
    it is not (1% either side, so that no rounding of the SVD decides)."""
    from ftjam.checks import TOL
    from ftjam.jacobians import actuation_singular

    def diag(s_max, s_min):
        return np.diag([s_max] * 5 + [s_min])

    assert actuation_singular(diag(10.0, 0.99 * 10 * TOL))
    assert not actuation_singular(diag(10.0, 1.01 * 10 * TOL))
    assert actuation_singular(diag(1e-3, 0.99 * TOL))  # a small matrix: TOL is absolute
    assert not actuation_singular(diag(1e-3, 1.01 * TOL))
    stack = np.stack([diag(10.0, 0.99 * 10 * TOL), diag(10.0, 1.01 * 10 * TOL)])
    assert actuation_singular(stack).tolist() == [True, False]


@given(branch_jacobians(), branch_jacobians())
def test_parallel_jacobian_refuses_exactly_what_actuation_singular_flags(J1, J2):
    """One test of the actuation singularity: parallel_jacobian raises on a matrix, or a matrix
    of a stack, that actuation_singular flags, and succeeds on the others."""
    from ftjam.jacobians import actuation_singular

    cases = [([J1, J2], [[0, 1, 2], [3, 4, 5]]), ([J1, J2], [[0, 1, 2], [0, 1, 2]])]
    cases.append(([J1, J1], [[0, 1, 2], [0, 4, 5]]))  # a row twice: singular
    rows = np.stack([ftjam.parallel_jacobian_inverse(Js, act) for Js, act in cases])
    flags = actuation_singular(rows)
    assert flags.shape == (3,) and bool(flags[2])
    for (Js, act), M, flag in zip(cases, rows, flags, strict=True):
        assert bool(actuation_singular(M)) == bool(flag)
        if flag:
            with pytest.raises(ValueError, match="J_a\\^-1"):
                ftjam.parallel_jacobian(Js, act)
        else:
            np.testing.assert_allclose(ftjam.parallel_jacobian(Js, act) @ M, np.eye(6), atol=1e-6)


@pytest.mark.parametrize("branches, active", [(5, [[0]]), (None, [[0]]), ([np.eye(6)], 3)])
def test_parallel_jacobian_rejects_non_sequences(branches, active):
    with pytest.raises(ValueError, match="must be a sequence"):
        ftjam.parallel_jacobian(branches, active)
