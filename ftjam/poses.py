r"""Task poses: their names, the workspace box, the sampler of reachable poses and pose files.

A task pose is ``[theta_x, theta_y, theta_z, p_x, p_y, p_z]`` (``POSE_COLUMNS``; angles in
degrees, the platform point in metres, ``R = R_z(theta_z) R_y(theta_y) R_x(theta_x)`` of
:func:`ftjam.kinematics.platform_rotation`). Poses come from one of two places:

* a box of poses (a ``Workspace`` around the example pose, ``DEFAULT_WORKSPACE``, or the box of
  a model's description, :attr:`ftjam.kinematics.ParallelManipulator.workspace`), sampled with
  a seed by ``sample_poses``, which keeps the poses that every branch of the model reaches
  without a singularity (:func:`ftjam.kinematics.sample_reachable`, the one sampler of the
  package, with its give-up rule :data:`~ftjam.kinematics.DRAWS_PER_REACHABLE`);
* a CSV file of poses (``read_poses``).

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


#: The default workspace of the study: rotations up to 15 degrees about each axis, the
#: platform point within 0.1 m of the central axis and 0.33 m to 0.50 m above the base (the
#: example pose has ``p_z = 0.416``). Nearly every pose of this box is reachable.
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


def read_poses(path):
    """Read task poses from a CSV file: one pose per row, six numbers.

    Columns are ``theta_x, theta_y, theta_z`` (degrees) and ``p_x, p_y, p_z`` (metres). An
    optional first row naming exactly these columns is skipped; blank lines and lines
    starting with ``#`` are ignored. Fields may be quoted and the file may start with a UTF-8
    byte-order mark, as spreadsheets write them.

    Parameters
    ----------
    path : str or path-like
        The CSV file (UTF-8 text).

    Returns
    -------
    numpy.ndarray, shape (M, 6)
        One pose per row, in the order of the file.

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
    lines = [(lineno, line.strip()) for lineno, line in enumerate(text.splitlines(), start=1)]
    lines = [(lineno, line) for lineno, line in lines if line and not line.startswith("#")]
    # one reader for the whole file, fed the lines that hold data: one record per line
    reader = csv.reader((line for _, line in lines), skipinitialspace=True)
    rows = []
    for k, record in enumerate(reader):
        lineno, stripped = lines[k]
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
    if not rows:
        raise ValueError(f"poses file {path.name!r} holds no pose")
    return np.array(rows)


def _is_number(text):
    try:
        float(text)
    except ValueError:
        return False
    return True
