"""Several jams at once: the ratio of k x k determinants against the literal determinants of J_a
(random spatial and planar manipulators, every catalogue model), its basis and frame invariance,
k = 1 against the single-jam functions, jams in several branches as the product, the planar
R-R-R ratio of triangle areas, and the errors.

The room ``ftjam.failure._jams``.
"""

import itertools

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

import ftjam
import ftjam.failure as F
from conftest import (
    MAX_COND,
    arrays,
    branch_counts,
    branch_kinds,
    fewer_examples,
    manipulators,
    rotations,
    unit_rows,
)

#: The identity must hold to this relative error against the literal determinants.
REL = 1e-10


def _literal_branch_ratio(J, jammed, columns):
    """``|det J'| / |det J|`` of the branch itself, columns replaced in place."""
    Jr = np.array(J, dtype=float)
    Jr[:, list(jammed)] = columns
    return abs(np.linalg.det(Jr) / np.linalg.det(J))


@st.composite
def planar_branch(draw):
    """A well-conditioned planar branch (3, 3): revolute joints or unit planar twists."""
    if draw(st.booleans()):
        points = draw(arrays((3, 2)))
        J = ftjam.branch_jacobian(np.ones(3), points, np.zeros(2))
    else:
        J = draw(unit_rows(3, 3)).T
    assume(np.linalg.cond(J) < MAX_COND)
    return J


@st.composite
def planar_manipulators(draw):
    """Planar manipulators: 1 to 3 branches, three active joints in all."""
    n = draw(st.integers(1, 3))
    Js = [draw(planar_branch()) for _ in range(n)]
    extra = draw(st.lists(st.integers(0, n - 1), min_size=3 - n, max_size=3 - n))
    counts = [1 + extra.count(b) for b in range(n)]
    active = [sorted(draw(st.permutations(range(3)))[:c]) for c in counts]
    inverse = np.vstack([np.linalg.inv(J)[a] for J, a in zip(Js, active, strict=True)])
    assume(np.linalg.cond(inverse) < MAX_COND)
    return Js, active


@st.composite
def jammed_manipulators(draw, planar=False):
    """A manipulator, a non-empty set of active joints jammed together and their backups."""
    if planar:
        Js, active = draw(planar_manipulators())
    else:
        Js, active = draw(manipulators(draw(branch_counts), draw(branch_kinds)))
    pairs = [(i, j) for i, a in enumerate(active) for j in a]
    jams = draw(st.lists(st.sampled_from(pairs), min_size=1, max_size=len(pairs), unique=True))
    # a branch with every joint jammed is not a jam of the branch; keep at least one free
    for i, J in enumerate(Js):
        assume(sum(1 for b, _ in jams if b == i) < J.shape[0])
    m = Js[0].shape[0]
    columns = draw(unit_rows(len(jams), m))
    return Js, active, jams, columns


@given(jammed_manipulators())
def test_spatial_ratio_equals_the_literal_determinants(case):
    Js, active, jams, columns = case
    literal = F.jams_ratio_det(Js, active, jams, columns)
    identity = F.jams_ratio_branches(Js, jams, columns, active=active)
    assume(identity > 1e-6)  # a restored branch near its singularity: the literal path is noise
    assert literal == pytest.approx(identity, rel=REL)


@given(jammed_manipulators(planar=True))
def test_planar_ratio_equals_the_literal_determinants(case):
    Js, active, jams, columns = case
    literal = F.jams_ratio_det(Js, active, jams, columns)
    identity = F.jams_ratio_branches(Js, jams, columns, active=active)
    assume(identity > 1e-6)
    assert literal == pytest.approx(identity, rel=REL)


@given(st.sampled_from([3, 6]), st.data())
def test_one_branch_ratio_is_the_ratio_of_the_branch_determinants(m, data):
    J = data.draw(planar_branch()) if m == 3 else data.draw(manipulators(2))[0][0]
    k = data.draw(st.integers(1, m - 1))
    jammed = data.draw(st.permutations(range(m)))[:k]
    columns = data.draw(unit_rows(k, m)).T
    ratio = F.jams_ratio(J, jammed, columns)
    assume(ratio > 1e-6)
    assert ratio == pytest.approx(_literal_branch_ratio(J, jammed, columns), rel=REL)
    # one pose is a batch of one
    batched = F.batched_jams_ratio(J[None], jammed, columns[None])
    assert batched.shape == (1,) and batched[0] == pytest.approx(ratio, rel=1e-14)


