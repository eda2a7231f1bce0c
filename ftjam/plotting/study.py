r"""Pictures of the design study: ratio maps, method comparison, scaling and location ranking.

* :func:`plot_workspace_ratio_map`: the ratio of eq. (19) at ``s_opt`` over the task poses of
  a study, projected on two pose coordinates (worst active joint per pose by default);
* :func:`plot_method_comparison`: a quality measure of each method of :mod:`ftjam.methods`
  (mean log ratio per case, ``log w / K``, or the worst-case ratio) against ``c_t``;
* :func:`plot_scaling`: wall time of each method against ``c_t``, log-log;
* :func:`plot_location_ranking`: the candidate backup locations of one branch drawn on the
  manipulator, coloured by ``log w_opt / K`` (eq. 20) and numbered by rank, with the best
  location's ``s_opt``.

The comparison and scaling plots take the rows of :func:`ftjam.bench.run_comparison` (or of
the JSON file it writes): dicts with ``c_t``, ``K``, ``method``, ``status``, ``log_w``,
``min_f``, ``seconds`` and, for the global maximum, ``upper_bound``.

Titles and labels number branches and joints from 0, as the command line does
(:func:`branch_label`: ``branch 0``, and for the paper's example also the paper's number,
``branch 0 (the paper's branch 1)``), so that a figure and the output of ``python -m ftjam
study`` name a branch alike.

Every ``plot_*`` takes ``ax=None``: it creates its figure and axes when none is given and
returns the Axes it drew on; matplotlib is imported inside the functions and no helper calls
``plt.show()``. Drawn groups carry a ``gid`` so that a figure can be inspected.
"""

from __future__ import annotations

import numpy as np

from ..checks import check_index
from ..model import EXAMPLE_POSE
from ..study import POSE_COLUMNS, LocationResult, StudyResult
from ._axes import axes2d

__all__ = [
    "binned_ratio_map",
    "plot_binned_ratio_map",
    "METHOD_STYLES",
    "plot_workspace_ratio_map",
    "plot_method_comparison",
    "plot_scaling",
    "scaling_alt_text",
    "plot_location_ranking",
    "PAPER_MODEL",
    "branch_label",
    "joint_label",
]

#: The name of the paper's example in the catalogue: its branches are also given the paper's
#: 1-based numbers.
PAPER_MODEL = "paper-3rrrs"


def branch_label(branch, model_name=""):
    """A branch as titles and the command line name it: 0-based, with the paper's number.

    Parameters
    ----------
    branch : int
        The 0-based branch index (the command line's ``--branches``, ``--jam BRANCH ...``).
    model_name : str, optional
        The manipulator's name; for the paper's example (:data:`PAPER_MODEL`) the paper's
        1-based number follows in parentheses.

    Returns
    -------
    str

    Examples
    --------
    >>> branch_label(0, "paper-3rrrs"), branch_label(2, "gough-stewart")
    ("branch 0 (the paper's branch 1)", 'branch 2')
    """
    branch = int(branch)
    paper = f" (the paper's branch {branch + 1})" if model_name == PAPER_MODEL else ""
    return f"branch {branch}{paper}"


def joint_label(joint, model_name=""):
    """A joint as titles and the command line name it: 0-based, with the paper's number.

    Parameters
    ----------
    joint : int
        The 0-based joint index of the branch (the command line's ``--jam BRANCH JOINT``).
    model_name : str, optional
        The manipulator's name; for the paper's example (:data:`PAPER_MODEL`) the paper's
        1-based number follows in parentheses.

    Returns
    -------
    str

    Examples
    --------
    >>> joint_label(2, "paper-3rrrs"), joint_label(2, "gough-stewart")
    ("joint 2 (the paper's joint 3)", 'joint 2')
    """
    joint = int(joint)
    paper = f" (the paper's joint {joint + 1})" if model_name == PAPER_MODEL else ""
    return f"joint {joint}{paper}"


#: What :func:`plot_location_ranking`'s title says the ranking is (the study's rule).
RANKING_TITLE = "backup locations ranked by the cases restored within the band, then the score"

#: Colour and marker of each method in the comparison plots.
METHOD_STYLES = {
    "paper": ("tab:blue", "o"),
    "robust": ("tab:cyan", "P"),
    "weighted": ("tab:orange", "s"),
    "best_single": ("tab:green", "^"),
    "global_max": ("tab:red", "D"),
    "max_min": ("tab:purple", "v"),
    "lagrange": ("tab:brown", "P"),
}

