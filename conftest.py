"""Test configuration loaded by every pytest run from this repository, whatever its arguments.

The notebooks' kernels: nbval (and the book build started by the tests) start Jupyter kernels
that inherit this process's environment. With ``MPLBACKEND`` set (CI images and dotfiles often
set ``MPLBACKEND=Agg``) a kernel would not use the inline backend, its figures would produce no
output and the stored outputs would not match. The kernels must choose their backend themselves,
so the variable is removed here, before any kernel starts. This file sits at the repository's
root, so that ``pytest notebooks/`` alone loads it too (``tests/conftest.py`` holds the test
suite's own settings). Every test and doctest closes the pyplot figures it opened.

The kernels also record the exercises' answers (below), for the tests of the exercise checks.
"""

import atexit
import os
import shutil
import sys
import tempfile

import make_exercise_keys
import pytest

#: Environment variables removed before any kernel starts.
NOTEBOOK_ENV_REMOVED = ("MPLBACKEND",)
for _name in NOTEBOOK_ENV_REMOVED:
    os.environ.pop(_name, None)

#: The marker of every notebook cell that nbval checks (``make test`` runs them with the book's
#: tests, whose exercise checks read the answers their kernels recorded).
NOTEBOOK_MARKER = "notebook"

# The exercises' answers: every kernel this run starts (nbval's) records the cells it ran and
# the solutions' answers in one folder for the run (scripts/make_exercise_keys.py, its
# RECORDER), so that the tests of the exercise checks read the answers of the executions nbval
# has just checked instead of executing the notebooks again. A run started by a test of this
# one (its environment inherited) records into the same folder.
if make_exercise_keys.ANSWER_LOG_ENV not in os.environ:
    _answer_log = tempfile.mkdtemp(prefix="ftjam-answers-")
    atexit.register(shutil.rmtree, _answer_log, ignore_errors=True)
    os.environ.update(make_exercise_keys.recording_environment(_answer_log))


def pytest_collection_modifyitems(config, items):
    """Mark ``notebook`` every cell of a notebook that nbval checks."""
    for item in items:
        if type(item).__module__.startswith("nbval"):
            item.add_marker(NOTEBOOK_MARKER)


@pytest.fixture(autouse=True)
def _close_figures():
    """Close the figures a test or a doctest opened through pyplot, so that the suite never
    holds more than one test's figures (matplotlib warns above 20). A figure a test keeps a
    handle to still works after it is closed; only pyplot forgets it."""
    yield
    pyplot = sys.modules.get("matplotlib.pyplot")
    if pyplot is not None:
        pyplot.close("all")