@given(manipulators(2), st.data())
def test_wrench_basis_is_orthonormal_reciprocal_and_unique(case, data):
    J = case[0][0]
    k = data.draw(st.integers(1, 5))
    jammed = data.draw(st.permutations(range(6)))[:k]
    N = F.jam_wrenches(J, jammed)
    assert N.shape == (6, k)
    np.testing.assert_allclose(N.T @ N, np.eye(k), atol=1e-12)
    free = [c for c in range(6) if c not in jammed]
    np.testing.assert_allclose(N.T @ J[:, free], 0.0, atol=1e-10)
    X = N.T @ J[:, jammed]  # the convention: upper triangular with a positive diagonal
    np.testing.assert_allclose(np.tril(X, -1), 0.0, atol=1e-10)
    assert np.all(np.diag(X) > 0)
    assert F.jammed_determinant(J, jammed) == pytest.approx(np.prod(np.diag(X)), rel=1e-12)
    # the basis does not depend on the order of the free columns (which changes the SVD's)
    order = data.draw(st.permutations(free))
    Jp = J.copy()
    Jp[:, free] = J[:, order]
    np.testing.assert_allclose(F.jam_wrenches(Jp, jammed), N, atol=1e-9)


@given(manipulators(2), st.data(), arrays((4, 4), -2.0, 2.0))
def test_ratio_does_not_depend_on_the_basis_of_the_wrenches(case, data, X):
    J = case[0][0]
    k = data.draw(st.integers(1, 4))
    jammed = data.draw(st.permutations(range(6)))[:k]
    X = X[:k, :k]
    assume(abs(np.linalg.det(X)) > 0.05 and np.linalg.cond(X) < 1e3)
    columns = data.draw(unit_rows(k, 6)).T
    NX = F.jam_wrenches(J, jammed) @ X
    other = abs(np.linalg.det(NX.T @ columns)) / abs(np.linalg.det(NX.T @ J[:, jammed]))
    ratio = F.jams_ratio(J, jammed, columns)
    assume(ratio > 1e-6)
    assert other == pytest.approx(ratio, rel=1e-9)


@given(manipulators(3), st.data(), rotations, arrays(3, -2.0, 2.0))
def test_ratio_is_invariant_under_a_change_of_frame(case, data, R, t):
    J = case[0][0]
    jammed = data.draw(st.permutations(range(6)))[:2]
    columns = data.draw(unit_rows(2, 6)).T
    T = ftjam.twist_transform(R, t)
    before = F.jams_ratio(J, jammed, columns)
    assume(before > 1e-6)
    assert F.jams_ratio(T @ J, jammed, T @ columns) == pytest.approx(before, rel=1e-9)


@given(st.sampled_from([3, 6]), st.data())
def test_one_jam_is_the_single_jam_of_eq_12(m, data):
    J = data.draw(planar_branch()) if m == 3 else data.draw(manipulators(2))[0][0]
    j = data.draw(st.integers(0, m - 1))
    c = data.draw(unit_rows(1, m))[0]
    assert F.jams_ratio(J, [j], c[:, None]) == pytest.approx(
        ftjam.fault_tolerance_ratio(J, j, c), rel=1e-12, abs=1e-15
    )
    N = F.jam_wrenches(J, [j])[:, 0]
    np.testing.assert_allclose(np.abs(N), np.abs(ftjam.constraint_wrench(J, j)), atol=1e-10)
    assert N @ J[:, j] > 0  # the sense that makes N^T c_j positive
    assert F.jammed_determinant(J, [j]) == pytest.approx(ftjam.jammed_projection(J, j), rel=1e-12)


@given(manipulators(2), st.data())
def test_jams_in_two_branches_multiply(case, data):
    """The proof's claim: each branch's rows of J_a^-1 change on their own."""
    Js, active = case
    j0, j1 = data.draw(st.sampled_from(active[0])), data.draw(st.sampled_from(active[1]))
    c = data.draw(unit_rows(2, 6))
    product = ftjam.fault_tolerance_ratio(Js[0], j0, c[0]) * ftjam.fault_tolerance_ratio(
        Js[1], j1, c[1]
    )
    assume(product > 1e-6)
    literal = F.jams_ratio_det(Js, active, [(0, j0), (1, j1)], c)
    assert literal == pytest.approx(product, rel=REL)
    assert F.jams_ratio_branches(Js, [(1, j1), (0, j0)], c[::-1]) == pytest.approx(
        product, rel=1e-12
    )


@given(manipulators(3), st.data())
def test_batched_wrenches_are_the_single_ones_pose_by_pose(case, data):
    Js = np.stack(case[0])
    jammed = data.draw(st.permutations(range(6)))[:3]
    N = F.batched_jam_wrenches(Js, jammed)
    assert N.shape == (3, 6, 3)
    for p in range(3):
        np.testing.assert_allclose(N[p], F.jam_wrenches(Js[p], jammed), atol=1e-13)
    d = F.batched_jammed_determinants(Js, jammed)
    assert d.tolist() == pytest.approx([F.jammed_determinant(J, jammed) for J in Js], rel=1e-13)


