"""The words of a jam's pictures: titles, units, legends and alt texts, from the simulation.

Every figure and animation of a jam (:mod:`ftjam.plotting.animation`) names the model, the
branch, the jammed joint, the backup's location, kind and axis (:func:`jam_title`); its alt text
(:func:`jam_alt_text`) is generated from the numbers it plots, so that it describes the curve
actually drawn.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["jam_title", "jam_alt_text", "rate_units"]

#: The colour of the jam and of the released backup.
JAM_COLOR = "crimson"


def _planar(sim):
    return not hasattr(sim, "model")


def _num(x, digits=3):
    """A number with ``digits`` significant digits, never a negative zero."""
    text = f"{float(x):.{digits}g}"
    return text[1:] if text.startswith("-") and float(text) == 0.0 else text


def jam_title(sim):
    """The title of a jam's figures: model, branch, jammed joint, location, kind and axis.

    Parameters
    ----------
    sim : JamSimulation or PlanarJamSimulation

    Returns
    -------
    str
        Branches and joints 0-based, as the command line counts them; for the paper's example
        the paper's numbers follow in parentheses.

    Examples
    --------
    >>> from ftjam.planar import Planar3RRR
    >>> from ftjam.recovery import planar_circle_path, simulate_planar_jam
    >>> poses, times = planar_circle_path(Planar3RRR(), n=25)
    >>> sim = simulate_planar_jam(Planar3RRR(), poses, times, at=5.0, point=[0.25, -0.05])
    >>> for part in jam_title(sim).split("; "):
    ...     print(part)
    planar 3-RRR: base joint of branch 0 jams at t = 5 s
    revolute backup on the base at (0.25, -0.05) m
    """
    if _planar(sim):
        Q = ", ".join(_num(x) for x in sim.backup_point)
        return (
            f"planar 3-RRR: base joint of branch {sim.branch} jams at t = {_num(sim.jam_time)} s;"
            f" revolute backup on the base at ({Q}) m"
        )
    kind = "slider" if sim.backup_type == "P" else "revolute backup"
    axis = ", ".join(_num(x) for x in sim.axis)
    link = sim.model.link_index(sim.location.link)
    from .study import PAPER_MODEL

    paper = ""
    if sim.model.name == PAPER_MODEL:
        paper = f" (the paper's joint {sim.joint + 1} of its branch {sim.branch + 1})"
    return (
        f"{sim.model.name}: joint {sim.joint} of branch {sim.branch}{paper} jams at t = "
        f"{_num(sim.jam_time)} s; {kind} at {sim.location.name} (link {link}), axis [{axis}]"
        f" ({sim.axis_source})"
    )


def rate_units(sim):
    """The units of the actuated rates: one per slot, and the backup's (after the jam).

    Parameters
    ----------
    sim : JamSimulation or PlanarJamSimulation

    Returns
    -------
    slots : list of str
        ``"rad/s"`` or ``"m/s"`` for each actuated joint of the healthy manipulator.
    backup : str
    """
    if _planar(sim):
        return ["rad/s"] * sim.active_rates.shape[1], "rad/s"
    m = sim.model
    slots = [
        "m/s" if m.joint_types[i][j] == "P" else "rad/s"
        for i, act in enumerate(m.active)
        for j in act
    ]
    return slots, sim.backup_units[1]


def _det_series(sim):
    """The plotted ratio of determinants (unit-free in space) and its label."""
    if _planar(sim) or sim.unit == "1":
        return sim.det_ratio, "|det J_a| ratio"
    L = sim.model.length_scale
    return sim.unit_free_det_ratio, f"|det J_a| ratio,\nunit-free (L = {_num(L)} m)"


def jam_alt_text(sim, frames=None):
    """An alt text for a jam's strip or animation, generated from the plotted numbers.

    Parameters
    ----------
    sim : JamSimulation or PlanarJamSimulation
    frames : int, optional
        The number of drawings of the manipulator (a strip); omitted for an animation.

    Returns
    -------
    str
        What is drawn, the ratio of determinants before, at and after the jam (its smallest
        and largest values after it, and when), and the instants not followed.
    """
    ratio, _ = _det_series(sim)
    t = sim.times
    k = sim.jam_index
    after = np.arange(sim.T) >= k
    ok = after & np.isfinite(ratio)
    shown = (
        f"{frames} drawings of the manipulator along the path"
        if frames
        else "An animation of the manipulator along the path"
    )
    name = "the planar 3-RRR" if _planar(sim) else sim.model.name
    parts = [
        f"{shown} ({name}), the jammed joint marked by a red cross from t = "
        f"{_num(sim.jam_time)} s on and the backup drawn in red once released."
    ]
    if ok.any():
        lo = int(np.flatnonzero(ok)[np.argmin(ratio[ok])])
        hi = int(np.flatnonzero(ok)[np.argmax(ratio[ok])])
        at_jam = ratio[k] if np.isfinite(ratio[k]) else math.nan
        what = "the ratio of determinants"
        if not _planar(sim) and sim.unit != "1":
            what = f"the unit-free ratio of determinants (L = {_num(sim.model.length_scale)} m)"
        parts.append(
            f"Below, {what} is 1 before the jam, {_num(at_jam)} at it, and "
            f"after it lies between {_num(ratio[lo])} (at t = {_num(t[lo])} s) and "
            f"{_num(ratio[hi])} (at t = {_num(t[hi])} s)."
        )
    lost = np.flatnonzero(after & ~sim.followed)
    if lost.size:
        parts.append(
            f"From t = {_num(t[lost[0]])} s, {lost.size} instants are not followed: the curve "
            "breaks off there."
        )
    else:
        parts.append("Every instant after the jam is followed.")
    return " ".join(parts)


def _wrap(text, width=70):
    """A title on lines of at most ``width`` characters, broken after ``;``."""
    import textwrap

    return "\n".join(textwrap.wrap(text, width=width, break_on_hyphens=False))


def _rates(ax, sim, planar, t):
    """The actuated rates, each unit on its own axis: the backup's on a twin if it differs."""
    slot = sim.branch if planar else sim.slot
    units, backup_unit = rate_units(sim)
    n = sim.active_rates.shape[1]
    for s in range(n):
        if s != slot:
            label = "other actuators" if s == min(set(range(n)) - {slot}) else None
            ax.plot(t, sim.active_rates[:, s], color="0.65", lw=0.8, gid=f"rate {s}", label=label)
    healthy = sim.healthy_active_rates[:, slot]
    ax.plot(
        t, healthy, color=JAM_COLOR, lw=1.2, ls="--", gid="jammed joint, healthy",
        label=f"jammed joint, healthy [{units[slot]}]",
    )  # fmt: skip
    after = np.where(t >= sim.jam_time, sim.active_rates[:, slot], np.nan)
    twin = ax.twinx() if backup_unit != units[slot] else ax
    twin.plot(t, after, color=JAM_COLOR, lw=2.0, gid="backup rate", label=f"backup [{backup_unit}]")
    same = set(units) == {units[slot]}
    ax.set_ylabel(f"rates [{units[slot]}]" if same else "rates", fontsize=9)
    handles, labels = ax.get_legend_handles_labels()
    if twin is not ax:
        twin.set_ylabel(f"backup [{backup_unit}]", fontsize=9, color=JAM_COLOR)
        twin.tick_params(labelsize=8)
        more = twin.get_legend_handles_labels()
        handles, labels = handles + more[0], labels + more[1]
    ax.legend(handles, labels, fontsize=7, loc="upper left", ncol=3, framealpha=0.8)
