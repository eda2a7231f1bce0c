r"""Directions: the one sense rule and the one Lambert map of axis lines.

A backup axis is a line: ``s`` and ``-s`` are the same revolute joint. Two conventions, each
written once here, turn a line into one vector and one point of a flat map; every axis the
package returns and every hemisphere map or widget uses them.

* **The sense rule** (:func:`~ftjam.checks.canonical_sign`,
  :func:`~ftjam.checks.canonical_axis`, from :mod:`ftjam.checks`): the sense whose first
  non-negligible component is positive.
* **The upper representative** (:func:`fold_to_upper`): the sense with ``s_z > 0``; on the
  equator (``|s_z| <= TOL``) the sense rule's. So the axis ``(-1, 1, 0)/sqrt(2)`` is
  ``(0.707, -0.707, 0)`` here and for :func:`~ftjam.checks.canonical_axis` alike.
* **Lambert's azimuthal equal-area projection** about the pole ``+z`` (:func:`lambert_project`
  and its inverse :func:`lambert_unproject`),

  .. math::

      (X, Y) = \frac{1}{\sqrt{1 + s_z}}\,(s_x, s_y), \qquad X^2 + Y^2 = 1 - s_z ,

  maps the upper hemisphere onto the unit disk (the pole to the centre, the equator to the rim)
  and keeps areas: equal areas of the disk are equal solid angles of directions.
* **Longitude and latitude** (:func:`direction_angles` and its inverse
  :func:`sphere_directions`): azimuth about ``z`` from ``+x`` towards ``+y`` and elevation, in
  degrees, the coordinates of the flat ratio maps (:func:`ftjam.plotting.sphere.plot_ratio_map`).

Examples
--------
>>> fold_to_upper([-1.0, 1.0, 0.0]).round(3).tolist(), canonical_axis([-1, 1, 0]).round(3).tolist()
([[0.707, -0.707, 0.0]], [0.707, -0.707, 0.0])
>>> lambert_project([-1.0, 1.0, 0.0]).round(3).tolist()
[[0.707, -0.707]]
"""

from __future__ import annotations

import numpy as np

from .checks import TOL, canonical_axis, canonical_sign, check_array

__all__ = [
    "canonical_sign",
    "canonical_axis",
    "unit_directions",
    "fold_to_upper",
    "lambert_project",
    "lambert_unproject",
    "direction_angles",
    "sphere_directions",
]


def unit_directions(s, name="s"):
    """``s`` as an (M, 3) array of unit rows.

    Parameters
    ----------
    s : array_like, shape (3,) or (M, 3)
        Directions, any nonzero length.
    name : str, optional
        The argument's name, used in the error message.

    Returns
    -------
    numpy.ndarray, shape (M, 3)

    Raises
    ------
    ValueError
        If a row is zero (its norm at most :data:`~ftjam.checks.TOL`), not finite, or not of
        length 3.

    Examples
    --------
    >>> unit_directions([0.0, 3.0, 4.0]).tolist()
    [[0.0, 0.6, 0.8]]
    """
    arr = check_array(s, name)
    if arr.ndim == 1:
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise ValueError(f"{name} must have shape (3,) or (M, 3), got {arr.shape}")
    norms = np.linalg.norm(arr, axis=1)
    if np.any(norms <= TOL):
        raise ValueError(
            f"{name} must hold nonzero directions; row {int(np.argmin(norms))} is a zero direction"
        )
    return arr / norms[:, None]


def fold_to_upper(s, name="s"):
    r"""The representative of each axis line ``+-s`` on the closed upper hemisphere.

    Parameters
    ----------
    s : array_like, shape (3,) or (M, 3)
        Directions (normalized here).
    name : str, optional
        The argument's name, used in the error message.

    Returns
    -------
    numpy.ndarray, shape (M, 3)
        Unit vectors with ``z > 0``, or on the equator (``|z| <= TOL``) with the first
        non-negligible of ``x, y`` positive (the sense rule, :func:`~ftjam.checks.canonical_sign`).

    Raises
    ------
    ValueError
        If a row is zero, non-finite or not of length 3.

    Examples
    --------
    >>> (fold_to_upper([[0.0, 0.0, -2.0], [-1.0, 0.0, 0.0]]) + 0.0).tolist()
    [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]
    """
    u = unit_directions(s, name)
    equator = np.abs(u[:, 2]) <= TOL
    return np.where(equator[:, None], canonical_sign(u), np.where(u[:, 2:] < 0, -u, u))