# -- the catalogue -----------------------------------------------------------------------------


@pytest.mark.parametrize("name", ftjam.builtin_manipulators())
def test_every_catalogue_model_pairs_of_jams_match_the_literal_determinants(name):
    model = ftjam.builtin_manipulator(name)
    poses = model.sample_poses(3, seed=7)
    Js = model.branch_jacobians(poses)
    active = [list(a) for a in model.active]
    pairs = [(i, j) for i, a in enumerate(active) for j in a]
    rng = np.random.default_rng(11)
    checked = 0
    for p in range(len(poses)):
        for jams in itertools.combinations(pairs, 2):
            columns = rng.normal(size=(2, 6))
            literal = F.jams_ratio_det(list(Js[p]), active, jams, columns)
            identity = F.jams_ratio_branches(list(Js[p]), jams, columns, active=active)
            assert literal == pytest.approx(identity, rel=REL)
            if jams[0][0] == jams[1][0]:  # one branch: the 2 x 2 determinants
                i = jams[0][0]
                one = F.jams_ratio(Js[p, i], [jams[0][1], jams[1][1]], columns.T)
                assert one == pytest.approx(identity, rel=1e-12)
            checked += 1
    assert checked == len(poses) * len(pairs) * (len(pairs) - 1) // 2


def test_the_paper_example_has_pairs_in_one_branch():
    """The paper's example has two active joints per branch: three pairs in one branch."""
    model = ftjam.builtin_manipulator("paper-3rrrs")
    assert [len(a) for a in model.active] == [2, 2, 2]


# -- the plane: triangle areas -----------------------------------------------------------------


def _cross(a, b):
    return a[0] * b[1] - a[1] * b[0]


@given(arrays((3, 2)), arrays((2, 2)), arrays(2))
def test_planar_rrr_two_jams_is_a_ratio_of_triangle_areas_not_the_product(A, Bk, P):
    """R-R-R branch with joints at A0, A1, A2; joints 1 and 2 jam, backups at B1, B2.

    det J is twice the signed area of the triangle of the joints (P drops out), so the double
    ratio is area(A0 B1 B2) / area(A0 A1 A2), each single ratio replaces one vertex, and the
    difference is the product of the two cross areas (a 2-D Pluecker identity):
    s1 s2 - s12 = [b1, a1] [a2, b2] / [a1, a2]^2 (vectors from A0).
    """
    a1, a2 = A[1] - A[0], A[2] - A[0]
    b1, b2 = Bk[0] - A[0], Bk[1] - A[0]
    area = _cross(a1, a2)
    assume(abs(area) > 0.05)
    J = ftjam.branch_jacobian(np.ones(3), A, P)
    assume(np.linalg.cond(J) < MAX_COND)
    cols = [ftjam.planar_revolute_column(P - B) for B in Bk]
    s1, s2, s12 = _cross(b1, a2) / area, _cross(a1, b2) / area, _cross(b1, b2) / area
    assert ftjam.fault_tolerance_ratio(J, 1, cols[0]) == pytest.approx(abs(s1), rel=1e-9, abs=1e-12)
    assert ftjam.fault_tolerance_ratio(J, 2, cols[1]) == pytest.approx(abs(s2), rel=1e-9, abs=1e-12)
    double = F.jams_ratio(J, [1, 2], np.column_stack(cols))
    assert double == pytest.approx(abs(s12), rel=1e-9, abs=1e-12)
    cross = _cross(b1, a1) * _cross(a2, b2) / area**2
    assert s1 * s2 - s12 == pytest.approx(cross, rel=1e-9, abs=1e-12)
    # not the product: unless a backup lies on the line from A0 through the joint it replaces
    # (a cross area zero), or the signs conspire (s12 = -s1 s2)
    assume(abs(cross) > 1e-3 and abs(cross - 2 * s1 * s2) > 1e-3)
    product = ftjam.fault_tolerance_ratio(J, 1, cols[0]) * ftjam.fault_tolerance_ratio(
        J, 2, cols[1]
    )
    assert abs(double - product) > 1e-4


@given(arrays((3, 2)), arrays(2), st.floats(-2.0, 2.0), st.floats(-2.0, 2.0))
def test_planar_double_is_the_product_when_a_backup_is_on_the_line_of_its_joint(A, P, t1, u):
    a1, a2 = A[1] - A[0], A[2] - A[0]
    assume(abs(_cross(a1, a2)) > 0.05)
    J = ftjam.branch_jacobian(np.ones(3), A, P)
    assume(np.linalg.cond(J) < MAX_COND)
    B1 = A[0] + t1 * a1  # on the line A0 A1
    B2 = A[0] + u * a1 + 0.5 * a2  # anywhere
    cols = np.column_stack([ftjam.planar_revolute_column(P - B) for B in (B1, B2)])
    product = ftjam.fault_tolerance_ratio(J, 1, cols[:, 0]) * ftjam.fault_tolerance_ratio(
        J, 2, cols[:, 1]
    )
    assert F.jams_ratio(J, [1, 2], cols) == pytest.approx(product, rel=1e-9, abs=1e-12)


