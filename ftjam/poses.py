r"""Task poses: their names, the workspace box, the sampler of reachable poses and pose files.

A task pose is ``[theta_x, theta_y, theta_z, p_x, p_y, p_z]`` (``POSE_COLUMNS``; angles in
degrees, the platform point in metres, ``R = R_z(theta_z) R_y(theta_y) R_x(theta_x)`` of
:func:`ftjam.kinematics.platform_rotation`). Poses come from one of two places:

* a box of poses (a ``Workspace`` around the example pose, ``DEFAULT_WORKSPACE``, or the box of
  a model's description, :attr:`ftjam.kinematics.ParallelManipulator.workspace`), sampled with
  a seed by ``sample_poses``, which keeps the poses that every branch of the model reaches
  without a singularity (:func:`ftjam.kinematics.sample_reachable`, the one sampler of the
  package, with its give-up rule :data:`~ftjam.kinematics.DRAWS_PER_REACHABLE`);
* a CSV file of poses (``read_poses``, which can give each pose's line in the file), whose
  poses the model may not reach: ``unreachable_poses`` finds them and says why, branch by
  branch, and ``skip_unreachable`` keeps the others.

Poses come after the model (they need its reachability) and before the failure cases, which
the study builds at every pose. The study re-exports these names, and they are documented
there: :data:`ftjam.study.POSE_COLUMNS`, :class:`ftjam.study.Workspace`,
:data:`ftjam.study.DEFAULT_WORKSPACE`, :func:`ftjam.study.sample_poses` and
:func:`ftjam.study.read_poses`.
"""

from __future__ import annotations

import csv
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .checks import check_array, check_count, check_number, check_seed
from .kinematics import DRAWS_PER_REACHABLE, sample_reachable
from .model import example_manipulator

__all__ = [
    "POSE_COLUMNS",
    "Workspace",
    "DEFAULT_WORKSPACE",
    "DRAWS_PER_REACHABLE",
    "sample_reachable",
    "sample_poses",
    "read_poses",
    "UnreachablePose",
    "unreachable_poses",
    "skip_unreachable",
]

#: Column names of a pose, in order (angles in degrees, lengths in metres).
POSE_COLUMNS = ("theta_x", "theta_y", "theta_z", "p_x", "p_y", "p_z")


@dataclass(frozen=True)
class Workspace:
    """A box of task poses around the example pose, sampled uniformly.

    Parameters
    ----------
    angle : float
        Each of ``theta_x, theta_y, theta_z`` lies in ``[-angle, angle]`` degrees.
    xy : float
        ``p_x`` and ``p_y`` lie in ``[-xy, xy]`` metres.
    z : tuple of float
        ``p_z`` lies in ``[z[0], z[1]]`` metres.

    Examples
    --------
    >>> DEFAULT_WORKSPACE
    Workspace(angle=15.0, xy=0.1, z=(0.33, 0.5))
    >>> Workspace(angle=-1.0)
    Traceback (most recent call last):
    ...
    ValueError: angle must be a non-negative number of degrees, got -1.0
    """

    angle: float = 15.0
    xy: float = 0.1
    z: tuple = (0.33, 0.50)

    def __post_init__(self):
        check_number(self.angle, "angle", "number of degrees", minimum=0)
        check_number(self.xy, "xy", "length", minimum=0)
        try:
            z = tuple(check_number(v, "z", "length") for v in self.z)
        except (TypeError, ValueError):
            z = None
        if z is None or len(z) != 2 or z[0] > z[1]:
            raise ValueError(f"z must be a pair (low, high) with low <= high, got {self.z!r}")
        object.__setattr__(self, "z", z)

    @property
    def low(self):
        """Lower corner of the box, shape (6,)."""
        return np.array([-self.angle] * 3 + [-self.xy, -self.xy, self.z[0]])

    @property
    def high(self):
        """Upper corner of the box, shape (6,)."""
        return np.array([self.angle] * 3 + [self.xy, self.xy, self.z[1]])


#: The default workspace of the study, the example's box (what it samples, in words:
#: :data:`ftjam.model.EXAMPLE_WORKSPACE_TEXT`; the example pose has ``p_z = 0.416``). Nearly
#: every pose of this box is reachable.
DEFAULT_WORKSPACE = Workspace()


