r"""Reproduction of Section 4: every published number recomputed from the model of the example.

The published values of the paper's example are kept in one place, :data:`PUBLISHED`, each with
the sentence of Section 4 it comes from. Everything else is computed: :func:`example_quantities`
builds the manipulator (:mod:`ftjam.model`), solves its inverse kinematics at the example pose,
and runs the core library's public functions (eqs. 7-12 and 13-20) for the two failure cases of
branch 1 with the backup at location A:

* :func:`~ftjam.failure.constraint_wrench` gives ``N(-1J^T)`` and ``N(-3J^T)``;
* :func:`~ftjam.failure.optimal_backup_axis` the two optimum axes (eq. 11);
* :func:`~ftjam.failure.fault_tolerance_ratio` the two ratios (eq. 12), checked against the
  literal determinants of :func:`~ftjam.failure.fault_tolerance_ratio_det`;
* :func:`~ftjam.failure.failure_case` and :func:`~ftjam.combination.combine` the combined axis
  ``s_opt`` (eq. 18) and ``f_opt`` (eq. 19).

Null vectors and axes are compared up to sign, ``s_opt`` up to its overall sign.

Figure 2 of the paper is missing: the model's dimensions are a *reconstruction* that reproduces
the published numbers. :func:`fit_reading` refits its uncertain dimensions to the published
numbers by least squares and reports the residuals; :func:`sensitivity` shows how far each
number moves when one dimension changes by 1 mm.

The example is *degenerate*: each single-case optimum is orthogonal to the other case's row
``B``, so both weights of eq. (16) are zero, ``S_w = 0`` and ``u1`` is undefined.
:func:`~ftjam.combination.combine` keeps the senses the sign rule of
:func:`~ftjam.failure.constraint_wrench` gave, flags the result ``degenerate``, and its
``s_opt`` is the paper's up to overall sign; the mirror axis (one sense flipped) has the same
``f_opt`` (:func:`mirror_axis`).

Command line: ``python -m ftjam reproduce [--json] [--fit]``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .checks import TOL, canonical_sign, tied_with_best
from .combination import combine, optimal_ratios
from .failure import (
    constraint_wrench,
    failure_case,
    fault_tolerance_ratio,
    fault_tolerance_ratio_det,
    optimal_backup_axis,
)
from .model import (
    ACTIVE,
    EXAMPLE_POSE,
    LOCATION_A,
    Geometry,
    example_manipulator,
)
from .screws import moment_matrix

__all__ = [
    "Published",
    "PUBLISHED",
    "align_to_published",
    "TOLERANCE",
    "PRINTED_ROUNDING",
    "FIT_DIMENSIONS",
    "example_quantities",
    "reproduction_table",
    "max_deviation",
    "mirror_axis",
    "FitResult",
    "fit_reading",
    "sensitivity",
    "format_table",
    "format_fit",
    "format_sensitivity",
]

#: Largest deviation from a published value accepted by ``python -m ftjam reproduce``: the
#: published values have three decimals, and the reconstruction of Figure 2 is not exact.
TOLERANCE = 0.0015

#: Largest rounding error of a published value: half a unit of its third decimal.
PRINTED_ROUNDING = 0.0005

#: Dimensions of the reading of Figure 2 that the published numbers do not fix directly and
#: that :func:`fit_reading` adjusts: joint-1 height, upper arm, forearm, spherical-centre offset.
FIT_DIMENSIONS = ("L0", "L1", "forearm", "centre_offset")


@dataclass(frozen=True)
class Published:
    """One published quantity of Section 4.

    Attributes
    ----------
    key : str
        Key of the computed value (as in ``reproduce --json``).
    label : str
        The quantity, in the paper's words.
    value : tuple of float
        The printed numbers.
    up_to_sign : bool
        Whether the paper prints it with ``+-`` (null vectors, axes) or only fixes it up to its
        overall sign (``s_opt``, see the notes on the degenerate example).
    source : str
        Where in the paper it is printed.

    Examples
    --------
    >>> [p.value for p in PUBLISHED if p.key == "f_opt"]
    [(0.915, 1.214)]
    """

    key: str
    label: str
    value: tuple
    up_to_sign: bool
    source: str


#: The published values of Section 4 (the paper's only example), with their sources. These are
#: the only numbers of the reproduction typed in by hand.
PUBLISHED = (
    Published(
        "p_r",
        "p_r, location A (P - A) [m]",
        (0.300, 0.0, 0.416),
        False,
        "Section 4: 'the position vector (p_1)_1, which represents the position of the "
        "reference frame origin of the backup joint in branch 1 with respect to point P on the "
        "mobile platform, expressed in the global frame at the base, is calculated as "
        "(p_1)_1 = [0.300 0 0.416]^T m'",
    ),
    Published(
        "N1",
        "N(-1J^T), joint 1 jammed",
        (0.0, 0.044, 0.0, -0.973, 0.0, 0.225),
        True,
        "Section 4: 'the vectors orthogonal to the column spaces of the two Jacobian matrices "
        "... are N(-1J^T) = +-[0, 0.044, 0, -0.973, 0, 0.225]^T'",
    ),
    Published(
        "N3",
        "N(-3J^T), joint 3 jammed",
        (0.001, 0.0, 0.196, 0.0, -0.981, 0.0),
        True,
        "Section 4: '... and N(-3J^T) = +-[0.001, 0, 0.196, 0, -0.981, 0]^T, respectively'",
    ),
    Published(
        "a1",
        "optimum axis (11), joint 1 jammed",
        (0.0, -1.0, 0.0),
        True,
        "Section 4: 'The optimum axis directions ... can be calculated from equation (11) as: "
        "(-1a_1)_1 = +-[0, -1, 0]^T'",
    ),
    Published(
        "a3",
        "optimum axis (11), joint 3 jammed",
        (0.972, 0.0, -0.234),
        True,
        "Section 4: '... and (-3a_1)_1 = +-[0.972, 0, -0.234]^T, respectively'",
    ),
    Published(
        "f1",
        "ratio (12), joint 1 jammed",
        (1.294,),
        False,
        "Section 4: 'the ratio of manipulability after failure to that before failure "
        "calculated from equation (12) in each of the two failure cases in branch 1, are 1.294 "
        "and 1.716, respectively'",
    ),
    Published(
        "f3",
        "ratio (12), joint 3 jammed",
        (1.716,),
        False,
        "Section 4: same sentence as f1 (the second value)",
    ),
    Published(
        "s_opt",
        "s_opt (18)",
        (-0.688, 0.707, 0.165),
        True,
        "Section 4: 'The optimum backup joint direction for branch 1 for both failure cases is "
        "determined from equation (18) as 1s_opt = [-0.688, 0.707, 0.165]'",
    ),
    Published(
        "f_opt",
        "f_opt (19), joints 1 and 3",
        (0.915, 1.214),
        False,
        "Section 4: '1f_1,opt = 0.915, for failure of joint 1, and 1f_2,opt = 1.214, for "
        "failure of joint 2' (the failed joint is joint 3: only joints 1 and 3 are active)",
    ),
)

_PUBLISHED = {p.key: p for p in PUBLISHED}

#: Keys of ``reproduce --json``.
JSON_KEYS = ("N1", "N3", "a1", "a3", "f1", "f3", "s_opt", "f_opt", "p_r", "degenerate")

#: Relative agreement required between eq. (12) by the branch identity and by determinants: the
#: two differ by rounding in two 6x6 determinants of a well-conditioned J_a.
_DET_RTOL = 1e3 * TOL


# ------------------------------------------------------------------------------------------
# The computation
# ------------------------------------------------------------------------------------------


def example_quantities(model=None, pose=EXAMPLE_POSE, location=LOCATION_A, branch=0):
    """Compute every quantity Section 4 prints, through the core library's public functions.

    Parameters
    ----------
    model : ParallelManipulator, optional
        The manipulator (:func:`~ftjam.model.example_manipulator` if omitted).
    pose : array_like, shape (6,), optional
        The task pose (the example pose if omitted).
    location : BackupLocation, optional
        The backup location (location A if omitted).
    branch : int, optional
        The failed branch, 0-based (the paper's branch 1 if omitted). The design pose ``c_0``
        of eq. (9) is ``pose`` itself (one pose, as in Section 4), so ``R_r`` is the identity
        wherever the backup is.

    Returns
    -------
    dict
        ``p_r``, ``N1``, ``N3``, ``a1``, ``a3``, ``f1``, ``f3``, ``s_opt``, ``f_opt`` (two
        entries: joint 1, joint 3) and ``degenerate``, as float arrays and a bool, plus
        ``f_det`` (eq. 12 by determinants), ``R_r``, ``B``, ``d`` and ``result`` (the
        :class:`~ftjam.combination.CombineResult`).

    Examples
    --------
    >>> q = example_quantities()
    >>> np.round(q["p_r"], 3).tolist(), bool(q["degenerate"])
    ([0.3, 0.0, 0.416], True)
    """
    model = example_manipulator() if model is None else model
    Js = model.branch_jacobians(pose)
    J = Js[branch]
    p_r = location.p_r(model, pose, branch)
    R_r = location.R_r(model, pose, pose, branch)
    out = {"p_r": p_r, "R_r": R_r}
    B, d, f_det = [], [], []
    jammed = ACTIVE[branch]
    for j, tag in zip(jammed, ("1", "3"), strict=True):
        N = constraint_wrench(J, j)
        a = optimal_backup_axis(N, p_r, R_r)
        column = moment_matrix(p_r) @ R_r @ a
        f = fault_tolerance_ratio(J, j, column)
        f_lit = fault_tolerance_ratio_det(list(Js), model.active, branch, j, column)
        if not np.isclose(f, f_lit, rtol=_DET_RTOL, atol=0.0):
            raise ValueError(
                f"eq. (12) for joint {j}: the branch identity gives {f!r} but the determinants "
                f"give {f_lit!r}"
            )
        Bj, dj = failure_case(J, j, p_r, R_r)
        out[f"N{tag}"], out[f"a{tag}"], out[f"f{tag}"] = N, a, f
        B.append(Bj)
        d.append(dj)
        f_det.append(f_lit)
    result = combine(np.array(B), np.array(d))
    out.update(
        s_opt=result.paper_s_opt,  # the paper's eq. (18), unchanged
        f_opt=result.paper_f_opt,
        degenerate=result.degenerate,
        f_det=np.array(f_det),
        B=result.B,
        d=result.d,
        result=result,
    )
    return out


def _as_list(x):
    return [float(v) for v in np.atleast_1d(np.asarray(x, dtype=float))]


def align_to_published(computed, key):
    """A computed quantity in the sense that best matches its published value.

    Vectors that the paper prints up to sign (``Published.up_to_sign``) are compared with
    their sign reversed when that matches better; other quantities are left as they are.

    Parameters
    ----------
    computed : float or array_like
        The computed value of the quantity ``key``.
    key : str
        A key of :data:`PUBLISHED` (``"N1"``, ``"s_opt"``, ...).

    Returns
    -------
    aligned : numpy.ndarray, shape (n,)
    flipped : bool
        Whether the sign was reversed.

    Examples
    --------
    >>> align_to_published([0.688, -0.707, -0.165], "s_opt")
    (array([-0.688,  0.707,  0.165]), True)
    """
    if key not in _PUBLISHED:
        raise ValueError(f"key must name a published quantity, got {key!r}")
    pub = _PUBLISHED[key]
    value = np.array(pub.value)
    comp = np.array(_as_list(computed))
    if comp.shape != value.shape:
        raise ValueError(f"computed must have shape {value.shape} for {key!r}, got {comp.shape}")
    flipped = bool(pub.up_to_sign and np.max(np.abs(-comp - value)) < np.max(np.abs(comp - value)))
    return (-comp if flipped else comp) + 0.0, flipped


def reproduction_table(quantities=None):
    """Compare the computed quantities with :data:`PUBLISHED`, one row per printed number.

    Parameters
    ----------
    quantities : dict, optional
        From :func:`example_quantities` (computed for the example if omitted).

    Returns
    -------
    list of dict
        Rows with ``key``, ``quantity`` (label and component), ``published``, ``computed``
        (in the sense that best matches the published one), ``deviation`` (absolute) and
        ``flipped`` (whether the computed vector was compared with its sign reversed). 28 rows
        for the example.

    Examples
    --------
    >>> rows = reproduction_table()
    >>> len(rows), max(r["deviation"] for r in rows) <= TOLERANCE
    (28, True)
    """
    q = example_quantities() if quantities is None else quantities
    rows = []
    for pub in PUBLISHED:
        value = np.array(pub.value)
        aligned, flipped = align_to_published(q[pub.key], pub.key)
        for k, (v, c) in enumerate(zip(value, aligned, strict=True)):
            name = pub.label if value.size == 1 else f"{pub.label} [{k}]"
            rows.append(
                {
                    "key": pub.key,
                    "quantity": name,
                    "published": float(v),
                    "computed": float(c),
                    "deviation": float(abs(c - v)),
                    "flipped": flipped,
                }
            )
    return rows


def max_deviation(rows):
    """Largest ``deviation`` of a :func:`reproduction_table`.

    Parameters
    ----------
    rows : list of dict
        Rows with a ``deviation`` entry, as :func:`reproduction_table` returns.

    Examples
    --------
    >>> max_deviation([{"deviation": 0.001}, {"deviation": 0.0002}])
    0.001
    """
    return max(r["deviation"] for r in rows)


def mirror_axis(result):
    r"""The mirror image of ``s_opt`` in a two-case degenerate combination, and its ``f_opt``.

    With both weights zero the sense of each single-case axis is a free choice. Flipping the
    sense of the second axis before the sum of eq. (18) gives the mirror axis
    ``(s_1 - s_2) / |s_1 - s_2|``; because ``B_1 . s_2 = B_2 . s_1 = 0`` its ratios
    ``|B_g . s| / d_g`` equal those of ``s_opt``.

    Parameters
    ----------
    result : CombineResult
        A combination of two failure cases.

    Returns
    -------
    s_mirror : numpy.ndarray, shape (3,)
        In the canonical sense of :func:`ftjam.checks.canonical_sign`, like every returned axis.
    f_mirror : numpy.ndarray, shape (2,)

    Examples
    --------
    >>> s, f = mirror_axis(example_quantities()["result"])
    >>> np.round(s, 3).tolist()
    [0.688, 0.707, -0.165]
    """
    if result.K != 2:
        raise ValueError(f"result must combine two failure cases, got K = {result.K}")
    S = result.S_aligned
    total = S[:, 0] - S[:, 1]
    norm = float(np.linalg.norm(total))
    if norm <= TOL:
        raise ValueError("the two axes are equal: the mirror axis is undefined")
    s = canonical_sign(total / norm)
    return s, optimal_ratios(result.B, result.d, s)


# ------------------------------------------------------------------------------------------
# The reconstruction of Figure 2: fit and sensitivity
# ------------------------------------------------------------------------------------------


def _signed_residuals(geometry):
    """Computed minus published for every printed number (vectors aligned up to sign)."""
    rows = reproduction_table(example_quantities(example_manipulator(geometry)))
    return np.array([r["computed"] - r["published"] for r in rows]), rows


@dataclass(frozen=True, eq=False)
class FitResult:
    """Least-squares fit of the uncertain dimensions of the reading of Figure 2.

    Attributes
    ----------
    names : tuple of str
        The fitted dimensions (fields of :class:`~ftjam.model.Geometry`).
    reading : numpy.ndarray
        Their values in the reading.
    fitted : numpy.ndarray
        The least-squares values.
    geometry : Geometry
        The reading with the fitted values.
    quantities : tuple of str
        One label per residual.
    residuals_reading, residuals_fitted : numpy.ndarray, shape (28,)
        Computed minus published at the reading and at the fit.
    success : bool
        Whether the optimizer reports convergence.

    Examples
    --------
    >>> fit = fit_reading()
    >>> fit.names, fit.rms_residual <= fit.max_residual
    (('L0', 'L1', 'forearm', 'centre_offset'), True)
    """

    names: tuple
    reading: np.ndarray
    fitted: np.ndarray
    geometry: Geometry
    quantities: tuple
    residuals_reading: np.ndarray
    residuals_fitted: np.ndarray
    success: bool

    @property
    def max_residual(self):
        """Largest absolute residual at the fit."""
        return float(np.max(np.abs(self.residuals_fitted)))

    @property
    def rms_residual(self):
        """Root-mean-square residual at the fit."""
        return float(np.sqrt(np.mean(self.residuals_fitted**2)))


def fit_reading(geometry=None, names=FIT_DIMENSIONS):
    """Fit dimensions of the reading of Figure 2 to the published numbers by least squares.

    The residuals are the computed minus the published values of all 28 printed numbers
    (vectors aligned up to sign), so a perfect reading leaves only the rounding of the printed
    values (at most :data:`PRINTED_ROUNDING` each).

    Parameters
    ----------
    geometry : Geometry, optional
        The starting reading (:class:`~ftjam.model.Geometry` defaults if omitted).
    names : sequence of str, optional
        The dimensions to fit (:data:`FIT_DIMENSIONS` if omitted).

    Returns
    -------
    FitResult

    Examples
    --------
    >>> fit = fit_reading()
    >>> fit.success, fit.max_residual <= TOLERANCE
    (True, True)
    """
    from scipy.optimize import least_squares

    g0 = Geometry() if geometry is None else geometry
    names = tuple(names)
    for name in names:
        if name not in Geometry.LENGTHS:
            raise ValueError(f"names must be fields of Geometry {Geometry.LENGTHS}, got {name!r}")
    x0 = np.array([getattr(g0, n) for n in names])

    def residuals(x):
        try:
            return _signed_residuals(g0.replace(**dict(zip(names, x, strict=True))))[0]
        except ValueError:
            # an unreachable or singular trial geometry: a large, finite residual
            return np.full(len(_signed_residuals(g0)[0]), 1.0)

    res0, rows = _signed_residuals(g0)
    sol = least_squares(residuals, x0, x_scale=np.maximum(np.abs(x0), 1e-3), xtol=1e-12)
    g_fit = g0.replace(**dict(zip(names, sol.x, strict=True)))
    return FitResult(
        names=names,
        reading=x0,
        fitted=sol.x,
        geometry=g_fit,
        quantities=tuple(r["quantity"] for r in rows),
        residuals_reading=res0,
        residuals_fitted=_signed_residuals(g_fit)[0],
        success=bool(sol.success),
    )


def sensitivity(geometry=None, step=0.001, names=Geometry.LENGTHS):
    """How far the reproduced numbers move when one dimension changes by ``step`` (1 mm).

    Parameters
    ----------
    geometry : Geometry, optional
        The reading (:class:`~ftjam.model.Geometry` defaults if omitted).
    step : float, optional
        Change of each dimension, metres.
    names : sequence of str, optional
        The dimensions (all length fields if omitted).

    Returns
    -------
    list of dict
        One row per dimension: ``name``, ``value``, ``max_change`` (largest change of any of
        the 28 numbers), ``most_changed`` (its label), ``max_deviation`` (largest deviation
        from the published values after the change), ``step`` and ``resolution`` (metres:
        the change of this dimension alone that moves its most changed number by
        :data:`PRINTED_ROUNDING`, ``PRINTED_ROUNDING * abs(step) / max_change``; a smaller change
        hides in the rounding).

    Examples
    --------
    >>> rows = sensitivity(names=("forearm",))
    >>> rows[0]["name"], rows[0]["max_change"] > 0
    ('forearm', True)
    """
    g0 = Geometry() if geometry is None else geometry
    base, rows0 = _signed_residuals(g0)
    out = []
    for name in names:
        if name not in Geometry.LENGTHS:
            raise ValueError(f"names must be fields of Geometry {Geometry.LENGTHS}, got {name!r}")
        res, _ = _signed_residuals(g0.replace(**{name: getattr(g0, name) + step}))
        change = np.abs(res - base)
        # the tie rule: changes equal within the tolerance (mirror-symmetric components) count
        # as tied and the first is named, whatever rounding noise says
        k = int(np.argmax(tied_with_best(change)))
        out.append(
            {
                "name": name,
                "value": float(getattr(g0, name)),
                "max_change": float(change[k]),
                "most_changed": rows0[k]["quantity"],
                "max_deviation": float(np.max(np.abs(res))),
                "step": float(step),
                "resolution": PRINTED_ROUNDING * abs(step) / float(change[k]),
            }
        )
    return out


# ------------------------------------------------------------------------------------------
# Text output and the command
# ------------------------------------------------------------------------------------------


def _fmt(x, digits=4):
    return f"{round(float(x), digits) + 0.0:.{digits}f}"


def format_table(rows):
    """The reproduction table as text: quantity, published, computed, deviation.

    Parameters
    ----------
    rows : list of dict
        The rows of :func:`reproduction_table`.

    Examples
    --------
    >>> print(format_table(reproduction_table()[:1]))
    quantity                         published   computed  deviation
    ----------------------------------------------------------------
    p_r, location A (P - A) [m] [0]      0.300     0.3000     0.0000
    """
    width = max(len(r["quantity"]) for r in rows)
    lines = [
        f"{'quantity':<{width}}  {'published':>9}  {'computed':>9}  {'deviation':>9}",
        "-" * (width + 33),
    ]
    for r in rows:
        mark = "  (sign reversed)" if r["flipped"] and r["quantity"].endswith("[0]") else ""
        lines.append(
            f"{r['quantity']:<{width}}  {_fmt(r['published'], 3):>9}  {_fmt(r['computed']):>9}"
            f"  {_fmt(r['deviation']):>9}{mark}"
        )
    return "\n".join(lines)


def format_fit(fit):
    """The fit of :func:`fit_reading` as text: the dimensions, then the residuals.

    Parameters
    ----------
    fit : FitResult
        The result of :func:`fit_reading`.

    Examples
    --------
    >>> print(format_fit(fit_reading()).splitlines()[0])
    dimension         reading     fitted  change [mm]
    """
    lines = [f"{'dimension':<14}  {'reading':>9}  {'fitted':>9}  {'change [mm]':>11}"]
    for n, a, b in zip(fit.names, fit.reading, fit.fitted, strict=True):
        lines.append(f"{n:<14}  {_fmt(a):>9}  {_fmt(b):>9}  {_fmt(1e3 * (b - a), 2):>11}")
    width = max(len(q) for q in fit.quantities)
    lines += ["", f"{'residual (computed - published)':<{width}}  {'reading':>9}  {'fitted':>9}"]
    for q, a, b in zip(fit.quantities, fit.residuals_reading, fit.residuals_fitted, strict=True):
        lines.append(f"{q:<{width}}  {_fmt(a):>9}  {_fmt(b):>9}")
    lines.append(
        f"max |residual|: reading {_fmt(float(np.max(np.abs(fit.residuals_reading))))}, "
        f"fitted {_fmt(fit.max_residual)}; rms fitted {_fmt(fit.rms_residual)}"
    )
    return "\n".join(lines)


def format_sensitivity(rows):
    """The table of :func:`sensitivity` as text.

    Parameters
    ----------
    rows : list of dict
        The rows of :func:`sensitivity`.

    Examples
    --------
    >>> print(format_sensitivity(sensitivity(names=("forearm",))))  # doctest: +ELLIPSIS
    dimension  value (m)  largest change  of the printed number  ...
    ...
    forearm       0.2500          0.0068  ratio (12), joint 3 jammed ...
    """
    width = max(len("of the printed number"), *(len(r["most_changed"]) for r in rows))
    head = ("dimension", "value (m)", "largest change", "of the printed number")
    tail = ("largest deviation", "resolution")
    steps = {f"{1e3 * r['step']:g} mm" for r in rows}
    per = f"per {steps.pop()}" if len(steps) == 1 else "per step"
    lines = [
        f"{head[0]:<14} {head[1]:>9}  {head[2]:>14}  {head[3]:<{width}}  {tail[0]:>17}  "
        f"{tail[1]:>10}",
        f"{'':<14} {'':>9}  {per:>14}  {'':<{width}}  {'after the change':>17}  {'(mm)':>10}",
    ]
    for r in rows:
        lines.append(
            f"{r['name']:<14} {_fmt(r['value']):>9}  {_fmt(r['max_change']):>14}  "
            f"{r['most_changed']:<{width}}  {_fmt(r['max_deviation']):>17}  "
            f"{1e3 * r['resolution']:>10.2f}"
        )
    return "\n".join(lines)


def _degenerate_text(q):
    result = q["result"]
    s_m, f_m = mirror_axis(result)
    reasons = "; ".join(result.reasons) if result.reasons else "none"
    return "\n".join(
        [
            f"degenerate combination: {result.degenerate} ({reasons})",
            "  off-diagonal entries of G (eq. 15): "
            f"{_fmt(float(result.G[0, 1]))}, {_fmt(float(result.G[1, 0]))}",
            "  the senses of the single-case axes are kept as the sign rule of N gave them;",
            f"  s_opt = {np.round(result.s_opt, 4).tolist()}, f_opt = "
            f"{np.round(result.f_opt, 4).tolist()}",
            f"  mirror axis {np.round(s_m, 4).tolist()} gives f_opt = {np.round(f_m, 4).tolist()}",
        ]
    )
