r"""Pictures that move: a jam along a path and the backup taking over, offline.

For a :class:`~ftjam.recovery.JamSimulation` (any manipulator, in 3-D) or a
:class:`~ftjam.recovery.PlanarJamSimulation` (the planar 3-RRR):

* :func:`plot_jam_pose`: the manipulator at one instant, with the platform's path traced up to
  it, the jammed joint marked (a red cross, from the jam on), the backup drawn (a revolute one as
  a diamond with its axis, a slider as its rail with a square carriage displaced along it: grey
  while locked, red once released; the link it drives in red) and the backup's angle or
  displacement in the title;
* :func:`plot_jam_series`: ``det_ratio(t)`` (eq. 12 along the path) or the actuated joints'
  rates, with a time cursor;
* :func:`plot_jam_frame`: the three panels of one frame; :func:`plot_jam_strip`: a strip of
  frames, the static figure for print; both, and every animation, titled by :func:`jam_title`
  (the model, the branch, the jammed joint, the location, the backup's kind and axis), the
  rates with a legend and their units, the ratio of determinants unit-free when it carries a
  unit, and the animation's frames with the alt text of :func:`jam_alt_text`, written from the
  plotted numbers;
* :func:`animate_jam`: a :class:`matplotlib.animation.FuncAnimation` of the frames, and
  :func:`jam_animation_html` its HTML page fragment.

**Offline HTML.** Matplotlib's ``to_jshtml`` embeds the frames as PNG images but loads the
icons of its buttons (Font Awesome) from a CDN, so offline the buttons are blank.
:func:`animation_html` removes that link and draws every icon as an inline SVG, so the page
needs nothing from the network; it also gives the animation an identifier derived from its
frames (matplotlib draws a random one), so that the same animation gives the same HTML. The
fragment hides itself in print (``@media print``): the book prints :func:`plot_jam_strip`.
The size is bounded by the number of frames and their resolution (:data:`FRAME_DPI`,
:data:`MAX_FRAMES`); :data:`MAX_HTML_BYTES` is enforced.
"""

from __future__ import annotations

import hashlib
import math
import re
from html import escape

import numpy as np

from ..checks import check_count, check_index
from ._axes import axes2d, axes3d, equal_aspect_3d
from ._jam_text import JAM_COLOR, _det_series, _rates, _wrap, jam_alt_text, jam_title
from .manipulator import BRANCH_COLORS

__all__ = [
    "FRAME_DPI",
    "MAX_FRAMES",
    "MAX_HTML_BYTES",
    "frame_indices",
    "plot_jam_pose",
    "plot_jam_series",
    "plot_jam_frame",
    "plot_jam_strip",
    "animate_jam",
    "animation_html",
    "jam_animation_html",
    "jam_title",
    "jam_alt_text",
]

#: Resolution of the frames of an animation, dots per inch (a 6 x 6.6 inch frame: 450 x 495
#: px, its text 10 to 12 points: 10 to 12 px).
FRAME_DPI = 75
#: The size of a frame, inches.
FRAME_SIZE = (6.0, 6.6)
#: Most frames an animation holds (its size grows with the number of frames).
MAX_FRAMES = 80
#: Largest HTML fragment :func:`animation_html` returns, bytes (5 MB).
MAX_HTML_BYTES = 5_000_000

_JAM = JAM_COLOR
_LOCKED = "0.45"

