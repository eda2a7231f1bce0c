"""The Axes that every ``plot_*`` helper draws on: created when none is given, checked if given.

matplotlib is imported only when a figure has to be made.
"""

from __future__ import annotations


def axes3d(ax, figsize=(5.5, 5.0)):
    """Return ``ax``, or a new 3-D Axes of a new figure; raise ``ValueError`` for a 2-D one."""
    if ax is None:
        import matplotlib.pyplot as plt

        fig = plt.figure(figsize=figsize)
        return fig.add_subplot(projection="3d")
    if getattr(ax, "name", None) != "3d":
        raise ValueError(
            "ax must be a 3-D Axes (fig.add_subplot(projection='3d')), got "
            f"{type(ax).__name__} with projection {getattr(ax, 'name', None)!r}"
        )
    return ax


def axes2d(ax, figsize=(7.0, 3.8)):
    """Return ``ax``, or a new 2-D Axes of a new figure; raise ``ValueError`` for a 3-D one."""
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=figsize)
        return ax
    if getattr(ax, "name", None) != "rectilinear":
        raise ValueError(
            f"ax must be a 2-D Axes, got {type(ax).__name__} with projection "
            f"{getattr(ax, 'name', None)!r}"
        )
    return ax
