"""Write the catalogue's manipulator descriptions, ``ftjam/manipulators/*.toml``.

Run from the repository root::

    python scripts/make_catalogue.py

* ``paper-3rrrs.toml``: :func:`ftjam.model.example_description` of the default
  :class:`ftjam.model.Geometry` (the reading of Figure 2), numbers written in full precision;
  ``tests/test_description.py`` checks that the file equals the description built in code.
* ``gough-stewart.toml`` and ``6-rus.toml``: the symmetric designs defined below, joint
  centres rounded to micrometres (the loader normalizes every axis). A point that lies on a
  line by construction (a backup on a leg or a rod, on the line of the force that a jam leaves)
  is computed from the rounded centres and written in full precision, so that it lies on that
  line to rounding, not to a micrometre: such a backup is exactly unrestorable (``B = 0``),
  which rounding would hide behind ratios of a micrometre.

The files are the data; this script records how they were made.
"""

from pathlib import Path

import numpy as np

from ftjam.model import example_description

OUT = Path("ftjam/manipulators")


def _fmt(x):
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, str):
        return '"' + x.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(x, (list, tuple)):
        return "[" + ", ".join(_fmt(v) for v in x) + "]"
    if isinstance(x, int):
        return str(x)
    x = float(x)
    return repr(0.0 if x == 0 else x)


def _joint(j):
    return "{ " + ", ".join(f"{k} = {_fmt(v)}" for k, v in j.items()) + " }"


def to_toml(d, header):
    """TOML text of a description dict (the schema of ftjam.description only)."""
    lines = [f"# {line}".rstrip() for line in header.strip().splitlines()] + [""]
    for key in ("name", "description", "source", "home_pose"):
        if key in d:
            lines.append(f"{key} = {_fmt(d[key])}")
    lines += ["", "[workspace]"]
    lines += [f"{k} = {_fmt(v)}" for k, v in d["workspace"].items()]
    for b in d["branches"]:
        lines += ["", "[[branches]]", "joints = ["]
        lines += [f"  {_joint(j)}," for j in b["joints"]]
        lines.append("]")
        for key in ("home_joint_values", "base_point", "platform_point"):
            if key in b:
                lines.append(f"{key} = {_fmt(b[key])}")
        for bk in b.get("backups", []):
            lines += ["[[branches.backups]]"]
            lines += [f"{k} = {_fmt(v)}" for k, v in bk.items()]
    return "\n".join(lines) + "\n"


def _r(v, nd=6):
    return [round(float(x), nd) + 0.0 for x in v]


def _full(v):
    """A point in full precision (``repr`` of each coordinate when written)."""
    return [float(x) + 0.0 for x in v]


def _unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def _polar(radius, deg, z=0.0):
    t = np.radians(deg)
    return np.array([radius * np.cos(t), radius * np.sin(t), z])


# ------------------------------------------------------------------------------------------
# Gough-Stewart (6-UPS)
# ------------------------------------------------------------------------------------------

GS_BASE_RADIUS, GS_PLATFORM_RADIUS, GS_HEIGHT = 0.5, 0.3, 0.5
GS_BASE_DEG = (-10.0, 10.0, 110.0, 130.0, 230.0, 250.0)
GS_PLATFORM_DEG = (-50.0, 50.0, 70.0, 170.0, 190.0, 290.0)


def gough_stewart():
    branches = []
    P = np.array([0.0, 0.0, GS_HEIGHT])
    for phi_b, phi_p in zip(GS_BASE_DEG, GS_PLATFORM_DEG, strict=True):
        B = np.array(_r(_polar(GS_BASE_RADIUS, phi_b)))
        S = np.array(_r(P + _polar(GS_PLATFORM_RADIUS, phi_p)))
        u = _unit(S - B)  # in full precision: the leg through the rounded joint centres
        a1 = _unit(np.cross([0.0, 0.0, 1.0], u))  # horizontal, across the leg
        a2 = _unit(np.cross(u, a1))
        length = float(np.linalg.norm(S - B))
        radial = _unit([B[0], B[1], 0.0])
        branches.append(
            {
                "joints": [
                    {"type": "U", "point": _r(B), "axes": [_r(a1), _r(a2)]},
                    {"type": "P", "axis": u.tolist(), "active": True},
                    {"type": "S", "point": _r(S)},
                ],
                "home_joint_values": [0.0, 0.0, length, 0.0, 0.0, 0.0],
                "backups": [
                    {"name": "A", "link": 0, "point": _r(B)},
                    {"name": "base_out", "link": 0, "point": _r(B + 0.1 * radial)},
                    # on the leg's line: full precision (module notes)
                    {"name": "cylinder_mid", "link": 2, "point": _full(B + 0.25 * length * u)},
                    {"name": "piston_mid", "link": 3, "point": _full(B + 0.75 * length * u)},
                ],
            }
        )
    return {
        "name": "gough-stewart",
        "description": (
            "6-UPS Gough-Stewart platform: six prismatic legs (active), universal joints on "
            "the base, spherical joints on the platform; base joints on a 0.5 m circle in "
            "pairs 20 degrees apart, platform joints on a 0.3 m circle, pairs turned by 60 "
            "degrees, home height 0.5 m"
        ),
        "source": (
            "The standard symmetric (semi-regular hexagon) arrangement of the Gough-Stewart "
            "platform (V. E. Gough and S. G. Whitehall, 1962; D. Stewart, 1965; see J.-P. "
            "Merlet, Parallel Robots, 2nd ed., Springer, 2006, ch. 2). The dimensions are this "
            "package's choice, not those of a published prototype; scripts/make_catalogue.py "
            "computes them"
        ),
        "home_pose": [0.0, 0.0, 0.0, 0.0, 0.0, GS_HEIGHT],
        "workspace": {
            "low": [-10.0, -10.0, -10.0, -0.05, -0.05, -0.05],
            "high": [10.0, 10.0, 10.0, 0.05, 0.05, 0.05],
            "description": "rotations up to 10 degrees about each axis, the platform point "
            "within 0.05 m of the home point along each axis",
        },
        "branches": branches,
    }