def sample_poses(c_t, seed=0, model=None, workspace=None):
    """``c_t`` reachable task poses drawn uniformly from a workspace box, reproducibly.

    Poses are drawn in batches from ``np.random.default_rng(seed)``; a pose is kept when every
    branch reaches it without a singularity (``model.reachable``), until ``c_t`` are kept
    (:func:`ftjam.kinematics.sample_reachable`, the one sampler of the package).

    Parameters
    ----------
    c_t : int
        Number of task poses (at least 1).
    seed : int, optional
        Seed of ``numpy.random.default_rng`` (a non-negative integer); the same seed gives the
        same poses, and a smaller ``c_t`` a prefix of them.
    model : ParallelManipulator, optional
        The example manipulator if omitted.
    workspace : Workspace or (low, high), optional
        The box the poses are drawn from, a :class:`Workspace` or two absolute corners of
        shape (6,). If omitted: :data:`DEFAULT_WORKSPACE` when ``model`` is omitted too, else the
        workspace of the model's description (``model.workspace``).

    Returns
    -------
    numpy.ndarray, shape (c_t, 6)

    Raises
    ------
    ValueError
        If ``c_t < 1``, ``seed`` is not a non-negative integer, or fewer than one pose in a
        thousand of the box is reachable.

    Examples
    --------
    >>> poses = sample_poses(5, seed=1)
    >>> poses.shape, bool(example_manipulator().reachable(poses).all())
    ((5, 6), True)
    """
    c_t = check_count(c_t, "c_t")
    seed = check_seed(seed)
    if workspace is None:
        workspace = DEFAULT_WORKSPACE if model is None else model.workspace
    model = example_manipulator() if model is None else model
    if isinstance(workspace, Workspace):
        low, high = workspace.low, workspace.high
    else:
        try:
            low, high = workspace
        except (TypeError, ValueError):
            raise ValueError(
                f"workspace must be a Workspace or a pair (low, high), got {workspace!r}"
            ) from None
        low = check_array(low, "workspace low", shape=(6,))
        high = check_array(high, "workspace high", shape=(6,))
        if np.any(low > high):
            raise ValueError("workspace: low must not exceed high in any coordinate")
    return sample_reachable(model, low, high, c_t, seed)


def read_poses(path, lines=False):
    """Read task poses from a CSV file: one pose per row, six numbers.

    Columns are ``theta_x, theta_y, theta_z`` (degrees) and ``p_x, p_y, p_z`` (metres). An
    optional first row naming exactly these columns is skipped; blank lines and lines
    starting with ``#`` are ignored. Fields may be quoted and the file may start with a UTF-8
    byte-order mark, as spreadsheets write them.

    Parameters
    ----------
    path : str or path-like
        The CSV file (UTF-8 text).
    lines : bool, optional
        Also return the line of the file each pose was read from (default False).

    Returns
    -------
    poses : numpy.ndarray, shape (M, 6)
        One pose per row, in the order of the file.
    line_numbers : numpy.ndarray of int, shape (M,)
        Only with ``lines=True``: the 1-based line of each pose in the file (a text editor's
        line numbers; the header, comments and blank lines count).

    Raises
    ------
    ValueError
        If the file does not exist or is a directory, is not UTF-8 text, holds no pose, a row
        has other than six fields, a field is not a number or not finite, a quote opened on a
        line is not closed on it, or the header names other columns. The message names the file
        (and the line).
    """
    if not isinstance(path, str | os.PathLike):
        raise ValueError(f"path must be a file path, got {type(path).__name__}")
    path = Path(path)
    if path.is_dir():
        raise ValueError(f"poses file {str(path)!r} is a directory, not a file")
    if not path.is_file():
        raise ValueError(f"poses file {str(path)!r} does not exist")
    try:
        text = path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ValueError(
            f"poses file {str(path)!r} is not UTF-8 text (byte {exc.object[exc.start]:#04x} at "
            f"offset {exc.start})"
        ) from exc
    except OSError as exc:
        raise ValueError(f"poses file {str(path)!r} cannot be read: {exc.strerror}") from exc
    held = [(lineno, line.strip()) for lineno, line in enumerate(text.splitlines(), start=1)]
    held = [(lineno, line) for lineno, line in held if line and not line.startswith("#")]
    # one reader for the whole file, fed the lines that hold data: one record per line
    reader = csv.reader((line for _, line in held), skipinitialspace=True)
    rows, numbers = [], []
    for k, record in enumerate(reader):
        lineno, stripped = held[k]
        if reader.line_num != k + 1:  # an open quote ran on into the next line
            raise ValueError(f"{path.name}, line {lineno}: a quote is not closed in {stripped!r}")
        fields = [f.strip() for f in record]
        if k == 0 and not _is_number(fields[0]):
            if tuple(fields) != POSE_COLUMNS:
                raise ValueError(
                    f"{path.name}, line {lineno}: the header must be "
                    f"{','.join(POSE_COLUMNS)}, got {stripped!r}"
                )
            continue
        if len(fields) != 6:
            raise ValueError(
                f"{path.name}, line {lineno}: a pose needs 6 fields "
                f"({','.join(POSE_COLUMNS)}), got {len(fields)}"
            )
        try:
            values = [float(f) for f in fields]
        except ValueError as exc:
            raise ValueError(f"{path.name}, line {lineno}: not a number in {stripped!r}") from exc
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f"{path.name}, line {lineno}: poses must be finite, got {stripped!r}")
        rows.append(values)
        numbers.append(lineno)
    if not rows:
        raise ValueError(f"poses file {path.name!r} holds no pose")
    if lines:
        return np.array(rows), np.array(numbers, dtype=int)
    return np.array(rows)