# Inline SVG icons for the buttons of matplotlib's HTML animation (viewBox 0 0 16 16, drawn in
# the button's text colour); no namespace attribute is needed inside HTML.
_SVG = (
    '<svg width="14" height="14" viewBox="0 0 16 16" aria-hidden="true" focusable="false">{}</svg>'
)
_ICONS = {
    "fa fa-minus": '<rect x="2" y="7" width="12" height="2" fill="currentColor"/>',
    "fa fa-plus": '<path d="M7 2h2v5h5v2H9v5H7V9H2V7h5z" fill="currentColor"/>',
    "fa fa-fast-backward": '<path d="M2 2h2v12H2zM9 8l5-6v12zM4 8l5-6v12z" fill="currentColor"/>',
    "fa fa-step-backward": '<path d="M3 2h2v12H3zM13 2v12L5 8z" fill="currentColor"/>',
    "fa fa-play fa-flip-horizontal": '<path d="M13 2v12L3 8z" fill="currentColor"/>',
    "fa fa-pause": '<path d="M3 2h4v12H3zM9 2h4v12H9z" fill="currentColor"/>',
    "fa fa-play": '<path d="M3 2v12l10-6z" fill="currentColor"/>',
    "fa fa-step-forward": '<path d="M11 2h2v12h-2zM3 2v12l8-6z" fill="currentColor"/>',
    "fa fa-fast-forward": '<path d="M12 2h2v12h-2zM7 8L2 2v12zm5 0L7 2v12z" fill="currentColor"/>',
}
_STYLESHEET = re.compile(r'<link rel="stylesheet"\s+href="[^"]*font-awesome[^"]*">\s*')
_ID = re.compile(r'id="_anim_img([0-9a-f]+)"')
_PRINT_STYLE = (
    "<style>@media print { .ftjam-animation { display: none !important; } }\n"
    ".ftjam-animation .anim-buttons button { height: 28px; line-height: 0; }\n"
    ".ftjam-animation .anim-buttons svg { vertical-align: middle; }</style>\n"
)


def _is_planar(sim):
    from ..recovery import JamSimulation, PlanarJamSimulation

    if isinstance(sim, PlanarJamSimulation):
        return True
    if isinstance(sim, JamSimulation):
        return False
    raise ValueError(
        f"sim must be a JamSimulation or a PlanarJamSimulation, got {type(sim).__name__}"
    )


def frame_indices(sim, frames=40):
    """The instants an animation shows: evenly spread, with the jam instant among them.

    Parameters
    ----------
    sim : JamSimulation or PlanarJamSimulation
    frames : int, optional
        At most this many (and at most :data:`MAX_FRAMES`); fewer if the path is shorter.

    Returns
    -------
    numpy.ndarray of int, shape (n,)
        Increasing instants, the first and the last of the path included.

    Examples
    --------
    >>> from ftjam.planar import Planar3RRR
    >>> from ftjam.recovery import planar_circle_path, simulate_planar_jam
    >>> poses, times = planar_circle_path(Planar3RRR(), n=25)
    >>> sim = simulate_planar_jam(Planar3RRR(), poses, times, at=5.0, point=[0.25, -0.05])
    >>> frame_indices(sim, 6).tolist()
    [0, 5, 12, 14, 19, 24]
    """
    _is_planar(sim)
    frames = check_count(frames, "frames")
    if frames > MAX_FRAMES:
        raise ValueError(f"frames must be at most MAX_FRAMES = {MAX_FRAMES}, got {frames}")
    T = sim.times.shape[0]
    if frames >= T:
        return np.arange(T)
    idx = np.unique(np.round(np.linspace(0, T - 1, frames)).astype(int))
    if sim.jam_index not in idx and frames >= 3:
        inner = np.arange(1, idx.size - 1)
        near = inner[np.argmin(np.abs(idx[inner] - sim.jam_index))]
        idx[near] = sim.jam_index
    return np.unique(idx)


# ------------------------------------------------------------------------------------------
# One instant
# ------------------------------------------------------------------------------------------


class _Geometry:
    """What every frame of a simulation draws, computed once: polylines, bounds, the path."""

    def __init__(self, sim):
        self.sim = sim
        self.planar = _is_planar(sim)
        if self.planar:
            self.lines = None
            P = sim.poses[:, :2]
            pts = [sim.joint_points.reshape(-1, 2), sim.backup_point[None], P]
        else:
            self.lines = sim.branch_polylines()
            P = sim.poses[:, 3:]
            pts = [ln.reshape(-1, 3) for ln in self.lines]
            pts.append(sim.model.base_points)
        allpts = np.vstack(pts)
        self.bounds = allpts[np.all(np.isfinite(allpts), axis=1)]
        self.P = P


def _title(sim, k):
    t = float(sim.times[k])
    if k < sim.jam_index:
        state = "healthy"
    elif sim.followed[k] and getattr(sim, "backup_type", "R") == "P":
        state = f"slider at {1000 * float(sim.backup_value[k]):+.1f} mm"
    elif sim.followed[k]:
        value = sim.backup_angle if _is_planar(sim) else sim.backup_value
        state = f"backup at {math.degrees(float(value[k])):+.1f} deg"
    else:
        from ..recovery import RecoveryStatus

        state = "cannot follow: " + RecoveryStatus(int(sim.status[k])).name.lower().replace(
            "_", " "
        )
    return f"t = {t:.2f} s, {state}"


