r"""Axes, twists and ratios drawn in 3-D: the unit sphere of backup-axis directions.

A backup axis is a unit vector ``a`` and stands for both senses ``+-a``; every direction is a
point of the unit sphere. These helpers draw what the book's notebooks discuss:

* :func:`plot_twist_axis` and :func:`plot_branch_axes`: revolute twist columns (eqs. 1, 5) drawn
  as the lines they are, with the point on each line recovered from the moment part by
  :func:`twist_axis`;
* :func:`plot_ratio_on_sphere` and :func:`plot_ratio_map`: the ratio of eq. (12),
  ``f(a) = |B a| / d``, as a heat map over all unit directions, with its maximum at the axis of
  eq. (11), ``a* = +-B / |B|``;
* :func:`plot_axes_on_sphere` and :func:`plot_axis_sets`: the axis sets of eqs. (13)-(18) (``S``,
  the weighted ``S_w``, ``u1(S_w)``, the realigned vectors and ``s_opt``) for a
  :class:`~ftjam.combination.CombineResult`; :func:`plot_case_ratios` the ratios before and after
  the combination (eqs. 14 and 19).

Every ``plot_*`` takes ``ax=None``: it creates its figure and axes when none is given (a 3-D axes
via ``fig.add_subplot(projection="3d")`` where it draws in space), reuses the one given
otherwise, and returns the Axes it drew on. Matplotlib is imported inside the functions, and no
helper calls ``plt.show()``. Each drawn group of artists carries a ``gid`` (``"unit_sphere"``,
``"ratio"``, ``"optimum"``, ``"S"``, ``"S_w"``, ``"u1"``, ``"S_aligned"``, ``"s_opt"``, ...) so
that a figure can be inspected programmatically.

The plots live in four private rooms of this package, re-exported here: ``_unit`` (the sphere
and axes on it), ``_maps`` (the ratio of eq. 12), ``_axis_sets`` (a combination's axis sets and
ratios) and ``_twists`` (twist columns as lines). The geometry they draw lives below plotting
and is re-exported here too: the line of a twist column in :mod:`ftjam.screws`
(:func:`~ftjam.screws.twist_axis`), longitude and latitude in :mod:`ftjam.directions`
(:func:`~ftjam.directions.direction_angles`, :func:`~ftjam.directions.sphere_directions`).
"""

from ...directions import direction_angles, sphere_directions
from ...screws import twist_axis
from ._axis_sets import plot_axis_sets, plot_case_ratios
from ._maps import plot_ratio_map, plot_ratio_on_sphere
from ._twists import plot_branch_axes, plot_twist_axis
from ._unit import CASE_COLORS, plot_axes_on_sphere, plot_unit_sphere  # noqa: F401 (its page)

__all__ = [
    "twist_axis",
    "direction_angles",
    "sphere_directions",
    "plot_unit_sphere",
    "plot_axes_on_sphere",
    "plot_ratio_on_sphere",
    "plot_ratio_map",
    "plot_axis_sets",
    "plot_case_ratios",
    "plot_twist_axis",
    "plot_branch_axes",
]

# Bound here with its doc comment, which the book's page of ftjam.plotting.sphere reads from
# this file (the colours are defined in ftjam.plotting.sphere._unit).