#: The unit of each pose coordinate on the axes of the workspace maps.
_UNITS = {c: ("deg" if c.startswith("theta") else "m") for c in POSE_COLUMNS}

_METRICS = {
    "log_w_per_case": ("mean log ratio per case, log w / K", lambda r: r["log_w"] / r["K"]),
    "min_f": ("worst-case ratio, min f", lambda r: r["min_f"]),
}


def plot_workspace_ratio_map(
    result, poses, ax=None, x="p_x", y="p_y", joint=None, cmap="viridis", model_name=""
):
    """The ratio at ``s_opt`` (eq. 19) over the study's task poses, as a coloured scatter.

    Parameters
    ----------
    result : LocationResult
        One branch and location of a study.
    poses : array_like, shape (c_t, 6)
        The study's poses.
    ax : Axes, optional
    x, y : str, optional
        Pose coordinates for the axes, names of :data:`ftjam.study.POSE_COLUMNS`.
    joint : int, optional
        Colour by the ratio of this active joint's jam (0-based joint index, as the colour
        bar's label gives it); by default the worst active joint at each pose.
    cmap : str, optional
    model_name : str, optional
        The manipulator's name (:attr:`~ftjam.study.StudyResult.model_name`): the title and the
        colour bar add the paper's numbers of the branch and the joint for the paper's example
        (:func:`branch_label`, :func:`joint_label`).

    Returns
    -------
    Axes
        With a colour bar; the points have ``gid="ratio_map"``.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from ftjam.study import run_study, sample_poses
    >>> from ftjam.model import LOCATION_A
    >>> poses = sample_poses(20, seed=0)
    >>> res = run_study(poses, branches=[0], locations=[LOCATION_A])
    >>> ax = plot_workspace_ratio_map(res.results[0, "A"], poses)
    >>> [c.get_gid() for c in ax.collections]
    ['ratio_map']
    """
    colour, label = _pose_values(result, poses, joint, coordinates=(x, y), model_name=model_name)
    if joint is None:
        label += " (over the active joints)"
    poses = np.asarray(poses, dtype=float)
    ax = axes2d(ax, figsize=(9.5, 6.0))
    sc = ax.scatter(
        poses[:, POSE_COLUMNS.index(x)],
        poses[:, POSE_COLUMNS.index(y)],
        c=colour,
        cmap=cmap,
        s=12,
    )
    sc.set_gid("ratio_map")
    ax.figure.colorbar(sc, ax=ax, label=label)
    ax.set_xlabel(f"{x} [{_UNITS[x]}]")
    ax.set_ylabel(f"{y} [{_UNITS[y]}]")
    ax.set_title(f"{branch_label(result.branch, model_name)}, location {result.location.name}")
    return ax


def binned_ratio_map(result, poses, x="p_x", y="p_y", joint=None, bins=10, statistic="mean"):
    r"""The ratio at ``s_opt`` (eq. 19) over a grid of two pose coordinates, the others pooled.

    The poses are sorted into ``bins x bins`` equal cells of the ranges of ``x`` and ``y``; each
    cell holds the mean (or the minimum) of the ratios of the poses in it, whatever their other
    four coordinates (they are marginalized by pooling), and NaN where no pose fell.

    Parameters
    ----------
    result : LocationResult
    poses : array_like, shape (c_t, 6)
    x, y : str, optional
        Names of :data:`ftjam.study.POSE_COLUMNS`, different from each other.
    joint : int, optional
        The ratio of this active joint's jam (0-based); by default the worst active joint.
    bins : int, optional
        Cells along each axis (at least 2).
    statistic : {"mean", "min"}, optional

    Returns
    -------
    values : numpy.ndarray, shape (bins, bins)
        ``values[iy, ix]``; NaN for an empty cell.
    counts : numpy.ndarray of int, shape (bins, bins)
    x_edges, y_edges : numpy.ndarray, shape (bins + 1,)

    Raises
    ------
    ValueError
        For a wrong ``result``, shape of ``poses``, coordinate name, ``joint``, ``bins`` or
        ``statistic``.
    """
    ratios, _ = _pose_values(result, poses, joint)
    poses = np.asarray(poses, dtype=float)
    _check_coordinates(x, y)
    if x == y:
        raise ValueError(f"x and y must be different coordinates, got {x!r} twice")
    if not isinstance(bins, (int, np.integer)) or isinstance(bins, bool) or bins < 2:
        raise ValueError(f"bins must be an integer >= 2, got {bins!r}")
    if statistic not in ("mean", "min"):
        raise ValueError(f'statistic must be "mean" or "min", got {statistic!r}')
    px, py = poses[:, POSE_COLUMNS.index(x)], poses[:, POSE_COLUMNS.index(y)]
    x_edges = np.linspace(px.min(), px.max(), bins + 1)
    y_edges = np.linspace(py.min(), py.max(), bins + 1)
    ix = np.clip(np.searchsorted(x_edges, px, side="right") - 1, 0, bins - 1)
    iy = np.clip(np.searchsorted(y_edges, py, side="right") - 1, 0, bins - 1)
    counts = np.zeros((bins, bins), dtype=int)
    np.add.at(counts, (iy, ix), 1)
    values = np.full((bins, bins), np.nan)
    if statistic == "mean":
        sums = np.zeros((bins, bins))
        np.add.at(sums, (iy, ix), ratios)
        filled = counts > 0
        values[filled] = sums[filled] / counts[filled]
    else:
        lows = np.full((bins, bins), np.inf)
        np.minimum.at(lows, (iy, ix), ratios)
        values[counts > 0] = lows[counts > 0]
    return values, counts, x_edges, y_edges


