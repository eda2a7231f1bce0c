"""``python -m ftjam describe MODEL_OR_FILE``: one manipulator, with the indices the commands take.

What a user needs before ``--branches``, ``--jam BRANCH JOINT``, ``--search-location LINK``
and ``--locations NAME``: the branches; their one-DOF joints (a U joint is two, an S three),
numbered 0-5 in each branch with their type, axis, point, reading at home and whether they are
active; the links 0-6 of each branch (0 the base, ``k`` the link between the one-DOF joints
``k - 1`` and ``k``, 6 the platform) with their names, where they lie and whether
``--search-location`` has a region on them; the backup locations with their link and type;
the home pose, the workspace box that ``study`` samples and the length scale of the unit-free
tests.
"""

from __future__ import annotations

import sys

import numpy as np

from ..plotting.study import PAPER_MODEL, branch_label  # the rule of the figures' titles
from ._args import (
    add_json,
    backup_locations,
    check_branch,
    distinct,
    joint_part,
    link_between,
    link_label,
    manipulator,
    print_json,
    region_links,
)
from ._command import Command

__all__ = ["COMMAND", "register", "add_arguments", "description_of", "run_command", "main"]

_POSE_UNITS = ("deg",) * 3 + ("m",) * 3
_POSE_NAMES = ("theta_x", "theta_y", "theta_z", "p_x", "p_y", "p_z")


def add_arguments(p):
    """Add the arguments of ``describe`` to a parser.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The ``describe`` sub-parser, or a parser of its own (:func:`main`).
    """
    p.add_argument(
        "model",
        type=manipulator,
        metavar="MODEL_OR_FILE",
        help="a manipulator of the catalogue (the models command lists them) or a description "
        "file (TOML)",
    )
    p.add_argument(
        "--branches",
        nargs="+",
        type=int,
        default=None,
        metavar="I",
        help="0-based branches to show (default: every branch)",
    )
    add_json(p, "print the description as JSON")


def _r(x, digits=6):
    """Round for printing, without a negative zero (a float, or a list of floats)."""
    a = np.round(np.asarray(x, dtype=float), digits) + 0.0
    return a.tolist()


def description_of(model, branches=None):
    """What ``describe`` shows of a model, as a JSON-ready dict.

    Parameters
    ----------
    model : ftjam.kinematics.ParallelManipulator
    branches : sequence of int, optional
        The 0-based branches to include (every branch if None).

    Returns
    -------
    dict
        ``name``, ``description``, ``source``, ``home_pose`` (six numbers: degrees, metres),
        ``workspace`` (``low`` and ``high``, absolute, and ``description``),
        ``length_scale`` (metres), ``n_branches``, ``branches`` (per branch: ``branch``,
        ``joints``, ``links``, ``backups``) and ``backup_locations`` (``name``, ``link``,
        ``link_label``, ``type``, ``branches``). Every index is 0-based, as the command
        line takes it.
    """
    d = model.description
    branches = range(model.n_branches) if branches is None else branches
    low, high = model.workspace
    doc = {
        "name": model.name,
        "description": d.description,
        "source": d.source,
        "home_pose": _r(model.home_pose),
        "workspace": {
            "low": _r(low),
            "high": _r(high),
            "description": d.workspace_description,
        },
        "length_scale": _r(model.length_scale),
        "n_branches": model.n_branches,
        "branches": [],
        "backup_locations": [],
    }
    for b in branches:
        br = d.branches[b]
        joints = []
        for j in range(model.n_joints):
            prismatic = br.joint_types[j] == "P"
            joints.append(
                {
                    "joint": j,
                    "type": br.joint_types[j],
                    "part": joint_part(model, b, j),
                    "active": j in br.active,
                    "axis": _r(br.axes[j]),
                    "point": None if prismatic else _r(br.points[j]),
                    "home_value": _r(br.home_joint_values[j]),
                    "unit": "m" if prismatic else "rad",
                }
            )
        searchable = set(region_links(model, [b]))
        links = [
            {
                "link": k,
                "label": link_label(model, k),
                "between": link_between(model, b, k),
                "search_region": k in searchable,
            }
            for k in range(model.n_joints + 1)
        ]
        backups = [
            {"name": s.name, "link": s.link, "type": s.type, "point": _r(s.point)}
            for s in br.backups
        ]
        doc["branches"].append(
            {
                "branch": b,
                "kind": "".join(t for t, _ in br.groups),
                "joints": joints,
                "links": links,
                "backups": backups,
            }
        )
    for loc in backup_locations(model).values():
        k = model.link_index(loc.link)
        on = [i for i, br in enumerate(d.branches) if loc.name in {s.name for s in br.backups}]
        doc["backup_locations"].append(
            {
                "name": loc.name,
                "link": k,
                "link_label": link_label(model, k),
                "type": loc.type,
                "branches": on if on else list(range(model.n_branches)),
            }
        )
    return doc


