"""Tests of ftjam.symbolic._poe: the chain of any description by products of exponentials."""

from __future__ import annotations

import numpy as np
import pytest

from ftjam import symbolic as S


@pytest.mark.parametrize("name", ["gough-stewart", "6-rus", "paper-3rrrs"])
def test_poe_chain_of_a_description_is_the_model_chain(name):
    import ftjam

    model = ftjam.builtin_manipulator(name)
    pose = model.sample_poses(1, seed=5)[0]
    i = model.n_branches - 1
    theta = model.inverse_kinematics(pose)[i] - model.description.branches[i].home_joint_values
    J = model.branch_jacobians(pose)[i]
    for k in (0, 2, 5):
        ch = S.poe_chain_expr(model, i, values={j: theta[j] for j in range(6) if j != k})
        at = {ch.theta[k]: float(theta[k])}
        np.testing.assert_allclose(np.array(ch.P.subs(at), dtype=float)[:, 0], pose[3:],
                                   atol=1e-12)  # fmt: skip
        col = S.poe_branch_jacobian_by_differentiation(ch, [k]).subs(at)
        np.testing.assert_allclose(np.array(col, dtype=float)[:, 0], J[:, k], atol=1e-12)


def test_poe_chain_input_errors():
    with pytest.raises(ValueError, match="model must be a ParallelManipulator"):
        S.poe_chain_expr("gough-stewart")
    with pytest.raises(ValueError, match="chain must be a PoeChainExpr"):
        S.poe_branch_jacobian_by_differentiation(None)