def _draw_spatial(ax, geo, k, labels):
    sim = geo.sim
    m = sim.model
    base = m.base_points
    loop = np.vstack([base, base[:1]]).T
    ax.plot(*loop, color="0.3", lw=2.0, gid="base")
    corners = m.platform_points(sim.poses[k])
    loop = np.vstack([corners, corners[:1]]).T
    ax.plot(*loop, color="k", lw=2.0, gid="platform")
    ax.plot(*geo.P.T, color="0.6", lw=0.8, ls=":", gid="path")
    ax.plot(*geo.P[: k + 1].T, color="k", lw=1.4, gid="trace")
    after = k >= sim.jam_index
    for i, line in enumerate(geo.lines):
        pts = line[k]
        color = BRANCH_COLORS[i % len(BRANCH_COLORS)]
        ax.plot(*pts.T, color=color, lw=2.6, alpha=0.9, marker="o", ms=2.5, gid=f"branch {i}")
    # the backup: its point, its axis and (released) the link it drives
    A = sim.backup_points[k]
    a = sim.backup_axes[k]
    if np.all(np.isfinite(A)):
        color = _JAM if after and sim.followed[k] else _LOCKED
        half = 0.08 * m.size
        seg = np.column_stack([A - half * a, A + half * a])
        if sim.backup_type == "P":  # a slider: its rail along the axis, the carriage on it
            ax.plot(*seg, color=color, lw=5.0, alpha=0.6, solid_capstyle="butt", gid="backup rail")
            slid = A + (sim.backup_value[k] if after and sim.followed[k] else 0.0) * a
            ax.scatter(*slid, color=color, marker="s", s=60, depthshade=False, gid="backup")
        else:
            ax.plot(*seg, color=color, lw=2.5, gid="backup axis")
            ax.scatter(*A, color=color, marker="D", s=40, depthshade=False, gid="backup")
        if after and sim.followed[k]:
            drive = geo.lines[sim.branch][k, sim.chain.link + 1 : sim.chain.link + 3]
            ax.plot(*drive.T, color=_JAM, lw=4.0, alpha=0.8, gid="backup link")
        if labels:
            name = "slider" if sim.backup_type == "P" else "backup"
            ax.text(*(A + [0.0, 0.0, -0.1 * m.size]), name, color=color, fontsize=10)
    # the jammed joint, from the jam on
    if after:
        line = geo.lines[sim.branch][k]
        pos = 1 + sim.joint + int(sim.chain.link <= sim.joint)  # base, joints, backup
        X = line[pos]
        if m.joint_types[sim.branch][sim.joint] == "P" and pos + 1 < line.shape[0]:
            X = 0.5 * (line[pos] + line[pos + 1])  # a locked leg: the middle of the leg
        if np.all(np.isfinite(X)):
            ax.scatter(*X, color=_JAM, marker="X", s=90, depthshade=False, gid="jammed joint")
            if labels:
                ax.text(*(X + [0.0, 0.0, 0.05 * m.size]), "jammed", color=_JAM, fontsize=10)
    equal_aspect_3d(ax, geo.bounds, margin=0.02)
    ax.set_box_aspect((1, 1, 1), zoom=1.2)
    ax.tick_params(labelsize=8)
    ax.set_xlabel("x [m]", fontsize=9)
    ax.set_ylabel("y [m]", fontsize=9)
    ax.set_zlabel("z [m]", fontsize=9)
    ax.set_title(_title(sim, k), fontsize=11)