def _vector(v, digits=4):
    return "-" if v is None else "[" + ", ".join(f"{x:+.{digits}f}" for x in _r(v, digits)) + "]"


def _branch_list(indices, n):
    return "every branch" if list(indices) == list(range(n)) else ", ".join(map(str, indices))


def _print(doc):
    """The text of ``describe``."""
    print(f"{doc['name']}: {doc['description']}" if doc["description"] else doc["name"])
    if doc["source"]:
        print(f"source: {doc['source']}")
    print(
        "Indices count from 0, as the command line takes them: --branches I, --jam BRANCH "
        "JOINT (JOINT counts one-DOF joints: a U joint is two, an S three), --search-location "
        "LINK (0 the base, k the link between joints k - 1 and k, 6 the platform)."
    )
    pose = doc["home_pose"]
    print(
        "home pose: theta_x, theta_y, theta_z = "
        + ", ".join(f"{x:g}" for x in pose[:3])
        + " deg; p_x, p_y, p_z = "
        + ", ".join(f"{x:g}" for x in pose[3:])
        + " m"
    )
    ws = doc["workspace"]
    box = ", ".join(
        f"{n} {lo:g} to {hi:g} {u}"
        for n, lo, hi, u in zip(_POSE_NAMES, ws["low"], ws["high"], _POSE_UNITS, strict=True)
    )
    print(f"workspace (the box study samples): {box}")
    if ws["description"]:
        print(f"  {ws['description']}")
    print(f"length scale L = {doc['length_scale']:g} m (the platform's radius)")
    for br in doc["branches"]:
        b = br["branch"]
        paper = "; the paper's joint j is joint j - 1 here" if doc["name"] == PAPER_MODEL else ""
        print(f"\n{branch_label(b, doc['name'])} ({br['kind']}{paper}): one-DOF joints")
        print(f"  {'joint':>5}  type  part       active  {'axis at home':<30}  "
              f"{'point at home [m]':<30}  reading at home")  # fmt: skip
        for j in br["joints"]:
            active = "active" if j["active"] else "-"
            print(
                f"  {j['joint']:>5}  {j['type']:<4}  {j['part']:<9}  {active:<6}  "
                f"{_vector(j['axis']):<30}  {_vector(j['point']):<30}  "
                f"{j['home_value']:g} {j['unit']}"
            )
        print(f"  links of branch {b} (a link that --search-location searches: yes)")
        for k in br["links"]:
            search = "yes" if k["search_region"] else "no"
            print(f"  {k['label']:>14}  {search:<3}  {k['between']}")
        if br["backups"]:
            print(
                f"  backups of branch {b}: "
                + ", ".join(f"{s['name']} (link {s['link']}, {s['type']})" for s in br["backups"])
            )
        else:
            print(f"  backups of branch {b}: none")
    print("\nbackup locations (--locations NAME; --location NAME of simulate):")
    if not doc["backup_locations"]:
        print("  none: the description lists no backups")
    for loc in doc["backup_locations"]:
        kind = "revolute" if loc["type"] == "R" else "prismatic"
        print(
            f"  {loc['name']:<16} link {loc['link_label']:<14} {loc['type']} ({kind}), on "
            f"{_branch_list(loc['branches'], doc['n_branches'])}"
        )


def run_command(args, parser):
    """The ``describe`` command: print the model's branches, joints, links and backups.

    Parameters
    ----------
    args : argparse.Namespace
        The arguments of :func:`add_arguments`.
    parser : argparse.ArgumentParser
        Reports a bad ``--branches`` (exit 2).

    Returns
    -------
    int
        0.
    """
    model = args.model
    distinct(parser, args.branches, "--branches")
    for b in args.branches or ():
        check_branch(parser, model, b, "--branches")
    doc = description_of(model, args.branches)
    if args.json:
        return print_json(doc)
    _print(doc)
    return 0


#: The ``describe`` command: its sub-parser (:func:`register`) or a parser of its own
#: (:func:`main`).
COMMAND = Command(
    "describe",
    run_command,
    help="one manipulator: its branches, joints, links and backups, with the indices the "
    "commands take",
    add_arguments=add_arguments,
    description=(
        "Describe a manipulator of the catalogue or a description file: its branches, their "
        "one-DOF joints (a U joint is two, an S three) and links with the 0-based indices of "
        "--branches, --jam BRANCH JOINT and --search-location LINK, its backup locations with "
        "their link and type, the home pose and the workspace that study samples."
    ),
)
register, main = COMMAND.register, COMMAND.main

if __name__ == "__main__":
    sys.exit(main())
