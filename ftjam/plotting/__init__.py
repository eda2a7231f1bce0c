"""Plotting helpers: every ``plot_*(..., ax=None)`` returns the Axes it drew on.

Each helper creates its figure and axes when none is given, imports matplotlib lazily and never
calls ``plt.show()``.
"""

from .animation import (
    animate_jam,
    animation_html,
    frame_indices,
    jam_animation_html,
    plot_jam_frame,
    plot_jam_pose,
    plot_jam_series,
    plot_jam_strip,
)
from .baseline import baseline_alt_text, plot_baseline_times
from .design import plot_location_search
from .drawing import plot_branch_side_view, plot_jam_cartoon, plot_labelled_manipulator
from .flowchart import METHOD_STEPS, plot_flowchart
from .fragility import FragilitySweep, fragility_sweep, plot_fragility_sweep
from .geometry import force_line_arms, plot_moment_arm
from .hemisphere import (
    fold_to_upper,
    lambert_project,
    lambert_unproject,
    log_weight_field,
    plot_axis_hemisphere,
    plot_hemisphere_axes,
    plot_hemisphere_field,
    plot_hemisphere_frame,
)
from .interactive import (
    hemisphere_direction,
    hemisphere_point,
    plot_hemisphere_ratio,
    plot_interactive_state,
)
from .manipulator import plot_manipulator, wrench_line
from .planar import plot_planar_ratio_map, plot_planar_robot
from .realignment import plot_realignment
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
from .study import (
    binned_ratio_map,
    plot_binned_ratio_map,
    plot_location_ranking,
    plot_method_comparison,
    plot_scaling,
    plot_workspace_ratio_map,
    scaling_alt_text,
)
from .style import BOOK_STYLE, use_book_style

__all__ = [
    "animate_jam",
    "animation_html",
    "frame_indices",
    "jam_animation_html",
    "plot_jam_frame",
    "plot_jam_pose",
    "plot_jam_series",
    "plot_jam_strip",
    "binned_ratio_map",
    "plot_binned_ratio_map",
    "BOOK_STYLE",
    "use_book_style",
    "plot_labelled_manipulator",
    "plot_branch_side_view",
    "plot_jam_cartoon",
    "METHOD_STEPS",
    "plot_flowchart",
    "FragilitySweep",
    "fragility_sweep",
    "plot_fragility_sweep",
    "force_line_arms",
    "plot_moment_arm",
    "fold_to_upper",
    "lambert_project",
    "lambert_unproject",
    "log_weight_field",
    "plot_axis_hemisphere",
    "plot_hemisphere_axes",
    "plot_hemisphere_field",
    "plot_hemisphere_frame",
    "plot_realignment",
    "plot_baseline_times",
    "baseline_alt_text",
    "hemisphere_direction",
    "hemisphere_point",
    "plot_hemisphere_ratio",
    "plot_interactive_state",
    "plot_location_ranking",
    "plot_location_search",
    "plot_method_comparison",
    "plot_scaling",
    "scaling_alt_text",
    "plot_workspace_ratio_map",
    "plot_manipulator",
    "plot_planar_ratio_map",
    "plot_planar_robot",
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