def _draw_planar(ax, geo, k, labels):
    sim = geo.sim
    robot = sim.robot
    A0 = robot.base_points()
    tri = np.vstack([A0, A0[:1]])
    ax.plot(tri[:, 0], tri[:, 1], ":", color="0.4", lw=1, gid="base")
    pts = sim.joint_points[k]
    ax.plot(*geo.P.T, color="0.6", lw=0.8, ls=":", gid="path")
    ax.plot(*geo.P[: k + 1].T, color="k", lw=1.4, gid="trace")
    C = pts[:, 2]
    if np.all(np.isfinite(C)):
        plat = np.vstack([C, C[:1]])
        ax.fill(plat[:, 0], plat[:, 1], color="0.8", alpha=0.8, ec="black", gid="platform")
    after = k >= sim.jam_index
    for i, branch in enumerate(pts):
        color = f"C{i}"
        xy = branch.T
        ax.plot(*xy, "-o", color=color, lw=3, ms=6, mec="k", gid=f"branch {i}")
    Q = sim.backup_point
    released = after and sim.followed[k]
    color = _JAM if released else _LOCKED
    if released:
        A, E = pts[sim.branch, 0], pts[sim.branch, 1]
        body = np.array([A, Q, E])
        ax.plot(body[:, 0], body[:, 1], color=_JAM, lw=3.5, alpha=0.8, gid="backup link")
    ax.plot(*Q, marker="D", ms=9, color=color, mec="k", ls="none", gid="backup")
    if labels:
        ax.annotate("backup", Q, textcoords="offset points", xytext=(8, -12), color=color)
    if after and np.all(np.isfinite(pts[sim.branch, 0])):
        ax.plot(*pts[sim.branch, 0], marker="X", ms=12, color=_JAM, ls="none", gid="jammed joint")
        if labels:
            X = pts[sim.branch, 0]
            ax.annotate("jammed", X, textcoords="offset points", xytext=(8, 6), color=_JAM)
    lo, hi = geo.bounds.min(axis=0), geo.bounds.max(axis=0)
    pad = 0.06 * float(np.max(hi - lo))
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(_title(sim, k), fontsize=11)


def plot_jam_pose(sim, k, ax=None, labels=True):
    """The manipulator at instant ``k`` of a simulated jam.

    Parameters
    ----------
    sim : JamSimulation or PlanarJamSimulation
    k : int
        0-based instant.
    ax : Axes, optional
        A 3-D Axes for a :class:`~ftjam.recovery.JamSimulation`, a 2-D one for a planar
        simulation; created if omitted.
    labels : bool, optional
        Name the backup and the jammed joint.

    Returns
    -------
    Axes
        Every group of artists has a ``gid``: ``"base"``, ``"platform"``, ``"path"``,
        ``"trace"``, ``"branch <i>"``, ``"backup"``, ``"backup axis"`` (3-D), ``"backup link"``
        (once released) and ``"jammed joint"`` (from the jam on).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from ftjam.planar import Planar3RRR
    >>> from ftjam.recovery import planar_circle_path, simulate_planar_jam
    >>> poses, times = planar_circle_path(Planar3RRR(), n=25)
    >>> sim = simulate_planar_jam(Planar3RRR(), poses, times, at=5.0, point=[0.25, -0.05])
    >>> ax = plot_jam_pose(sim, 20)
    >>> sorted({ln.get_gid() for ln in ax.lines})[:4]
    ['backup', 'backup link', 'base', 'branch 0']
    """
    _is_planar(sim)
    k = check_index(k, sim.times.shape[0], "k", of="instants")
    return _pose(sim, k, ax, labels, _Geometry(sim))


def _pose(sim, k, ax, labels, geo):
    if geo.planar:
        ax = axes2d(ax, figsize=(7.0, 6.5))
        _draw_planar(ax, geo, k, labels)
    else:
        ax = axes3d(ax, figsize=(8.0, 7.5))
        _draw_spatial(ax, geo, k, labels)
    return ax


