"""Plot of the Ref. [4] baseline: the Lagrange solve against the algebraic method, in time.

The rows come from ``python -m ftjam verify-derivations --baseline`` (see :mod:`ftjam.verify`).
The figure's alt text (:func:`baseline_alt_text`) is written from the same rows, so that it
describes the points actually drawn.
"""

from __future__ import annotations

from dataclasses import asdict, is_dataclass

from ._axes import axes2d

__all__ = ["plot_baseline_times", "baseline_alt_text"]


def _rows(rows):
    rows = [asdict(r) if is_dataclass(r) else dict(r) for r in rows]
    if not rows:
        raise ValueError("rows must hold at least one baseline row")
    return rows


def _poses(values):
    """``c_t = 1``, ``c_t = 1 and 2``, ``c_t = 1, 2 and 3``."""
    words = [str(v) for v in values]
    return "c_t = " + (words[0] if len(words) == 1 else ", ".join(words[:-1]) + " and " + words[-1])


def _range(values, scale, unit):
    lo, hi = scale * min(values), scale * max(values)
    if f"{lo:.3g}" == f"{hi:.3g}":
        return f"{lo:.3g} {unit}"
    return f"{lo:.3g} to {hi:.3g} {unit}"


def baseline_alt_text(rows, timeout=None):
    """The alt text of :func:`plot_baseline_times` for the same rows, written from their numbers.

    It names the poses where the Lagrange solve finished and how long it took, the poses where
    it gave no answer (drawn as crosses on the time limit), and the range of the algebraic
    method's times, so that a changed run changes the text.

    Parameters
    ----------
    rows : sequence of dict or ftjam.verify.BaselineRow
        As for :func:`plot_baseline_times`.
    timeout : float, optional
        The time limit drawn by :func:`plot_baseline_times`.

    Returns
    -------
    str

    Examples
    --------
    >>> rows = [{"poses": 1, "status": "ok", "lagrange_seconds": 1.5, "algebraic_seconds": 3e-4},
    ...         {"poses": 2, "status": "timeout", "lagrange_seconds": 60.0,
    ...          "algebraic_seconds": 4e-4}]
    >>> print(baseline_alt_text(rows, timeout=60.0))  # doctest: +NORMALIZE_WHITESPACE
    A chart of wall time in seconds, on a log axis, against the number of poses c_t from 1 to
    2. The Lagrange solve (red dots) finishes at c_t = 1, in 1.5 s; at c_t = 2 it gives no
    answer within the time limit of 60 s, drawn as red crosses on the dashed limit line. The
    algebraic method (blue squares) takes 0.3 to 0.4 ms at every size.
    """
    rows = sorted(_rows(rows), key=lambda r: r["poses"])
    poses = [r["poses"] for r in rows]
    ok = [r for r in rows if r["status"] == "ok"]
    late = [r for r in rows if r["status"] != "ok"]
    text = (
        "A chart of wall time in seconds, on a log axis, against the number of poses c_t from "
        f"{min(poses)} to {max(poses)}. "
    )
    if ok:
        times = [r["lagrange_seconds"] for r in ok]
        text += (
            f"The Lagrange solve (red dots) finishes at {_poses([r['poses'] for r in ok])}, in "
            f"{_range(times, 1.0, 's')}"
        )
    else:
        text += "The Lagrange solve finishes at no size"
    if late:
        late_poses = [r["poses"] for r in late]
        where = (
            f"from c_t = {late_poses[0]} on"
            if late_poses == poses[len(poses) - len(late) :] and len(late) > 1
            else f"at {_poses(late_poses)}"
        )
        limit = "" if timeout is None else f" of {timeout:g} s"
        line = "" if timeout is None else " on the dashed limit line"
        text += (
            f"; {where} it gives no answer within the time limit{limit}, drawn as red crosses{line}"
        )
    algebraic = [r["algebraic_seconds"] for r in rows]
    text += (
        f". The algebraic method (blue squares) takes {_range(algebraic, 1e3, 'ms')} at every size."
    )
    return text


def plot_baseline_times(rows, timeout=None, ax=None):
    """Wall time of Ref. [4]'s Lagrange solve and of the algebraic method against the poses.

    Parameters
    ----------
    rows : sequence of dict or ftjam.verify.BaselineRow
        Rows of :func:`ftjam.verify.run_baseline` (or of a stored run,
        :func:`ftjam.verify.read_baseline`).
    timeout : float, optional
        The time limit, drawn as a dashed line; timed-out solves are drawn on it as crosses.
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.axes.Axes

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> rows = [{"poses": 1, "status": "ok", "lagrange_seconds": 1.5, "algebraic_seconds": 3e-4},
    ...         {"poses": 2, "status": "timeout", "lagrange_seconds": 60.0,
    ...          "algebraic_seconds": 3e-4}]
    >>> ax = plot_baseline_times(rows, timeout=60.0)
    >>> [ln.get_gid() for ln in ax.lines]
    ['lagrange', 'lagrange timeout', 'algebraic', 'timeout']
    """
    rows = _rows(rows)
    ax = axes2d(ax, figsize=(9.5, 5.0))
    ok = [(r["poses"], r["lagrange_seconds"]) for r in rows if r["status"] == "ok"]
    late = [(r["poses"], r["lagrange_seconds"]) for r in rows if r["status"] != "ok"]
    alg = [(r["poses"], max(r["algebraic_seconds"], 1e-6)) for r in rows]
    (ln,) = ax.plot(
        *zip(*ok, strict=True),
        "o-",
        color="C3",
        label="Lagrange (this package's reading of Hassan and Notash, 2004b)",
    )
    ln.set_gid("lagrange")
    if late:
        (ln,) = ax.plot(*zip(*late, strict=True), "x", color="C3", ms=9, label="no answer")
        ln.set_gid("lagrange timeout")
    (ln,) = ax.plot(*zip(*alg, strict=True), "s-", color="C0", label="algebraic, eqs. (13)-(20)")
    ln.set_gid("algebraic")
    if timeout is not None:
        ln = ax.axhline(timeout, ls="--", color="0.5", lw=1, label=f"time limit {timeout:g} s")
        ln.set_gid("timeout")
    ax.set_yscale("log")
    ax.set_xlabel("task poses c_t (two failure cases each)")
    ax.set_ylabel("wall time [s]")
    ax.set_xticks(sorted({r["poses"] for r in rows}))
    ax.legend(fontsize=10)
    return ax
