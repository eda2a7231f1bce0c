r"""The classroom notebook's logic: slider values in, the numbers and the hemisphere map out.

The interactive notebook (``notebooks/interactive.ipynb``) moves six sliders (the pose), picks
the jammed joint and the backup location, and shows what the method of the paper computes for
branch 1 of the example manipulator at that pose:

* the constraint wrench :math:`N` of the jam, eq. (7), the row :math:`B` and the jammed
  projection :math:`d` of the failure case, eqs. (8)-(10), the optimal axis
  :math:`\mathbf a_r = B^T/\lVert B\rVert`, eq. (11), and its ratio :math:`f`, eq. (12);
* the ratio :math:`f(\mathbf a) = |B\mathbf a|/d` over every axis direction, drawn on the upper
  hemisphere (an axis and its opposite are the same line), with the axis set :math:`S` of the
  branch's active joints at that pose, eq. (13), and their resultant :math:`\mathbf s_{opt}`,
  eq. (18).

Everything here is plain functions, tested without a browser:
:func:`interactive_state` maps the slider values to an :class:`InteractiveState`,
:func:`format_state` prints its numbers and :func:`~ftjam.plotting.plot_interactive_state`
draws it. :func:`ftjam.widgets.build_widgets` wires them to ``ipywidgets`` sliders.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .checks import TOL, canonical_sign, check_index
from .combination import CombineResult, combine
from .failure import axis_ratio, constraint_wrench, failure_case
from .model import ACTIVE, EXAMPLE_POSE, default_backup_locations, example_manipulator

__all__ = [
    "POSE_NAMES",
    "SLIDER_RANGES",
    "InteractiveState",
    "interactive_state",
    "format_state",
]

#: The six pose coordinates, in the order of a pose: degrees, then metres.
POSE_NAMES = ("theta_x", "theta_y", "theta_z", "p_x", "p_y", "p_z")

#: Slider ranges ``(min, max, step)`` of the pose coordinates, about the example pose.
SLIDER_RANGES = {
    "theta_x": (-20.0, 20.0, 1.0),
    "theta_y": (-20.0, 20.0, 1.0),
    "theta_z": (-20.0, 20.0, 1.0),
    "p_x": (-0.08, 0.08, 0.005),
    "p_y": (-0.08, 0.08, 0.005),
    "p_z": (0.34, 0.48, 0.005),
}


@dataclass(frozen=True)
class InteractiveState:
    r"""What the interactive notebook shows for one setting of its sliders.

    Attributes
    ----------
    pose : tuple of float
        ``(theta_x, theta_y, theta_z, p_x, p_y, p_z)``, degrees and metres.
    joint : int
        The jammed joint of branch 1 (0-based: the paper's joint 1 is 0).
    location : str
        Name of the backup location (one of :func:`ftjam.model.default_backup_locations`).
    N : numpy.ndarray, shape (6,)
        Constraint wrench of the jam, eq. (7).
    B : numpy.ndarray, shape (3,)
        Row of the failure case, eq. (10).
    d : float
        :math:`|N^T\mathbf c_j|`, the denominator of eq. (12).
    a_r : numpy.ndarray, shape (3,), or None
        Optimal axis, eq. (11), in the canonical sense of :func:`~ftjam.checks.canonical_sign`
        (first non-negligible component positive); None when :math:`B = 0` (no axis at this
        location restores the branch).
    f : float
        Ratio of eq. (12) at ``a_r`` (:math:`\lVert B\rVert/d`; 0 when :math:`B = 0`).
    result : CombineResult or None
        The combination, eqs. (13)-(20), of the failure cases of every active joint of branch 1
        at this pose; None when a case has :math:`B = 0`.
    """

    pose: tuple
    joint: int
    location: str
    N: np.ndarray
    B: np.ndarray
    d: float
    a_r: np.ndarray | None
    f: float
    result: CombineResult | None


def _location(name, model):
    locations = {loc.name: loc for loc in default_backup_locations(model.geometry)}
    if name not in locations:
        raise ValueError(f"location must be one of {sorted(locations)}, got {name!r}")
    return locations[name]


def interactive_state(
    theta_x=EXAMPLE_POSE[0],
    theta_y=EXAMPLE_POSE[1],
    theta_z=EXAMPLE_POSE[2],
    p_x=EXAMPLE_POSE[3],
    p_y=EXAMPLE_POSE[4],
    p_z=EXAMPLE_POSE[5],
    joint=0,
    location="A",
    model=None,
):
    r"""The failure case of branch 1 at a pose, and the combination of its active joints.

    Parameters
    ----------
    theta_x, theta_y, theta_z : float
        Platform orientation, degrees (the defaults are the example pose of Section 4).
    p_x, p_y, p_z : float
        Platform point :math:`P`, metres.
    joint : int, optional
        The jammed active joint of branch 1, 0-based: 0 (the paper's joint 1) or 2 (joint 3).
    location : str, optional
        Backup location name (``"A"``: the base corner, the paper's choice).
    model : ParallelManipulator, optional
        The manipulator (the example's if omitted).

    Returns
    -------
    InteractiveState

    Raises
    ------
    ValueError
        If the pose is not reachable (or a branch is singular there), the joint is not an active
        joint of branch 1, or the location is unknown.

    Examples
    --------
    >>> s = interactive_state()
    >>> s.joint, s.location, round(s.f, 3)
    (0, 'A', 1.294)
    >>> interactive_state(joint=1)
    Traceback (most recent call last):
    ...
    ValueError: joint must be an active joint of branch 1, one of [0, 2], got 1
    """
    model = example_manipulator() if model is None else model
    pose = tuple(float(x) for x in (theta_x, theta_y, theta_z, p_x, p_y, p_z))
    for name, value in zip(POSE_NAMES, pose, strict=True):
        if not np.isfinite(value):
            raise ValueError(f"{name} must be finite, got {value!r}")
    joint = check_index(joint, 6, "joint")
    active = list(ACTIVE[0])
    if joint not in active:
        raise ValueError(f"joint must be an active joint of branch 1, one of {active}, got {joint}")
    loc = _location(location, model)
    J = model.branch_jacobians(pose)[0]  # raises ValueError if unreachable or singular
    p_r, R_r = loc.p_r(model, pose), loc.R_r(model, pose)
    N = constraint_wrench(J, joint)
    cases = {j: failure_case(J, j, p_r, R_r) for j in active}
    B, d = cases[joint]
    norm_B = float(np.linalg.norm(B))
    if norm_B > TOL:
        a_r = canonical_sign(B / norm_B)  # the sense rule, as every axis the package returns
        f = axis_ratio(B, d, a_r)
    else:
        a_r, f = None, 0.0
    rows = [cases[j][0] for j in active]
    if min(np.linalg.norm(row) for row in rows) > TOL:
        result = combine(rows, [cases[j][1] for j in active])
    else:
        result = None
    return InteractiveState(pose, joint, loc.name, N, np.asarray(B), float(d), a_r, f, result)


def _fmt(x):
    return "[" + ", ".join(f"{v:+.3f}" for v in np.round(np.asarray(x, dtype=float), 3) + 0.0) + "]"


def format_state(state):
    """The numbers of an :class:`InteractiveState` as text, rounded to three decimals.

    Parameters
    ----------
    state : InteractiveState

    Returns
    -------
    str
        One line each for the pose, N, B, d, a_r (with the sense of eq. (11) it is, ``+B/|B|``
        or ``-B/|B|``: the canonical sense of :func:`ftjam.checks.canonical_axis`) and f, and
        s_opt and f_opt of the combination.

    Examples
    --------
    >>> print(format_state(interactive_state()).splitlines()[-3])
    f     = 1.294   (eq. 12, ratio at a_r)
    """
    if not isinstance(state, InteractiveState):
        raise ValueError(f"state must be an InteractiveState, got {type(state).__name__}")
    lines = [
        f"pose  = {_fmt(state.pose)}  (degrees, metres)",
        f"jam   : joint {state.joint} of branch 0 (the paper's joint {state.joint + 1} of "
        f"branch 1), backup at location {state.location}",
        f"N     = {_fmt(state.N)}   (eq. 7)",
        f"B     = {_fmt(state.B)}   (eq. 10)",
        f"d     = {state.d:.3f}",
    ]
    if state.a_r is None:
        lines.append("a_r   : none (B = 0: no axis at this location restores the branch)")
    else:
        # eq. (11) gives the line +-B^T/|B|; the library returns its canonical sense: say which
        sense = "+" if float(state.a_r @ state.B) > 0.0 else "-"
        lines.append(f"a_r   = {_fmt(state.a_r)}   (eq. 11: {sense}B/|B|, the canonical sense)")
    lines.append(f"f     = {state.f:.3f}   (eq. 12, ratio at a_r)")
    r = state.result
    if r is None:
        lines.append("s_opt : none (a case of branch 1 has B = 0 at this location)")
        lines.append("f_opt : none")
    else:
        note = "  (degenerate: senses by the sign rule)" if r.degenerate else ""
        lines.append(f"s_opt = {_fmt(r.s_opt)}   (eq. 18){note}")
        joints = ", ".join(str(j) for j in ACTIVE[0])
        paper = ", ".join(str(j + 1) for j in ACTIVE[0])
        lines.append(f"f_opt = {_fmt(r.f_opt)}   (eq. 19, joints {joints}: the paper's {paper})")
    return "\n".join(lines)