def plot_jam_series(sim, quantity="det_ratio", k=None, ax=None):
    """``det_ratio(t)`` or the actuated joints' rates along the path, with a time cursor.

    Parameters
    ----------
    sim : JamSimulation or PlanarJamSimulation
    quantity : {"det_ratio", "rates"}, optional
        ``"det_ratio"``: ``|det J_a|`` in service over the healthy one (eq. 12 along the
        path; made unit-free by the model's length, :attr:`JamSimulation.unit_free_det_ratio
        <ftjam.recovery.JamSimulation.unit_free_det_ratio>`, when the ratio carries a unit, so
        that one axis holds pure numbers before and after the jam); ``"rates"``: the actuated
        joints' rates with a legend and their units, the jammed slot in red (the healthy rate
        dashed, the backup's solid after the jam, on a twin axis when its unit differs), the
        others thin.
    k : int, optional
        The instant of the cursor (none if omitted).
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.axes.Axes
        The cursor line has ``gid="cursor"``, the jam's line ``gid="jam"``.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from ftjam.planar import Planar3RRR
    >>> from ftjam.recovery import planar_circle_path, simulate_planar_jam
    >>> poses, times = planar_circle_path(Planar3RRR(), n=25)
    >>> sim = simulate_planar_jam(Planar3RRR(), poses, times, at=5.0, point=[0.25, -0.05])
    >>> ax = plot_jam_series(sim, "rates", k=3)
    >>> [ln.get_gid() for ln in ax.lines][-2:]
    ['jam', 'cursor']
    """
    planar = _is_planar(sim)
    if quantity not in ("det_ratio", "rates"):
        raise ValueError(f"quantity must be 'det_ratio' or 'rates', got {quantity!r}")
    if k is not None:
        k = check_index(k, sim.times.shape[0], "k", of="instants")
    ax = axes2d(ax, figsize=(8.0, 2.6))
    t = sim.times
    if quantity == "det_ratio":
        ratio, label = _det_series(sim)
        ax.axhline(1.0, color="0.6", lw=0.8, ls=":")
        ax.plot(t, ratio, color="k", lw=1.6, gid="det_ratio")
        ax.set_ylabel(label, fontsize=9)
        finite = ratio[np.isfinite(ratio)]
        ax.set_ylim(0.0, 1.15 * max(1.0, float(finite.max()) if finite.size else 1.0))
    else:
        _rates(ax, sim, planar, t)
    ax.axvline(sim.jam_time, color=_JAM, lw=1.0, ls="--", gid="jam")
    if k is not None:
        ax.axvline(t[k], color="k", lw=1.2, gid="cursor")
    ax.set_xlim(t[0], t[-1])
    ax.set_xlabel("t [s]", fontsize=9)
    ax.tick_params(labelsize=8)
    return ax


def _frame_figure(planar, dpi=None, fig=None, title=None):
    if fig is None:
        import matplotlib.pyplot as plt

        fig = plt.figure(figsize=FRAME_SIZE, dpi=dpi)
    if title:
        fig.suptitle(_wrap(title), fontsize=10, y=0.995, va="top")
    grid = fig.add_gridspec(
        3,
        1,
        height_ratios=(3.2, 1.0, 1.0),
        hspace=0.55,
        left=0.13,
        right=0.87,
        top=0.90,
        bottom=0.07,
    )
    top = fig.add_subplot(grid[0], projection=None if planar else "3d")
    return fig, (top, fig.add_subplot(grid[1]), fig.add_subplot(grid[2]))


def plot_jam_frame(sim, k, fig=None):
    """One frame: the manipulator at instant ``k`` above ``det_ratio(t)`` and the rates.

    Parameters
    ----------
    sim : JamSimulation or PlanarJamSimulation
    k : int
        0-based instant.
    fig : matplotlib.figure.Figure, optional
        An empty figure to draw in (a new 7.5 x 7.5 inch one if omitted).

    Returns
    -------
    tuple of Axes
        The manipulator's Axes, the ``det_ratio`` Axes and the rates' Axes.
    """
    planar = _is_planar(sim)
    k = check_index(k, sim.times.shape[0], "k", of="instants")
    _, axes = _frame_figure(planar, fig=fig, title=jam_title(sim))
    _pose(sim, k, axes[0], True, _Geometry(sim))
    plot_jam_series(sim, "det_ratio", k=k, ax=axes[1])
    plot_jam_series(sim, "rates", k=k, ax=axes[2])
    return axes


