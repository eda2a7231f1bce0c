"""The path of task poses: its checks, its twists, two generated paths, the jam's instant.

Poses ``(T, 6)`` at increasing times ``(T,)``; between the instants the path is the cubic
spline through the poses, and its derivative at each instant is the platform's twist
(:func:`path_twists`). :func:`line_path` and :func:`circle_path` make paths across a model's
workspace.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.spatial.transform import Rotation, RotationSpline

from ..checks import check_array, check_count, check_number
from ..kinematics import ParallelManipulator

__all__ = ["path_twists", "line_path", "circle_path"]


def _check_path(poses, times, dim=6):
    poses = check_array(poses, "poses", shape=(None, dim))
    times = check_array(times, "times", shape=(None,))
    if poses.shape[0] < 2:
        raise ValueError(f"poses must hold at least 2 instants, got {poses.shape[0]}")
    if times.shape[0] != poses.shape[0]:
        raise ValueError(
            f"times must give one time per pose: {times.shape[0]} times for {poses.shape[0]} poses"
        )
    steps = np.diff(times)
    if np.any(steps <= 0):
        k = int(np.flatnonzero(steps <= 0)[0])
        raise ValueError(
            f"times must increase strictly, but times[{k + 1}] = {times[k + 1]!r} <= "
            f"times[{k}] = {times[k]!r}"
        )
    return poses, times


def path_twists(poses, times):
    r"""The twists ``[omega; v_P]`` of the spline path through the poses at the given times.

    The platform point follows the cubic spline of the positions
    (:class:`scipy.interpolate.CubicSpline`), the rotation the rotation spline of the rotations
    (:class:`scipy.spatial.transform.RotationSpline`, whose rate is in the platform's frame and
    is turned into the world frame here):

    .. math::

        \boldsymbol\omega(t_k) = R(t_k)\,\boldsymbol\omega_{body}(t_k),\qquad
        \mathbf{v}_P(t_k) = \dot{P}(t_k)

    Parameters
    ----------
    poses : array_like, shape (T, 6)
        ``[theta_x, theta_y, theta_z, p_x, p_y, p_z]`` (degrees, metres), ``T >= 2``.
    times : array_like, shape (T,)
        Strictly increasing, seconds.

    Returns
    -------
    numpy.ndarray, shape (T, 6)
        ``omega`` in radians per second (world frame), ``v_P`` in metres per second.

    Examples
    --------
    >>> t = np.linspace(0.0, 1.0, 11)
    >>> poses = np.column_stack([0 * t, 0 * t, 90 * t, 0.2 * t, 0 * t, 0.4 + 0 * t])
    >>> np.round(path_twists(poses, t)[5], 6) + 0.0
    array([0.      , 0.      , 1.570796, 0.2     , 0.      , 0.      ])
    """
    poses, times = _check_path(poses, times)
    R = Rotation.from_euler("xyz", poses[:, :3], degrees=True)
    omega = R.apply(RotationSpline(times, R)(times, 1))
    v = CubicSpline(times, poses[:, 3:], axis=0)(times, 1)
    return np.concatenate([omega, v], axis=1) + 0.0


def _workspace_centre(model):
    low, high = model.workspace
    return (low + high) / 2, (high - low) / 2


def line_path(model, n=200, duration=10.0, fraction=0.6):
    """A straight path of the platform across the workspace, starting and ending at rest.

    The platform point moves along ``x`` through the centre of the model's documented workspace
    box, from ``-fraction`` to ``+fraction`` of its half-width, while the platform turns about
    ``z`` by ``fraction`` of half the box's ``theta_z`` range; the path parameter is
    ``s = (1 - cos(pi t / duration)) / 2`` (zero speed at both ends).

    Parameters
    ----------
    model : ParallelManipulator
    n : int, optional
        Number of instants (at least 2).
    duration : float, optional
        Seconds.
    fraction : float, optional
        Part of the workspace half-widths that the path spans, in ``(0, 1]``.

    Returns
    -------
    poses : numpy.ndarray, shape (n, 6)
    times : numpy.ndarray, shape (n,)

    Examples
    --------
    >>> from ftjam.model import example_manipulator
    >>> poses, times = line_path(example_manipulator(), n=5)
    >>> np.round(poses[[0, -1], 3], 3).tolist(), float(times[-1])
    ([-0.06, 0.06], 10.0)
    """
    n, duration, fraction = _path_args(model, n, duration, fraction)
    centre, half = _workspace_centre(model)
    times = np.linspace(0.0, duration, n)
    s = (1.0 - np.cos(np.pi * times / duration)) / 2.0
    u = fraction * (2.0 * s - 1.0)
    poses = np.tile(centre, (n, 1))
    poses[:, 3] += u * half[3]
    poses[:, 2] += 0.5 * u * half[2]
    return poses, times


def circle_path(model, n=200, duration=10.0, fraction=0.5):
    """A closed path: the platform point on a horizontal circle, the platform tilting with it.

    The platform point runs once round the ellipse of half-axes ``fraction`` times the
    workspace box's half-widths in ``x`` and ``y`` about its centre, at constant speed, while
    the platform tilts by ``fraction / 2`` of the box's half-ranges of ``theta_x`` and
    ``theta_y`` (a wobble in phase with the circle).

    Parameters
    ----------
    model : ParallelManipulator
    n : int, optional
        Number of instants (at least 2); the last one closes the circle.
    duration : float, optional
        Seconds for one turn.
    fraction : float, optional
        Part of the workspace half-widths that the path spans, in ``(0, 1]``.

    Returns
    -------
    poses : numpy.ndarray, shape (n, 6)
    times : numpy.ndarray, shape (n,)

    Examples
    --------
    >>> import ftjam
    >>> poses, times = circle_path(ftjam.builtin_manipulator("gough-stewart"), n=9)
    >>> np.round(poses[2, 3:], 3).tolist()
    [0.0, 0.025, 0.5]
    """
    n, duration, fraction = _path_args(model, n, duration, fraction)
    centre, half = _workspace_centre(model)
    times = np.linspace(0.0, duration, n)
    phase = 2.0 * np.pi * times / duration
    poses = np.tile(centre, (n, 1))
    poses[:, 3] += fraction * half[3] * np.cos(phase)
    poses[:, 4] += fraction * half[4] * np.sin(phase)
    poses[:, 0] += 0.5 * fraction * half[0] * np.sin(phase)
    poses[:, 1] -= 0.5 * fraction * half[1] * np.cos(phase)
    return poses + 0.0, times


def _path_args(model, n, duration, fraction):
    if not isinstance(model, ParallelManipulator):
        raise ValueError(f"model must be a ParallelManipulator, got {type(model).__name__}")
    n, duration = _check_instants(n, duration)
    fraction = check_number(fraction, "fraction", "number in (0, 1]")
    if not 0 < fraction <= 1:
        raise ValueError(f"fraction must lie in (0, 1], got {fraction!r}")
    return n, duration, fraction


def _check_instants(n, duration):
    """A generated path's number of instants (at least 2) and its positive duration."""
    n = check_count(n, "n")
    if n < 2:
        raise ValueError(f"n must be at least 2 instants, got {n}")
    duration = check_number(duration, "duration", "positive number of seconds", minimum=0)
    if duration <= 0:
        raise ValueError(f"duration must be a positive number of seconds, got {duration!r}")
    return n, duration


def _jam_instant(times, poses, at):
    """The first instant in service with the backup, and the pose at the time of the jam."""
    at = check_number(at, "at", "time in seconds")
    if not times[0] <= at <= times[-1]:
        raise ValueError(
            f"at = {at!r} must lie within the path's times [{times[0]!r}, {times[-1]!r}]"
        )
    k = int(np.searchsorted(times, at, side="left"))
    if times[k] == at:
        return k, at, poses[k].copy()
    w = (at - times[k - 1]) / (times[k] - times[k - 1])
    return k, at, (1.0 - w) * poses[k - 1] + w * poses[k]