def _check_coordinates(x, y):
    """Check that ``x`` and ``y`` name pose coordinates (:data:`ftjam.study.POSE_COLUMNS`)."""
    for name, value in (("x", x), ("y", y)):
        if value not in POSE_COLUMNS:
            raise ValueError(f"{name} must be one of {POSE_COLUMNS}, got {value!r}")


def _pose_values(result, poses, joint, coordinates=None, model_name=""):
    """The per-pose ratio drawn by the workspace maps, and its label.

    ``coordinates``, a pair ``(x, y)``, is checked after ``result`` and ``poses`` and before
    ``joint``.
    """
    if not isinstance(result, LocationResult):
        raise ValueError(f"result must be a LocationResult, got {type(result).__name__}")
    poses = np.asarray(poses, dtype=float)
    ratios = result.pose_ratios
    if poses.shape != (ratios.shape[0], 6):
        raise ValueError(f"poses must have shape ({ratios.shape[0]}, 6), got {poses.shape}")
    if coordinates is not None:
        _check_coordinates(*coordinates)
    active = sorted(np.unique(result.cases.joint).tolist())
    if joint is None:
        return ratios.min(axis=1), "worst-case ratio at s_opt"
    if joint not in active:
        raise ValueError(f"joint must be an active joint of the branch {active}, got {joint}")
    label = f"ratio at s_opt, {joint_label(joint, model_name)} jammed"
    return ratios[:, active.index(joint)], label


def plot_binned_ratio_map(
    result,
    poses,
    ax=None,
    x="p_x",
    y="p_y",
    joint=None,
    bins=10,
    statistic="mean",
    vmin=0.0,
    vmax=None,
    cmap="viridis",
    colorbar=True,
    model_name="",
):
    """Draw :func:`binned_ratio_map` as coloured cells, with a colour bar on a given scale.

    Parameters
    ----------
    result, poses, x, y, joint, bins, statistic
        As for :func:`binned_ratio_map`.
    ax : Axes, optional
    vmin, vmax : float, optional
        The colour scale; give the same values to several maps to compare them (``vmax``
        defaults to the largest cell).
    cmap : str, optional
    colorbar : bool, optional
    model_name : str, optional
        As for :func:`plot_workspace_ratio_map`.

    Returns
    -------
    Axes
        The cells are a ``QuadMesh`` with ``gid="binned_map"`` whose array holds the cell
        values (empty cells masked).

    Raises
    ------
    ValueError
        As :func:`binned_ratio_map`, or for a 3-D ``ax`` or ``vmax <= vmin``.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from ftjam.study import run_study, sample_poses
    >>> from ftjam.model import LOCATION_A
    >>> poses = sample_poses(30, seed=0)
    >>> res = run_study(poses, branches=[0], locations=[LOCATION_A])
    >>> ax = plot_binned_ratio_map(res.results[0, "A"], poses, bins=3)
    >>> [c.get_gid() for c in ax.collections]
    ['binned_map']
    """
    values, counts, xe, ye = binned_ratio_map(result, poses, x, y, joint, bins, statistic)
    _, label = _pose_values(result, poses, joint, model_name=model_name)
    top = float(np.nanmax(values)) if vmax is None else float(vmax)
    if not top > vmin:
        raise ValueError(f"vmax must exceed vmin, got vmin={vmin!r}, vmax={top!r}")
    ax = axes2d(ax, figsize=(9.5, 6.0))
    mesh = ax.pcolormesh(
        xe, ye, np.ma.masked_invalid(values), cmap=cmap, vmin=vmin, vmax=top, edgecolors="face"
    )
    mesh.set_gid("binned_map")
    if colorbar:
        cb = ax.figure.colorbar(mesh, ax=ax)
        cb.set_label(f"{statistic} {label}", fontsize=11)
    ax.set_xlabel(f"{x} [{_UNITS[x]}]", fontsize=11)
    ax.set_ylabel(f"{y} [{_UNITS[y]}]", fontsize=11)
    ax.set_title(
        f"{branch_label(result.branch, model_name)}, location {result.location.name}: "
        f"{bins} x {bins} cells, other coordinates pooled",
        fontsize=11,
    )
    return ax