def plot_jam_strip(sim, frames=4, fig=None):
    """A strip of frames of a simulated jam: the static figure for print.

    The frames are :func:`frame_indices` (the jam instant among them), drawn side by side, with
    ``det_ratio(t)`` below them and a cursor at each frame's time.

    Parameters
    ----------
    sim : JamSimulation or PlanarJamSimulation
    frames : int, optional
        Number of frames (at least 2).
    fig : matplotlib.figure.Figure, optional
        An empty figure (a new one, 3.2 inches per frame wide, if omitted).

    Returns
    -------
    numpy.ndarray of Axes, shape (frames + 1,)
        The frames' Axes, then the ``det_ratio`` Axes.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from ftjam.planar import Planar3RRR
    >>> from ftjam.recovery import planar_circle_path, simulate_planar_jam
    >>> poses, times = planar_circle_path(Planar3RRR(), n=25)
    >>> sim = simulate_planar_jam(Planar3RRR(), poses, times, at=5.0, point=[0.25, -0.05])
    >>> len(plot_jam_strip(sim, 3))
    4
    """
    planar = _is_planar(sim)
    frames = check_count(frames, "frames")
    if frames < 2:
        raise ValueError(f"frames must be at least 2, got {frames}")
    idx = frame_indices(sim, min(frames, MAX_FRAMES))
    if fig is None:
        import matplotlib.pyplot as plt

        fig = plt.figure(figsize=(3.2 * idx.size, 5.6))
    fig.suptitle(jam_title(sim), fontsize=10)
    grid = fig.add_gridspec(
        2, idx.size, height_ratios=(3.2, 1.0), hspace=0.35, wspace=0.05, top=0.9
    )
    geo = _Geometry(sim)
    axes = []
    for n, k in enumerate(idx):
        ax = fig.add_subplot(grid[0, n], projection=None if planar else "3d")
        _pose(sim, int(k), ax, n == 0 or k == sim.jam_index, geo)
        ax.title.set_fontsize(9)
        if not planar:  # one scale for every frame: the ticks of the first are enough
            ax.set_xlabel("")
            ax.set_ylabel("")
            ax.set_zlabel("")
            ax.set_xticklabels([])
            ax.set_yticklabels([])
            ax.set_zticklabels([])
        axes.append(ax)
    bottom = fig.add_subplot(grid[1, :])
    plot_jam_series(sim, "det_ratio", ax=bottom)
    for k in idx:
        bottom.axvline(sim.times[k], color="k", lw=0.8, gid="cursor")
    axes.append(bottom)
    return np.array(axes, dtype=object)


# ------------------------------------------------------------------------------------------
# The animation
# ------------------------------------------------------------------------------------------


def animate_jam(sim, frames=40, interval=150, dpi=FRAME_DPI):
    """A :class:`matplotlib.animation.FuncAnimation` of a simulated jam.

    Each frame is :func:`plot_jam_frame` at one of :func:`frame_indices`: the manipulator
    redrawn, the cursors moved.

    Parameters
    ----------
    sim : JamSimulation or PlanarJamSimulation
    frames : int, optional
        At most this many frames (at most :data:`MAX_FRAMES`).
    interval : float, optional
        Milliseconds between frames when played.
    dpi : float, optional
        Resolution of the frames.

    Returns
    -------
    matplotlib.animation.FuncAnimation
        Its figure is ``anim._fig``; the instants shown are ``anim.ftjam_frames``.
    """
    from matplotlib.animation import FuncAnimation

    planar = _is_planar(sim)
    idx = frame_indices(sim, frames)
    if not (isinstance(interval, int | float) and math.isfinite(interval) and interval > 0):
        raise ValueError(f"interval must be a positive number of milliseconds, got {interval!r}")
    if not (isinstance(dpi, int | float) and math.isfinite(dpi) and dpi > 0):
        raise ValueError(f"dpi must be a positive number, got {dpi!r}")
    fig, (top, mid, low) = _frame_figure(planar, dpi, title=jam_title(sim))
    geo = _Geometry(sim)
    plot_jam_series(sim, "det_ratio", ax=mid)
    plot_jam_series(sim, "rates", ax=low)
    cursors = [ax.axvline(sim.times[idx[0]], color="k", lw=1.2, gid="cursor") for ax in (mid, low)]
    view = None if planar else (top.elev, top.azim)

    def draw(n):
        k = int(idx[n])
        top.cla()
        _pose(sim, k, top, True, geo)
        if view is not None:
            top.view_init(*view)
        for c in cursors:
            c.set_xdata([sim.times[k], sim.times[k]])
        return [top, *cursors]

    anim = FuncAnimation(fig, draw, frames=idx.size, interval=interval, blit=False)
    anim.ftjam_frames = idx
    return anim