@dataclass(frozen=True)
class UnreachablePose:
    """A task pose that the healthy manipulator cannot be studied at, and why.

    Attributes
    ----------
    index : int
        The pose's 0-based row in the poses given.
    line : int or None
        Its 1-based line in the poses file, if known.
    pose : tuple of float
        ``[theta_x, theta_y, theta_z, p_x, p_y, p_z]`` (degrees, metres).
    branches : tuple of (int, str)
        Every failing branch (0-based) with its reason
        (:meth:`ftjam.kinematics.ParallelManipulator.branch_status`).
    """

    index: int
    line: int | None
    pose: tuple
    branches: tuple

    def where(self):
        """``"line 7"`` when the file's line is known, else ``"pose 5"`` (0-based row), str."""
        return f"line {self.line}" if self.line is not None else f"pose {self.index}"

    def reason(self):
        """The failing branches and their reasons, e.g. ``"branches 2, 3 unreachable: ..."``.

        Branches that fail for the same reason are named together, in the order of the first
        of them; str.
        """
        groups = {}
        for i, why in self.branches:
            groups.setdefault(why, []).append(i)
        return "; ".join(
            f"branch{'es' if len(idx) > 1 else ''} {', '.join(map(str, idx))} {why}"
            for why, idx in groups.items()
        )

    def to_dict(self):
        """A JSON-ready dict: ``index``, ``line``, ``pose``, ``branches`` (branch, reason)."""
        return {
            "index": self.index,
            "line": self.line,
            "pose": list(self.pose),
            "branches": [{"branch": i, "reason": why} for i, why in self.branches],
        }


def unreachable_poses(model, poses, lines=None):
    """The poses that some branch of the model cannot reach without a singularity.

    Parameters
    ----------
    model : ParallelManipulator
    poses : array_like, shape (M, 6)
    lines : array_like of int, shape (M,), optional
        The poses' lines in their file (:func:`read_poses` with ``lines=True``).

    Returns
    -------
    tuple of UnreachablePose
        In the order of ``poses``; empty when every pose is reachable.

    Raises
    ------
    ValueError
        If ``poses`` is not of shape (M, 6) and finite, or ``lines`` not of shape (M,).

    Examples
    --------
    >>> m = example_manipulator()
    >>> (bad,) = unreachable_poses(m, [[0, 0, 0, 0, 0, 0.416], [0, 0, 0, 0, 0, 2.0]], [2, 3])
    >>> bad.where(), bad.index, [i for i, _ in bad.branches]
    ('line 3', 1, [0, 1, 2])
    """
    poses = check_array(poses, "poses", shape=(None, 6))
    if lines is not None:
        lines = np.asarray(lines)
        if lines.shape != (poses.shape[0],):
            raise ValueError(f"lines must have shape ({poses.shape[0]},), got {lines.shape}")
    ok = model.reachable(poses, per_branch=True)
    bad = np.flatnonzero(~ok.all(axis=-1))
    if bad.size == 0:
        return ()
    status = model.branch_status(poses[bad])
    return tuple(
        UnreachablePose(
            index=int(m),
            line=None if lines is None else int(lines[m]),
            pose=tuple(float(x) for x in np.round(poses[m], 6)),
            branches=tuple((int(i), str(status[k, i])) for i in np.flatnonzero(~ok[m])),
        )
        for k, m in enumerate(bad)
    )


def skip_unreachable(model, poses, lines=None):
    """The reachable poses of a set, and the ones left out (:func:`unreachable_poses`).

    Parameters
    ----------
    model : ParallelManipulator
    poses : array_like, shape (M, 6)
    lines : array_like of int, shape (M,), optional
        The poses' lines in their file.

    Returns
    -------
    kept : numpy.ndarray, shape (M - len(skipped), 6)
        The reachable poses, in their order.
    skipped : tuple of UnreachablePose

    Raises
    ------
    ValueError
        As :func:`unreachable_poses`, and if no pose is reachable.

    Examples
    --------
    >>> kept, skipped = skip_unreachable(example_manipulator(), [[0, 0, 0, 0, 0, 0.416],
    ...                                                          [0, 0, 0, 0, 0, 2.0]])
    >>> kept.shape, [s.index for s in skipped]
    ((1, 6), [1])
    """
    poses = check_array(poses, "poses", shape=(None, 6))
    skipped = unreachable_poses(model, poses, lines)
    if len(skipped) == poses.shape[0]:
        raise ValueError(
            f"no pose of the {poses.shape[0]} given is reachable by {model.name} (the first: "
            f"{skipped[0].where()}, {skipped[0].reason()})"
        )
    keep = np.ones(poses.shape[0], dtype=bool)
    keep[[s.index for s in skipped]] = False
    return poses[keep], skipped


def _is_number(text):
    try:
        float(text)
    except ValueError:
        return False
    return True