def _ok_rows(rows):
    rows = [dict(r) for r in rows]
    for r in rows:
        missing = {"c_t", "method"} - set(r)
        if missing:
            raise ValueError(f"each row needs c_t and method, missing {sorted(missing)}")
    return [r for r in rows if r.get("status", "ok") == "ok"]


def _methods_in(rows):
    return [m for m in METHOD_STYLES if any(r["method"] == m for r in rows)] + sorted(
        {r["method"] for r in rows} - set(METHOD_STYLES)
    )


def _method_line(ax, method, pts):
    """Draw one method's points ``(c_t, value)`` in its style (``gid`` = its name); its colour."""
    colour, marker = METHOD_STYLES.get(method, ("k", "."))
    (ln,) = ax.plot(*zip(*pts, strict=True), color=colour, marker=marker, label=method)
    ln.set_gid(method)
    return colour


def _against_poses(ax, ylabel):
    """Finish a plot of the methods against ``c_t``: log scale in ``c_t``, labels, legend."""
    ax.set_xscale("log")
    ax.set_xlabel("task poses c_t")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=10)
    return ax


def plot_method_comparison(rows, metric="log_w_per_case", ax=None):
    """A quality measure of each method against ``c_t`` (log scale in ``c_t``).

    Parameters
    ----------
    rows : sequence of dict
        Rows of :func:`ftjam.bench.run_comparison`.
    metric : {"log_w_per_case", "min_f"}, optional
        ``log w / K`` (the mean log ratio per case: eq. 20 per case) or the worst-case ratio.
        With ``log_w_per_case`` the certified upper bound of the global maximum is drawn too.
    ax : Axes, optional

    Returns
    -------
    Axes
        One line per method (``gid`` = the method's name).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> pairs = (("paper", 1.0), ("global_max", 2.0))
    >>> rows = [{"c_t": c, "K": 2 * c, "method": m, "log_w": v * c, "min_f": 0.1,
    ...          "seconds": 0.01} for c in (1, 10) for m, v in pairs]
    >>> ax = plot_method_comparison(rows)
    >>> sorted(ln.get_gid() for ln in ax.lines)
    ['global_max', 'paper']
    """
    if metric not in _METRICS:
        raise ValueError(f"metric must be one of {list(_METRICS)}, got {metric!r}")
    label, value = _METRICS[metric]
    rows = _ok_rows(rows)
    ax = axes2d(ax, figsize=(9.5, 6.0))
    for m in _methods_in(rows):
        pts = sorted(
            (r["c_t"], value(r))
            for r in rows
            if r["method"] == m and (metric == "min_f" or r.get("log_w") is not None)
        )
        if not pts:
            continue
        colour = _method_line(ax, m, pts)
        if m == "global_max" and metric == "log_w_per_case":
            ub = sorted(
                (r["c_t"], r["upper_bound"] / r["K"])
                for r in rows
                if r["method"] == m and r.get("upper_bound") is not None
            )
            if ub:
                ax.scatter(*zip(*ub, strict=True), marker="_", s=200, color=colour).set_gid(
                    "upper_bound"
                )
    return _against_poses(ax, label)


