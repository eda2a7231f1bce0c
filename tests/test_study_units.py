"""The design study in another unit of length: the same poses left out, the same decisions.

The same manipulator with every length multiplied by a factor (its description, its workspace
box and the poses) has the same nearly singular poses (the condition numbers of
:func:`ftjam.study.pose_conditions` are of unit-free Jacobians), and the study chooses the
same axes and ranks the locations alike.
"""

from __future__ import annotations

import numpy as np
import pytest
from units_helpers import FACTORS, scaled_model, scaled_poses, study_poses

import ftjam
from ftjam.study import COND_MAX, pose_conditions, run_study

CATALOGUE = {name: ftjam.builtin_manipulator(name) for name in ftjam.builtin_manipulators()}


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_the_condition_numbers_do_not_depend_on_the_unit_of_length(name):
    model = CATALOGUE[name]
    poses = study_poses(CATALOGUE[name])
    kappa = pose_conditions(model, poses)
    if name == "paper-3rrrs":
        assert (kappa > COND_MAX).sum() == 1  # the test has a pose to leave out
    for factor in FACTORS:
        scaled = scaled_model(name, factor)
        np.testing.assert_allclose(
            pose_conditions(scaled, scaled_poses(poses, factor)), kappa, rtol=1e-6
        )


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_the_study_does_not_depend_on_the_unit_of_length(name):
    """The same near-singular poses (counted and left out), the same ``s_opt`` of every branch
    and location (to 1e-6), the same cases restored and the same ranking of the locations."""
    model = CATALOGUE[name]
    poses = study_poses(CATALOGUE[name])
    ref = run_study(poses, model)
    if name == "paper-3rrrs":
        assert ref.near_singular.size == 1
    for factor in FACTORS:
        res = run_study(scaled_poses(poses, factor), scaled_model(name, factor))
        where = f"{name} x {factor:g}"
        np.testing.assert_array_equal(res.near_singular, ref.near_singular, err_msg=where)
        assert res.results.keys() == ref.results.keys()
        for key, r in ref.results.items():
            s = res.results[key]
            assert s.n_restored == r.n_restored, (where, key)
            if r.combined is not None and r.n_restored:
                np.testing.assert_allclose(
                    s.combined.s_opt, r.combined.s_opt, atol=1e-6, err_msg=f"{where} {key}"
                )
        for b in ref.branches:
            assert res.ranking(b) == ref.ranking(b), (where, b)
