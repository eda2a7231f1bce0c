"""Test configuration loaded by every pytest run from this repository, whatever its arguments.

The notebooks' kernels: nbval (and the book build started by the tests) start Jupyter kernels
that inherit this process's environment. With ``MPLBACKEND`` set (CI images and dotfiles often
set ``MPLBACKEND=Agg``) a kernel would not use the inline backend, its figures would produce no
output and the stored outputs would not match. The kernels must choose their backend themselves,
so the variable is removed here, before any kernel starts. This file sits at the repository's
root, so that ``pytest notebooks/`` alone loads it too (``tests/conftest.py`` holds the test
suite's own settings). Every test and doctest closes the pyplot figures it opened.
"""

import os
import sys

import pytest

#: Environment variables removed before any kernel starts.
NOTEBOOK_ENV_REMOVED = ("MPLBACKEND",)
for _name in NOTEBOOK_ENV_REMOVED:
    os.environ.pop(_name, None)


@pytest.fixture(autouse=True)
def _close_figures():
    """Close the figures a test or a doctest opened through pyplot, so that the suite never
    holds more than one test's figures (matplotlib warns above 20). A figure a test keeps a
    handle to still works after it is closed; only pyplot forgets it."""
    yield
    pyplot = sys.modules.get("matplotlib.pyplot")
    if pyplot is not None:
        pyplot.close("all")