def plot_scaling(rows, ax=None):
    """Wall time of each method against ``c_t``, log-log.

    Parameters
    ----------
    rows : sequence of dict
        Rows of :func:`ftjam.bench.run_comparison` (methods that did not finish are left out).
    ax : Axes, optional

    Returns
    -------
    Axes
        One line per method (``gid`` = the method's name).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> rows = [{"c_t": c, "K": 2 * c, "method": "paper", "log_w": 1.0, "min_f": 0.1,
    ...          "seconds": 1e-4 * c} for c in (1, 10, 100)]
    >>> ax = plot_scaling(rows)
    >>> ax.get_xscale(), ax.get_yscale(), [ln.get_gid() for ln in ax.lines]
    ('log', 'log', ['paper'])
    """
    rows = _ok_rows(rows)
    ax = axes2d(ax, figsize=(9.5, 6.0))
    for m in _methods_in(rows):
        pts = sorted((r["c_t"], max(r["seconds"], 1e-6)) for r in rows if r["method"] == m)
        _method_line(ax, m, pts)
    ax.set_yscale("log")
    return _against_poses(ax, "wall time [s]")


def _c_t_list(values):
    values = [f"{v:,}" for v in values]
    return values[0] if len(values) == 1 else ", ".join(values[:-1]) + " and " + values[-1]


def scaling_alt_text(rows):
    """The alt text of :func:`plot_scaling` for the same rows, written from their times.

    For each method drawn it says whether its time rises at every step of ``c_t`` or where it
    falls, with the factor from its first ``c_t`` to its last; a method with one finished row
    is a single point, and the ``c_t`` where it timed out or was not attempted are named. So a
    changed run changes the text.

    Parameters
    ----------
    rows : sequence of dict
        As for :func:`plot_scaling`: ``c_t``, ``method``, ``seconds`` and ``status``.

    Returns
    -------
    str

    Examples
    --------
    >>> rows = [{"c_t": c, "method": "paper", "seconds": t} for c, t in ((1, 1e-3), (10, 2e-3))]
    >>> rows += [{"c_t": 1, "method": "lagrange", "seconds": 1.0},
    ...          {"c_t": 10, "method": "lagrange", "status": "timeout", "seconds": None}]
    >>> print(scaling_alt_text(rows))  # doctest: +NORMALIZE_WHITESPACE
    A log-log chart of time in seconds against c_t from 1 to 10, one line per method. The time
    of paper rises at every step, by a factor of 2 from c_t = 1 to 10. The lagrange approach is
    a single point, at c_t = 1 (it timed out at c_t = 10).
    """
    every = [dict(r) for r in rows]
    ok = _ok_rows(every)
    if not ok:
        raise ValueError("rows: no finished row to describe")
    c_ts = sorted({r["c_t"] for r in ok})
    text = (
        f"A log-log chart of time in seconds against c_t from {c_ts[0]:,} to {c_ts[-1]:,}, one "
        "line per method."
    )
    rising, falling, single = [], [], []
    for m in _methods_in(ok):
        pts = sorted((r["c_t"], max(r["seconds"], 1e-6)) for r in ok if r["method"] == m)
        if len(pts) == 1:
            single.append((m, pts[0][0]))
            continue
        x = pts[-1][1] / pts[0][1]
        factor = f"by a factor of {f'{x:,.0f}' if x >= 10 else f'{x:.2g}'} from c_t = "
        factor += f"{pts[0][0]:,} to {pts[-1][0]:,}"
        drops = [(a[0], b[0]) for a, b in zip(pts, pts[1:], strict=False) if b[1] <= a[1]]
        if drops:
            where = "; ".join(f"from c_t = {a:,} to {b:,}" for a, b in drops)
            falling.append(f"{m} falls {where} and changes {factor} overall")
        else:
            rising.append((m, factor))
    if rising:
        text += " The time of " + "; of ".join(f"{m} rises at every step, {f}" for m, f in rising)
        text += "."
    if falling:
        text += " Not every line rises: " + "; ".join(falling) + "."
    for m, c_t in single:
        text += f" The {m} approach is a single point, at c_t = {c_t:,}"
        notes = []
        for status, words in (("timeout", "timed out"), ("not attempted", "was not attempted")):
            at = sorted(r["c_t"] for r in every if r["method"] == m and r.get("status") == status)
            if at:
                notes.append(f"{words} at c_t = {_c_t_list(at)}")
        text += f" (it {' and '.join(notes)})." if notes else "."
    return text