# -- where a second backup must not go ---------------------------------------------------------


@given(manipulators(2), st.data())
@fewer_examples(2)
def test_ratio_is_zero_when_the_backups_and_the_free_wrenches_are_dependent(case, data):
    Js, active = case
    J = Js[0]
    jammed = data.draw(st.permutations(range(6)))[:2]
    free = [c for c in range(6) if c not in jammed]
    c1 = data.draw(unit_rows(1, 6))[0]
    w = data.draw(arrays(4))
    c2 = 0.7 * c1 + J[:, free] @ w  # the second backup in the span of the first and the free
    assert F.jams_ratio(J, jammed, np.column_stack([c1, c2])) == pytest.approx(0.0, abs=1e-9)
    if all(j in active[0] for j in jammed):
        assert F.jams_ratio_det(Js, active, [(0, jammed[0]), (0, jammed[1])], [c1, c2]) == 0.0


# -- errors ------------------------------------------------------------------------------------


def test_jams_errors():
    J = np.eye(6)
    with pytest.raises(ValueError, match="jammed must not repeat an index"):
        F.jams_ratio(J, [1, 1], np.ones((6, 2)))
    with pytest.raises(ValueError, match="jammed = 6 is out of range"):
        F.jams_ratio(J, [0, 6], np.ones((6, 2)))
    with pytest.raises(ValueError, match="jammed must be a sequence"):
        F.jam_wrenches(J, 2)
    with pytest.raises(ValueError, match="jammed must leave at least one joint"):
        F.jam_wrenches(np.eye(3), [0, 1, 2])
    with pytest.raises(ValueError, match=r"columns must have shape \(6, 2\)"):
        F.jams_ratio(J, [0, 1], np.ones((6, 3)))
    with pytest.raises(ValueError, match="J must be square"):
        F.jams_ratio(np.ones((6, 5)), [0, 1], np.ones((6, 2)))
    singular = J.copy()
    singular[:, 0] = singular[:, 1]
    with pytest.raises(ValueError, match="J is singular"):
        F.jams_ratio(singular, [2, 3], np.ones((6, 2)))
    with pytest.raises(ValueError, match="J is singular"):
        F.jams_ratio(singular, [0, 1], np.ones((6, 2)))  # the jammed columns are dependent
    batch = np.stack([J, singular])
    with pytest.raises(ValueError, match=r"J\[1\] is singular"):
        F.batched_jam_wrenches(batch, [3, 4])
    with pytest.raises(ValueError, match=r"J must have shape \(P, 6, 6\)"):
        F.batched_jams_ratio(np.ones((2, 6, 5)), [0], np.ones((2, 6, 1)))
    with pytest.raises(ValueError, match=r"columns must have shape \(2, 6, 1\)"):
        F.batched_jams_ratio(np.stack([J, J]), [0], np.ones((6, 1)))
    Js, active = [J, J], [[0, 1, 2], [3, 4, 5]]
    with pytest.raises(ValueError, match="must be an active joint of branch 0"):
        F.jams_ratio_det(Js, active, [(0, 0), (0, 4)], np.ones((2, 6)))
    with pytest.raises(ValueError, match="jams must not repeat"):
        F.jams_ratio_det(Js, active, [(0, 0), (0, 0)], np.ones((2, 6)))
    with pytest.raises(ValueError, match="jams\\[0\\] must be a \\(branch, joint\\) pair"):
        F.jams_ratio_det(Js, active, [(0, 0, 1)], np.ones((1, 6)))
    with pytest.raises(ValueError, match="jams\\[1\\] branch = 2 is out of range"):
        F.jams_ratio_branches(Js, [(0, 0), (2, 0)], np.ones((2, 6)))
    with pytest.raises(ValueError, match=r"columns must have shape \(2, 6\)"):
        F.jams_ratio_branches(Js, [(0, 0), (1, 3)], np.ones((6, 2)))
    with pytest.raises(ValueError, match="jams must name at least one"):
        F.jams_ratio_branches(Js, [], np.ones((0, 6)))
    with pytest.raises(ValueError, match="active must give one index list per branch"):
        F.jams_ratio_branches(Js, [(0, 0)], np.ones((1, 6)), active=[[0]])