def lambert_project(s, name="s"):
    r"""Lambert equal-area coordinates of axis lines, on the unit disk.

    .. math::

        (X, Y) = \frac{(s_x, s_y)}{\sqrt{1 + s_z}}

    for the upper representative ``s`` of each line (:func:`fold_to_upper`).

    Parameters
    ----------
    s : array_like, shape (3,) or (M, 3)
        Directions of axis lines (any nonzero length, either sense).
    name : str, optional
        The argument's name, used in the error message.

    Returns
    -------
    numpy.ndarray, shape (M, 2)
        Points with ``X**2 + Y**2 = 1 - s_z <= 1``.

    Raises
    ------
    ValueError
        If a row is zero, non-finite or not of length 3.

    Examples
    --------
    >>> (lambert_project([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0]]).round(3) + 0.0).tolist()
    [[0.0, 0.0], [0.0, 1.0]]
    """
    u = fold_to_upper(s, name)
    # A line within TOL of the equator is on it: its z (of either sign, up to TOL) is read as 0,
    # so that it lands on the boundary circle, never outside the disk.
    return u[:, :2] / np.sqrt(1.0 + np.maximum(u[:, 2], 0.0))[:, None] + 0.0  # no -0.0


def lambert_unproject(X, Y, name="X, Y"):
    r"""The upper-hemisphere directions of Lambert map points (inverse of :func:`lambert_project`).

    .. math::

        s_z = 1 - (X^2 + Y^2), \qquad (s_x, s_y) = \sqrt{1 + s_z}\,(X, Y)

    Parameters
    ----------
    X, Y : array_like, same shape
        Points of the closed unit disk.
    name : str, optional
        The arguments' name, used in the error message.

    Returns
    -------
    numpy.ndarray, shape X.shape + (3,)

    Raises
    ------
    ValueError
        If the shapes differ, a value is not finite, or a point lies outside the unit disk
        (``X**2 + Y**2 > 1 + TOL``).

    Examples
    --------
    >>> lambert_unproject(0.0, 1.0).round(3).tolist()
    [0.0, 1.0, 0.0]
    """
    X = check_array(X, "X")
    Y = check_array(Y, "Y")
    if X.shape != Y.shape:
        raise ValueError(f"X and Y must have the same shape, got {X.shape} and {Y.shape}")
    rho2 = X**2 + Y**2
    if np.any(rho2 > 1.0 + TOL):
        raise ValueError(f"{name} must lie in the unit disk (X**2 + Y**2 <= 1)")
    z = 1.0 - np.minimum(rho2, 1.0)
    k = np.sqrt(1.0 + z)
    return np.stack([k * X, k * Y, z], axis=-1)


def direction_angles(a):
    """Longitude and latitude, in degrees, of unit directions (azimuth about z, elevation).

    Parameters
    ----------
    a : array_like, shape (3,) or (n, 3)

    Returns
    -------
    lon, lat : float or numpy.ndarray
        ``lon`` in ``(-180, 180]``, ``lat`` in ``[-90, 90]``.

    Examples
    --------
    >>> [round(float(x), 6) for x in direction_angles([0.0, 1.0, 1.0])]
    [90.0, 45.0]
    """
    a = np.asarray(a, dtype=float)
    single = a.ndim == 1
    a = check_array(np.atleast_2d(a), "a", shape=(None, 3))
    norms = np.linalg.norm(a, axis=1)
    if np.any(norms <= TOL):
        raise ValueError("a must hold nonzero directions")
    a = a / norms[:, None]
    lon = np.degrees(np.arctan2(a[:, 1], a[:, 0]))
    # arctan2, not arcsin: arcsin loses half the digits near the poles
    lat = np.degrees(np.arctan2(a[:, 2], np.hypot(a[:, 0], a[:, 1])))
    return (lon[0], lat[0]) if single else (lon, lat)


def sphere_directions(lon, lat):
    """Unit directions from longitude and latitude in degrees (the inverse of
    :func:`direction_angles`), broadcast over the inputs; last axis of the result has length 3.

    Parameters
    ----------
    lon : float or array_like
        Longitude in degrees, measured from ``+x`` towards ``+y``.
    lat : float or array_like
        Latitude in degrees, from ``-90`` (``-z``) to ``90`` (``+z``).

    Examples
    --------
    >>> np.round(sphere_directions(90.0, 0.0), 12)
    array([0., 1., 0.])
    """
    lon, lat = np.radians(np.asarray(lon, float)), np.radians(np.asarray(lat, float))
    return np.stack(
        [np.cos(lat) * np.cos(lon), np.cos(lat) * np.sin(lon), np.sin(lat) + 0.0 * lon], axis=-1
    )
