r"""The classroom notebook's widgets: sliders and menus wired to the interactive state.

:func:`build_widgets` puts the pose sliders, the jammed joint's and the backup location's
menus and the live view (the figure of :func:`~ftjam.plotting.plot_interactive_state` and the
numbers of :func:`~ftjam.interactive.format_state`) in one ``ipywidgets`` box. The logic behind
them is :mod:`ftjam.interactive`, tested without a browser; ipywidgets and matplotlib's pyplot
are imported only when the widgets are built.
"""

from __future__ import annotations

from .interactive import POSE_NAMES, SLIDER_RANGES, format_state, interactive_state
from .model import ACTIVE, EXAMPLE_POSE, default_backup_locations, example_manipulator
from .plotting.interactive import plot_interactive_state

__all__ = ["build_widgets"]


def build_widgets(model=None, **defaults):
    """Sliders for the pose, menus for the jammed joint and the location, and the live view.

    Each change recomputes :func:`~ftjam.interactive.interactive_state`, redraws
    :func:`~ftjam.plotting.plot_interactive_state` and prints
    :func:`~ftjam.interactive.format_state` in an ``ipywidgets.Output``; an unreachable pose
    prints the reason instead. ipywidgets and matplotlib are imported only here.

    Parameters
    ----------
    model : ParallelManipulator, optional
    **defaults
        Initial values of the controls, by the names of :func:`~ftjam.interactive.interactive_state`
        (``theta_x`` ... ``p_z``, ``joint``, ``location``).

    Returns
    -------
    ipywidgets.VBox
        The controls above the output area; ``.children[-1]`` is the ``Output``.

    Raises
    ------
    ValueError
        If a default is not a control's name.
    """
    import ipywidgets as widgets
    import matplotlib.pyplot as plt

    model = example_manipulator() if model is None else model
    names = (*POSE_NAMES, "joint", "location")
    unknown = sorted(set(defaults) - set(names))
    if unknown:
        raise ValueError(f"unknown control(s) {unknown}; the controls are {list(names)}")
    start = dict(zip(POSE_NAMES, EXAMPLE_POSE, strict=True)) | {"joint": 0, "location": "A"}
    start |= defaults
    controls = {}
    for name in POSE_NAMES:
        lo, hi, step = SLIDER_RANGES[name]
        controls[name] = widgets.FloatSlider(
            value=float(start[name]),
            min=lo,
            max=hi,
            step=step,
            description=name,
            continuous_update=False,
            readout_format=".3f" if name.startswith("p_") else ".0f",
        )
    controls["joint"] = widgets.Dropdown(
        options=[(f"joint {j} (the paper's joint {j + 1})", j) for j in ACTIVE[0]],
        value=start["joint"],
        description="jam",
    )
    controls["location"] = widgets.Dropdown(
        options=[loc.name for loc in default_backup_locations(model.geometry)],
        value=start["location"],
        description="backup",
    )
    out = widgets.Output()

    def update(_change=None):
        # The output area's content is set as a whole (a PNG of the figure and the numbers), so
        # that each change replaces what was shown, with or without a front end attached.
        values = {name: control.value for name, control in controls.items()}
        try:
            state = interactive_state(model=model, **values)
        except ValueError as error:
            out.outputs = (_stream_output(f"not available: {error}\n"),)
            return
        ax = plot_interactive_state(state)
        figure = _png_output(ax.figure)
        plt.close(ax.figure)
        out.outputs = (figure, _stream_output(format_state(state) + "\n"))

    for control in controls.values():
        control.observe(update, names="value")
    update()
    rows = [
        widgets.HBox([controls[n] for n in POSE_NAMES[:3]]),
        widgets.HBox([controls[n] for n in POSE_NAMES[3:]]),
        widgets.HBox([controls["joint"], controls["location"]]),
    ]
    return widgets.VBox([*rows, out])


def _stream_output(text):
    """A Jupyter stream output (standard output) holding ``text``."""
    return {"output_type": "stream", "name": "stdout", "text": text}


def _png_output(figure):
    """A Jupyter display output holding ``figure`` as a PNG."""
    import base64
    import io

    buffer = io.BytesIO()
    figure.savefig(buffer, format="png")
    data = {
        "image/png": base64.b64encode(buffer.getvalue()).decode("ascii"),
        "text/plain": "<the figure of the current state>",
    }
    return {"output_type": "display_data", "data": data, "metadata": {}}
