r"""The catalogue and the loaders: a description (file, dict or catalogue name) -> a model.

A description (:mod:`ftjam.description`) is validated data; this module builds the
:class:`~ftjam.kinematics.ParallelManipulator` of one, from a TOML file
(:func:`load_manipulator`), a dict (:func:`manipulator_from_dict`) or a name of the catalogue
of manipulators shipped with the package (:func:`builtin_manipulator`,
:func:`builtin_manipulators`, :func:`catalogue_table`). The paper's example with its named link
frames and its geometry is :func:`ftjam.model.example_manipulator`.
"""

from __future__ import annotations

from importlib import resources

from .description import description_from_dict, read_description
from .kinematics import ParallelManipulator

__all__ = [
    "load_manipulator",
    "manipulator_from_dict",
    "builtin_manipulators",
    "builtin_manipulator",
    "catalogue_table",
]


def manipulator_from_dict(data):
    """The :class:`~ftjam.kinematics.ParallelManipulator` of a description given as a dict.

    Parameters
    ----------
    data : dict
        The description, with the keys of a description file (as ``tomllib`` reads it).

    Returns
    -------
    ftjam.kinematics.ParallelManipulator

    Examples
    --------
    >>> from ftjam.description import tomllib
    >>> text = resources.files("ftjam.manipulators").joinpath("6-rus.toml").read_text()
    >>> manipulator_from_dict(tomllib.loads(text)).n_branches
    6
    """
    return ParallelManipulator(description_from_dict(data))


def load_manipulator(path):
    """Load a manipulator from a TOML description file (or a dict, by the same code).

    Parameters
    ----------
    path : str, pathlib.Path or dict

    Returns
    -------
    ftjam.kinematics.ParallelManipulator

    Examples
    --------
    >>> from importlib import resources
    >>> path = resources.files("ftjam.manipulators").joinpath("gough-stewart.toml")
    >>> load_manipulator(path).name
    'gough-stewart'
    """
    if isinstance(path, dict):
        return manipulator_from_dict(path)
    return ParallelManipulator(read_description(path))


# ------------------------------------------------------------------------------------------
# The catalogue
# ------------------------------------------------------------------------------------------


def _catalogue():
    return resources.files("ftjam.manipulators")


def builtin_manipulators():
    """Names of the manipulators shipped with the package.

    Examples
    --------
    >>> builtin_manipulators()
    ('6-rus', 'gough-stewart', 'paper-3rrrs')
    """
    return tuple(
        sorted(p.name[: -len(".toml")] for p in _catalogue().iterdir() if p.name.endswith(".toml"))
    )


def builtin_manipulator(name):
    """Load a manipulator of the catalogue by name (see :func:`builtin_manipulators`).

    The paper's example (``"paper-3rrrs"``) is also :func:`ftjam.model.example_manipulator`,
    which adds its named link frames and its :class:`~ftjam.model.Geometry`.

    Parameters
    ----------
    name : str
        A name of :func:`builtin_manipulators`.

    Returns
    -------
    ftjam.kinematics.ParallelManipulator

    Examples
    --------
    >>> builtin_manipulator("6-rus").active[0]
    (0,)
    >>> builtin_manipulator("delta")
    Traceback (most recent call last):
    ...
    ValueError: name must be one of ('6-rus', 'gough-stewart', 'paper-3rrrs'), got 'delta'
    """
    names = builtin_manipulators()
    if name not in names:
        raise ValueError(f"name must be one of {names}, got {name!r}")
    with resources.as_file(_catalogue().joinpath(f"{name}.toml")) as path:
        return ParallelManipulator(read_description(path))


def catalogue_table():
    """One row per catalogue entry, for listings (``python -m ftjam models``).

    Returns
    -------
    list of dict
        ``name``, ``branches`` (e.g. ``"6 x UPS"``), ``active`` (the active joints' types),
        ``backups`` (names of the candidate backup locations), ``description``, ``source``.

    Examples
    --------
    >>> [(r["name"], r["branches"]) for r in catalogue_table()]
    [('6-rus', '6 x RUS'), ('gough-stewart', '6 x UPS'), ('paper-3rrrs', '3 x RRRS')]
    """
    rows = []
    for name in builtin_manipulators():
        with resources.as_file(_catalogue().joinpath(f"{name}.toml")) as path:
            d = read_description(path)
        kinds = sorted({"".join(t for t, _ in b.groups) for b in d.branches})
        active = sorted({b.joint_types[j] for b in d.branches for j in b.active})
        backups = []
        for b in d.branches:
            backups += [s.name for s in b.backups if s.name not in backups]
        rows.append(
            {
                "name": d.name,
                "branches": f"{len(d.branches)} x {'/'.join(kinds)}",
                "active": "".join(active),
                "backups": tuple(backups),
                "description": d.description,
                "source": d.source,
            }
        )
    return rows