def plot_location_ranking(result, branch=0, model=None, pose=EXAMPLE_POSE, ax=None):
    """The candidate backup locations of one branch on the manipulator, in the study's ranking.

    The ranking is :meth:`~ftjam.study.StudyResult.ranking`'s: by the cases restored within the
    actuator band, then restored or marginal, then the unit-free score (eq. (20) per case when
    no case is unrestorable), as the title says.

    Each location is drawn at its point at ``pose`` and labelled with its rank as the table
    prints it (:meth:`~ftjam.study.StudyResult.rank_labels`: 1 = best, ``2=`` for a tie); the
    best location's ``s_opt`` is drawn through it (rotated to ``pose`` if its link moves). The
    colour is the score the ranking compares, the unit-free score per case
    (:attr:`~ftjam.study.LocationResult.unit_free_log_w_restored` / K: ``log w_opt / K``, eq.
    (20), when no case is unrestorable and the ratios are pure numbers). A location that
    restores no case (score ``-inf``) is a hollow grey marker outside the colour scale; the
    colour bar is drawn only when at least two locations have different finite scores. A key in
    the corner lists the ranks, names and scores.

    Parameters
    ----------
    result : StudyResult
    branch : int, optional
    model : ParallelManipulator, optional
        The example manipulator if omitted.
    pose : array_like, shape (6,), optional
        Where to draw the manipulator (the design pose by default).
    ax : Axes3D, optional

    Returns
    -------
    Axes3D
        The locations have ``gid="locations"``, the best axis ``gid="best_axis"``.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from ftjam.study import run_study, sample_poses
    >>> res = run_study(sample_poses(5, seed=0), branches=[0])
    >>> ax = plot_location_ranking(res, 0)
    >>> "locations" in {c.get_gid() for c in ax.collections}
    True
    """
    from ..model import example_manipulator
    from .manipulator import plot_manipulator

    if not isinstance(result, StudyResult):
        raise ValueError(f"result must be a StudyResult, got {type(result).__name__}")
    model = example_manipulator() if model is None else model
    branch = check_index(branch, model.n_branches, "branch")
    ranks = result.rank_labels(branch)
    ax = plot_manipulator(model, pose, ax=ax, branch=branch, labels=False)
    runs = [result.results[branch, name] for name in ranks]
    points = np.array([r.location.position(model, pose, branch) for r in runs])
    score = np.array([r.unit_free_log_w_restored / r.cases.K for r in runs])
    finite = np.isfinite(score)
    sc = ax.scatter(*points[finite].T, c=score[finite], cmap="plasma", s=70, depthshade=False,
                    edgecolors="k")  # fmt: skip
    sc.set_gid("locations")
    if (~finite).any():
        lost = ax.scatter(*points[~finite].T, s=70, depthshade=False, facecolors="none",
                          edgecolors="0.45", linewidths=1.5)  # fmt: skip
        lost.set_gid("locations_lost")
    label = "unit-free score / K (the ranking's)"
    if np.unique(np.round(score[finite], 12)).size >= 2:
        ax.figure.colorbar(sc, ax=ax, shrink=0.6, pad=0.1, label=label)
    key = []
    for (name, rank), X, value in zip(ranks.items(), points, score, strict=True):
        ax.text(*(X + [0.0, 0.0, 0.02]), rank, fontsize=10, fontweight="bold")
        shown = f"{value:+.3f}" if np.isfinite(value) else "-inf, restores no case"
        key.append(f"{rank}: {name} ({shown})")
    key.insert(0, label + ":")
    ax.text2D(-0.05, 0.95, "\n".join(key), transform=ax.transAxes, fontsize=10, va="top")
    best = runs[0]
    s = best.s_opt
    if best.location.link != "base":
        s = best.location.R_r(model, pose, branch=branch) @ s
    seg = np.column_stack([points[0] - 0.12 * s, points[0] + 0.12 * s])
    (ln,) = ax.plot(*seg, color="red", linewidth=2.5, label=f"s_opt at {best.location.name}")
    ln.set_gid("best_axis")
    name = f"{result.model_name}, " if result.model_name else ""
    ax.set_title(f"{name}{branch_label(branch, result.model_name)}:\n{RANKING_TITLE}")
    return ax
