"""Plotting helpers: every ``plot_*(..., ax=None)`` returns the Axes it drew on.

Each helper creates its figure and axes when none is given, imports matplotlib lazily and never
calls ``plt.show()``.
"""

from .manipulator import plot_manipulator, wrench_line
from .sphere import (
    direction_angles,
    plot_axes_on_sphere,
    plot_axis_sets,
    plot_branch_axes,
    plot_case_ratios,
    plot_ratio_map,
    plot_ratio_on_sphere,
    plot_twist_axis,
    plot_unit_sphere,
    sphere_directions,
    twist_axis,
)

__all__ = [
    "plot_manipulator",
    "wrench_line",
    "direction_angles",
    "plot_axes_on_sphere",
    "plot_axis_sets",
    "plot_branch_axes",
    "plot_case_ratios",
    "plot_ratio_map",
    "plot_ratio_on_sphere",
    "plot_twist_axis",
    "plot_unit_sphere",
    "sphere_directions",
    "twist_axis",
]
