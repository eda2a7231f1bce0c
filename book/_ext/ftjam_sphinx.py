"""Sphinx helpers for the ftjam book, loaded through ``sphinx.local_extensions`` in _config.yml.

Two small fixes for building the API pages with ``-n`` (every reference must resolve):

* **Public aliases.** ``ftjam`` re-exports its functions (``ftjam.combine`` is
  ``ftjam.combination.combine``, ``ftjam.plotting.plot_axis_sets`` lives in
  ``ftjam.plotting.sphere``). The API pages document each object once, in its home module. A
  reference to a public alias is resolved to the documented object it is bound to, and so is a
  short name in a docstring that its module imports (``MethodResult.to_dict`` in a module that
  imports ``MethodResult``). A name that is bound to nothing documented still fails the build.
* **Doc comments of constants a package re-exports.** A package of private rooms
  (``ftjam.combination`` re-exports ``PRUNE_MARGIN`` from ``ftjam.combination._pruning``) is
  documented by its own page; autodoc reads a constant's ``#:`` comment only from the
  package's ``__init__``. The analyzer of a package also takes the doc comments of the
  constants it binds from its private rooms, so each constant is documented once, where it
  is written.
* **Doc comments of module constants.** Napoleon reads the first line of an attribute's doc
  comment as ``type: description`` when it contains a colon, so ``#: The pose of Section 4:
  ...`` would render with the type "The pose of Section 4". The package's constants carry no
  inline types, so their doc comments are kept as written (napoleon's rewrite is undone).

And one switch for the classroom:

* **A build without solutions.** With the environment variable ``FTJAM_HIDE_SOLUTIONS=1``
  (``make book-nosolutions``) every solution of sphinx-exercise is left out of the pages, the
  gated ones (``solution-start`` ... ``solution-end``, whose code cells and outputs belong to
  the solution) included. sphinx-exercise's own ``hide_solutions`` drops only the
  ``solution-start`` marker and would leave the gated cells in the page; this transform runs
  after sphinx-exercise has merged each gated solution into one node and removes that node.
  The exercises' check cells (tagged ``exercise-check``) are not part of a solution and stay.
* **Check cells in print.** The style sheet ``static/ftjam-print.css`` hides the output of a
  check cell in print media, so the PDF (``scripts/build_pdf.py``) shows the call only.
"""

from __future__ import annotations

import importlib
import os
import pkgutil
from pathlib import Path

from sphinx.pycode import ModuleAnalyzer
from sphinx.transforms import SphinxTransform

__all__ = ["setup"]


def _lookup(name):
    """The Python object a dotted name ``ftjam....`` is bound to, or None."""
    parts = name.split(".")
    for cut in range(len(parts) - 1, 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:cut]))
        except ImportError:
            continue
        for attr in parts[cut:]:
            obj = getattr(obj, attr, None)
            if obj is None:
                return None
        return obj
    return None


def _resolve_public_alias(app, env, node, contnode):
    if node.get("refdomain") != "py":
        return None
    target = node.get("reftarget", "").lstrip(".~")
    if not target.startswith("ftjam."):
        # A name used inside a docstring of an ftjam module means what that module binds it to.
        module = node.get("py:module") or ""
        if not module.startswith("ftjam."):
            return None
        target = f"{module}.{target}"
    obj = _lookup(target)
    if obj is None:
        return None
    domain = env.get_domain("py")
    attr = target.rsplit(".", 1)[1]
    homes = [
        name
        for name in domain.objects
        if name != target
        and name.startswith("ftjam.")
        and name.rsplit(".", 1)[1] == attr
        and _lookup(name) is obj
    ]
    if len(homes) != 1:
        return None
    new = node.deepcopy()
    new["reftarget"] = homes[0]
    return domain.resolve_xref(
        env, node["refdoc"], app.builder, node["reftype"], homes[0], new, contnode
    )


def _take_room_docs(analyzer):
    """Add to a package's analyzer the doc comments of its re-exported constants' rooms."""
    name = analyzer.modname
    if not name.startswith("ftjam"):
        return
    try:
        module = importlib.import_module(name)
    except ImportError:
        return
    path = getattr(module, "__path__", None)
    if not path:
        return
    exported = set(vars(module))  # the names the package binds, re-exports included
    for info in pkgutil.iter_modules(path):
        if not info.name.startswith("_"):
            continue
        room = ModuleAnalyzer.for_module(f"{name}.{info.name}")
        room.analyze()
        for (namespace, attr), lines in room.attr_docs.items():
            if namespace == "" and attr in exported:
                analyzer.attr_docs.setdefault(("", attr), lines)


_ANALYZE = ModuleAnalyzer.analyze


def _analyze(self):
    done = self._analyzed
    _ANALYZE(self)
    if not done:
        _take_room_docs(self)


#: Doc comments of module constants, as written, keyed by the constant's full name.
_ORIGINAL = {}


def _keep_constant_doc(app, what, name, obj, options, lines):
    if what in ("data", "attribute") and name.startswith("ftjam."):
        _ORIGINAL[name] = list(lines)


def _restore_constant_doc(app, what, name, obj, options, lines):
    original = _ORIGINAL.pop(name, None)
    if original is not None:
        lines[:] = original


#: The environment variable that switches the solutions off ("1", "true" or "yes").
HIDE_SOLUTIONS_ENV = "FTJAM_HIDE_SOLUTIONS"


def _hide_solutions_from_env(app, config):
    value = os.environ.get(HIDE_SOLUTIONS_ENV, "").strip().lower()
    config.ftjam_hide_solutions = value in ("1", "true", "yes")


class RemoveSolutions(SphinxTransform):
    """Remove every sphinx-exercise solution node when ``ftjam_hide_solutions`` is set."""

    # sphinx-exercise merges gated solutions at priority 10.
    default_priority = 20

    def apply(self):
        if not self.config.ftjam_hide_solutions:
            return
        from sphinx_exercise.nodes import solution_node

        for node in list(self.document.findall(solution_node)):
            node.parent.remove(node)


#: Environment variables removed before the build starts any kernel. With ``MPLBACKEND`` set
#: (``MPLBACKEND=Agg`` in many CI images and dotfiles) the chapters' kernels would not draw with
#: the inline backend, their figures would produce no output and every ``fig-...`` label would be
#: undefined: the book must not depend on the caller's environment.
KERNEL_ENV_REMOVED = ("MPLBACKEND",)


#: The style sheet of the book's print media (in ``static/`` beside this file).
PRINT_CSS = "ftjam-print.css"


def _add_static_path(app, config):
    static = Path(__file__).parent / "static"
    if static.is_dir():  # a copy of this file alone (a test's small book) has no style sheet
        config.html_static_path = [*config.html_static_path, str(static)]


def setup(app):
    ModuleAnalyzer.analyze = _analyze  # packages read their rooms' doc comments (see above)
    for name in KERNEL_ENV_REMOVED:
        os.environ.pop(name, None)  # the kernels the build starts inherit this environment
    app.add_config_value("ftjam_hide_solutions", False, "env")
    app.connect("config-inited", _hide_solutions_from_env)
    app.connect("config-inited", _add_static_path)
    app.add_css_file(PRINT_CSS)
    app.add_transform(RemoveSolutions)
    app.connect("missing-reference", _resolve_public_alias)
    # Napoleon listens with the default priority 500: keep the text before, restore it after.
    app.connect("autodoc-process-docstring", _keep_constant_doc, priority=100)
    app.connect("autodoc-process-docstring", _restore_constant_doc, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