def animation_html(anim, fps=None, default_mode="loop", alt=None):
    """The HTML of an animation, playable offline: matplotlib's ``to_jshtml`` made self-contained.

    The Font Awesome stylesheet that ``to_jshtml`` links from a CDN is removed and every button
    icon is drawn as an inline SVG; the animation's random identifier is replaced by one derived
    from the frames (so the same animation gives the same HTML); the fragment is wrapped in a
    ``div.ftjam-animation`` that is hidden in print.

    Parameters
    ----------
    anim : matplotlib.animation.Animation
    fps : float, optional
        Frames per second when played (from the animation's interval if omitted).
    default_mode : {"loop", "once", "reflect"}, optional
    alt : str, optional
        The alt text of the frames' image (and the label of the fragment), e.g.
        :func:`jam_alt_text`.

    Returns
    -------
    str

    Raises
    ------
    ValueError
        If the HTML exceeds :data:`MAX_HTML_BYTES` (fewer frames or a lower dpi help), or if
        matplotlib's template changed so that an external link or an unknown icon remains.
    """
    import matplotlib as mpl

    if default_mode not in ("loop", "once", "reflect"):
        raise ValueError(f"default_mode must be 'loop', 'once' or 'reflect', got {default_mode!r}")
    limit_mb = MAX_HTML_BYTES / 2**20 + 1.0
    style = {
        "animation.embed_limit": limit_mb,
        "savefig.bbox": "standard",
        "savefig.dpi": "figure",
        "animation.frame_format": "png",
    }
    with mpl.rc_context(style):
        html = anim.to_jshtml(fps=fps, embed_frames=True, default_mode=default_mode)
    html = _STYLESHEET.sub("", html)
    for name, body in _ICONS.items():
        html = html.replace(f'<i class="{name}"></i>', _SVG.format(body))
    if 'class="fa' in html or re.search(r"(?:src|href)\s*=\s*[\"']?(?:https?:)?//", html):
        raise ValueError(
            "matplotlib's animation template changed: an icon or an external link is left"
        )
    match = _ID.search(html)
    if match is None:
        raise ValueError("matplotlib's animation template changed: no animation identifier")
    ident = hashlib.sha256(html.replace(match.group(1), "").encode()).hexdigest()[:32]
    html = html.replace(match.group(1), ident)
    if alt:
        tag = f'<img id="_anim_img{ident}"'
        html = html.replace(tag, f'<img alt="{escape(alt, quote=True)}" id="_anim_img{ident}"')
    out = f'<div class="ftjam-animation">\n{_PRINT_STYLE}{html}\n</div>\n'
    if len(out.encode()) > MAX_HTML_BYTES:
        raise ValueError(
            f"the animation's HTML has {len(out.encode())} bytes, more than MAX_HTML_BYTES = "
            f"{MAX_HTML_BYTES}: use fewer frames or a lower dpi"
        )
    return out


def jam_animation_html(sim, frames=40, fps=6, dpi=FRAME_DPI):
    """The offline HTML animation of a simulated jam (:func:`animate_jam`, :func:`animation_html`).

    Parameters
    ----------
    sim : JamSimulation or PlanarJamSimulation
    frames : int, optional
        At most this many frames (at most :data:`MAX_FRAMES`).
    fps : float, optional
        Frames per second when played.
    dpi : float, optional
        Resolution of the frames.

    Returns
    -------
    str
        A ``div`` to put in a page (or in a file of its own); it loads nothing from the network.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from ftjam.planar import Planar3RRR
    >>> from ftjam.recovery import planar_circle_path, simulate_planar_jam
    >>> poses, times = planar_circle_path(Planar3RRR(), n=25)
    >>> sim = simulate_planar_jam(Planar3RRR(), poses, times, at=5.0, point=[0.25, -0.05])
    >>> html = jam_animation_html(sim, frames=4, dpi=30)
    >>> html.count("data:image/png;base64"), "https://" in html
    (4, False)
    """
    import matplotlib.pyplot as plt

    if not (isinstance(fps, int | float) and math.isfinite(fps) and fps > 0):
        raise ValueError(f"fps must be a positive number of frames per second, got {fps!r}")
    anim = animate_jam(sim, frames=frames, interval=1000.0 / fps, dpi=dpi)
    try:
        return animation_html(anim, fps=fps, alt=jam_alt_text(sim))
    finally:
        plt.close(anim._fig)
