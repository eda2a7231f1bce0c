"""Products of exponentials: the home configuration, the link frames, the chains' points."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import ftjam
from conftest import arrays, rotations, unit_rows

CATALOGUE = {name: ftjam.builtin_manipulator(name) for name in ftjam.builtin_manipulators()}


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_home_is_the_home_configuration(name):
    model = CATALOGUE[name]
    q = model.inverse_kinematics(model.home_pose)
    np.testing.assert_allclose(q, model._home_q, atol=1e-12)
    np.testing.assert_allclose(model.forward_kinematics(q).P, [model.home_pose[3:]] * len(q),
                               atol=1e-12)  # fmt: skip


def test_gough_stewart_leg_readings_are_lengths():
    model = CATALOGUE["gough-stewart"]
    pose = model.home_pose + [4.0, -3.0, 6.0, 0.02, -0.01, 0.03]
    q = model.inverse_kinematics(pose)
    ch = model.chains(pose)
    legs = np.linalg.norm(ch.points[:, 3] - ch.points[:, 0], axis=1)  # S centre - U centre
    np.testing.assert_allclose(q[:, 2], legs, atol=1e-12)


def test_link_frames_move_rigidly_with_their_links():
    model = CATALOGUE["6-rus"]
    pose = model.home_pose + [3.0, 2.0, -4.0, 0.01, 0.02, -0.01]
    axes, points = model.joint_axes_points(pose)
    for k in range(1, 7):
        origin, R = model.link_frame(pose, k, branch=2)
        np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
    # joint k's axis is its home axis carried by link k (the link before it moves it)
    for k in range(6):
        origin, R = model.link_frame(pose, k, branch=2)
        home = model.description.branches[2]
        np.testing.assert_allclose(axes[2, k], R @ home.axes[k], atol=1e-12)
        np.testing.assert_allclose(points[2, k], origin + R @ home.points[k], atol=1e-12)


def _poe_of_chains(model, pose):
    """``products_of_exponentials`` of the model's chains at ``pose`` as reference (theta = 0)."""
    from ftjam.kinematics import products_of_exponentials

    ch = model.chains(pose)
    n = model.n_branches
    prismatic = np.array([[t == "P" for t in types] for types in model.joint_types])
    return products_of_exponentials(
        np.zeros((n, 6)), ch.axes, ch.points, prismatic, ch.R[0], ch.P[0], model.base_points
    ), ch


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_the_products_of_exponentials_are_a_dataclass_of_the_chains(name):
    from dataclasses import fields

    from ftjam.kinematics import ChainKinematics

    model = CATALOGUE[name]
    fk, ch = _poe_of_chains(model, model.home_pose)
    assert isinstance(fk, ChainKinematics)
    assert [f.name for f in fields(fk)] == ["axes", "points", "R", "P", "link_R", "link_t"]
    np.testing.assert_allclose(fk.P, ch.P, atol=1e-12)
    np.testing.assert_allclose(fk.points, ch.points, atol=1e-12)
    one = fk.take([1])
    for f in fields(fk):
        np.testing.assert_array_equal(getattr(one, f.name), getattr(fk, f.name)[[1]])
    batch = fk.reshape((1, model.n_branches))
    assert batch.link_R.shape == (1, model.n_branches, 7, 3, 3)
    assert ChainKinematics(fk.axes, fk.points, fk.R, fk.P).take(0).link_t is None


def test_the_old_dictionary_access_warns_and_gives_the_attribute():
    model = CATALOGUE["paper-3rrrs"]
    fk, _ = _poe_of_chains(model, model.home_pose)
    with pytest.warns(DeprecationWarning, match=r"\.P"):
        np.testing.assert_array_equal(fk["P"], fk.P)
    with pytest.warns(DeprecationWarning), pytest.raises(KeyError, match="J"):
        fk["J"]


# -- one chain: the fast path gives the batched path's numbers to the last bit ------------------


@st.composite
def _one_chain(draw):
    """One chain of six joints (unit axes, points, some prismatic), joint values and platform."""
    axes = draw(unit_rows(6))
    points = draw(arrays((6, 3)))
    prismatic = np.array(draw(st.lists(st.booleans(), min_size=6, max_size=6)))
    theta = draw(arrays((1, 6), -4.0, 4.0))
    M_R = draw(rotations)
    M_p, base = draw(arrays(3)), draw(arrays(3))
    return theta, axes[None], points[None], prismatic[None], base[None], M_R, M_p


@given(_one_chain(), st.booleans())
def test_one_chain_is_computed_bit_for_bit_as_in_a_batch(chain, links):
    """``_poe`` of one chain (Python floats, the Newton steps of the simulation) and the batched
    numpy path give identical arrays, prismatic joints and the link frames included."""
    from ftjam.kinematics._forward import _poe_batch, _poe_one

    one = _poe_one(*chain, links=links)
    batch = _poe_batch(*chain, links=links)
    for name in ("axes", "points", "R", "P", "link_R", "link_t"):
        got, want = getattr(one, name), getattr(batch, name)
        if want is None:
            assert got is None, name
            continue
        assert got.shape == want.shape and got.dtype == want.dtype, name
        np.testing.assert_array_equal(got, want, err_msg=name, strict=True)
        # the same bits, signed zeros too
        assert np.array_equal(np.signbit(got), np.signbit(want)), name
