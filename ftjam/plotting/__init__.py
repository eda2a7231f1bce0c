"""Plotting helpers: every ``plot_*(..., ax=None)`` returns the Axes it drew on.

Each helper creates its figure and axes when none is given, imports matplotlib lazily and never
calls ``plt.show()``.
"""

__all__ = []
