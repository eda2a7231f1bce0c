"""The backup of a simulated jam: its location checked, where a jam can be restored, ``s_opt``."""

from __future__ import annotations

from ..backups import BackupLocation
from ._path import circle_path  # noqa: F401 (the example of restoring_locations draws its path)

__all__ = ["restoring_locations"]


def _resolve_location(model, location, branch):
    if isinstance(location, str):
        names = {loc.name: loc for loc in model.backup_locations}
        if location not in names:
            raise ValueError(
                f"location {location!r} is not a backup location of {model.name}; choose from "
                f"{list(names)}"
            )
        location = names[location]
    if not isinstance(location, BackupLocation):
        raise ValueError(
            f"location must be a BackupLocation or a location name, got {type(location).__name__}"
        )
    if location.type not in ("R", "P"):  # the simulation models a revolute joint or a slider
        raise ValueError(
            f"location {location.name!r}: its backup type {location.type!r} cannot be simulated; "
            "a backup is 'R' (revolute) or 'P' (prismatic)"
        )
    try:
        location.local_point(branch)
    except ValueError as exc:
        raise ValueError(f"location: {exc}") from None
    return location


def restoring_locations(model, poses, branch):
    """The backup locations of ``branch`` where some jam along the path can be restored.

    A location helps when some failure case of the branch at the poses has a nonzero row ``B``
    (eqs. 9-10; the zero-row rule of :func:`ftjam.checks.zero_rows`): at the others no axis can
    help (a revolute backup whose point lies on the line of the constraint force of every case,
    a slider where the force is zero).

    Parameters
    ----------
    model : ParallelManipulator
    poses : array_like, shape (T, 6)
    branch : int
        0-based branch.

    Returns
    -------
    list of str
        The locations' names, in the model's order.

    Examples
    --------
    >>> import ftjam
    >>> gs = ftjam.builtin_manipulator("gough-stewart")
    >>> restoring_locations(gs, circle_path(gs, n=5)[0], 0)
    ['base_out']
    """
    from ..study import study_location

    names = []
    for loc in model.backup_locations:
        try:
            loc.local_point(branch)
        except ValueError:
            continue
        if study_location(model, poses, branch, loc).restorable.any():
            names.append(loc.name)
    return names


def _default_axis(model, poses, branch, location):
    """``s_opt`` of :func:`~ftjam.combination.combine` over the path's poses (the study's)."""
    from ..study import study_location

    res = study_location(model, poses, branch, location)
    if res.combined is None:
        others = [n for n in restoring_locations(model, poses, branch) if n != location.name]
        where = (
            f"the locations of branch {branch} that can: {others}"
            if others
            else f"no location of branch {branch} can"
        )
        why = (
            "the constraint force of every case is zero"
            if location.type == "P"
            else "the line of the constraint force of every case passes through its point"
        )
        raise ValueError(
            f"location {location.name!r}: no axis can help there: every failure case of branch "
            f"{branch} along the path has a zero row B ({why}), so a backup there restores no "
            f"jam whatever its axis; {where}"
        )
    return res.combined.s_opt