# ------------------------------------------------------------------------------------------
# 6-RUS (rotary-actuated hexapod)
# ------------------------------------------------------------------------------------------

RUS_BASE_RADIUS, RUS_PLATFORM_RADIUS, RUS_HEIGHT, RUS_CRANK = 0.3, 0.2, 0.35, 0.12
RUS_BASE_DEG = (-15.0, 15.0, 105.0, 135.0, 225.0, 255.0)
RUS_PLATFORM_DEG = (-40.0, 40.0, 80.0, 160.0, 200.0, 280.0)


def six_rus():
    branches = []
    P = np.array([0.0, 0.0, RUS_HEIGHT])
    for phi_b, phi_p in zip(RUS_BASE_DEG, RUS_PLATFORM_DEG, strict=True):
        B = _polar(RUS_BASE_RADIUS, phi_b)
        tangent = _polar(1.0, phi_b + 90.0)  # the motor axis, tangent to the base circle
        radial = _polar(1.0, phi_b)
        C = B + RUS_CRANK * radial  # crank tip: the U centre, crank horizontal at home
        S = P + _polar(RUS_PLATFORM_RADIUS, phi_p)
        rod = _unit(S - C)
        rod_mid = 0.5 * (np.array(_r(C)) + np.array(_r(S)))  # on the rod of the written centres
        a1 = tangent
        a2 = _unit(np.cross(rod, a1))
        branches.append(
            {
                "joints": [
                    {"type": "R", "axis": _r(tangent), "point": _r(B), "active": True},
                    {"type": "U", "point": _r(C), "axes": [_r(a1), _r(a2)]},
                    {"type": "S", "point": _r(S)},
                ],
                "backups": [
                    {"name": "A", "link": 0, "point": _r(B)},
                    {"name": "base_in", "link": 0, "point": _r(B - 0.1 * radial)},
                    {"name": "crank_mid", "link": 1, "point": _r(B + 0.5 * RUS_CRANK * radial)},
                    {"name": "rod_mid", "link": 3, "point": _full(rod_mid)},
                ],
            }
        )
    return {
        "name": "6-rus",
        "description": (
            "6-RUS hexapod: six base-mounted rotary motors (active) with 0.12 m cranks, "
            "universal joints at the crank tips and rods to spherical joints on the platform; "
            "motors on a 0.3 m circle in pairs 30 degrees apart, platform joints on a 0.2 m "
            "circle, home height 0.35 m"
        ),
        "source": (
            "A symmetric rotary-actuated hexapod of the kind surveyed in J.-P. Merlet, Parallel "
            "Robots, 2nd ed., Springer, 2006; the dimensions are this package's choice, not "
            "those of a published prototype; scripts/make_catalogue.py computes them"
        ),
        "home_pose": [0.0, 0.0, 0.0, 0.0, 0.0, RUS_HEIGHT],
        "workspace": {
            "low": [-8.0, -8.0, -8.0, -0.03, -0.03, -0.03],
            "high": [8.0, 8.0, 8.0, 0.03, 0.03, 0.03],
            "description": "rotations up to 8 degrees about each axis, the platform point "
            "within 0.03 m of the home point along each axis",
        },
        "branches": branches,
    }


PAPER_HEADER = """
The example manipulator of Section 4 of the paper (Figure 2 reconstructed), written by
scripts/make_catalogue.py from ftjam.model.example_description() (the default Geometry):
joint axes and points in the world frame at the home pose (the example pose), where every
joint value is zero; home_joint_values are the joint angles (radians) there.
"""

GS_HEADER = """
A 6-UPS Gough-Stewart platform (written by scripts/make_catalogue.py). Joint axes and points
in the world frame at the home pose, where every joint value is zero; the leg's reading at home
(home_joint_values[2]) is its length in metres. Backups: A at the universal joint's centre,
base_out 0.1 m outward on the base, cylinder_mid and piston_mid on the leg's two parts.
"""

RUS_HEADER = """
A 6-RUS hexapod (written by scripts/make_catalogue.py). Joint axes and points in the world
frame at the home pose, where every joint value is zero (the cranks horizontal). Backups: A on
the motor axis, base_in 0.1 m inward on the base, crank_mid on the crank, rod_mid on the rod.
"""

if __name__ == "__main__":
    OUT.joinpath("paper-3rrrs.toml").write_text(to_toml(example_description(), PAPER_HEADER))
    OUT.joinpath("gough-stewart.toml").write_text(to_toml(gough_stewart(), GS_HEADER))
    OUT.joinpath("6-rus.toml").write_text(to_toml(six_rus(), RUS_HEADER))
    print("wrote", ", ".join(sorted(p.name for p in OUT.glob("*.toml"))))
