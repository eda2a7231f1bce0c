"""Every public function of ftjam documents its parameters (numpydoc ``Parameters`` section)."""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import pkgutil
import re

import pytest

import ftjam


def _modules():
    yield ftjam
    for info in pkgutil.walk_packages(ftjam.__path__, prefix="ftjam."):
        if info.name.rsplit(".", 1)[-1].startswith("_"):
            continue
        yield importlib.import_module(info.name)


def public_callables():
    """``(qualified name, function)`` for each public function and method of the package.

    Public: named in the module's ``__all__`` (or, without one, not starting with ``_``) and
    defined in ftjam; for a public class, its public methods and its constructor (documented in
    the class docstring, numpydoc's convention).
    """
    seen = {}
    for module in _modules():
        names = getattr(module, "__all__", None)
        if names is None:
            names = [n for n in vars(module) if not n.startswith("_")]
        for name in names:
            obj = getattr(module, name)
            if not getattr(obj, "__module__", "").startswith("ftjam"):
                continue
            if inspect.isfunction(obj):
                seen.setdefault(f"{obj.__module__}.{obj.__qualname__}", obj)
            elif inspect.isclass(obj):
                seen.setdefault(f"{obj.__module__}.{obj.__qualname__}", obj)
                for attr, member in vars(obj).items():
                    if attr.startswith("_") or not inspect.isfunction(member):
                        continue
                    seen.setdefault(f"{obj.__module__}.{obj.__qualname__}.{attr}", member)
    return sorted(seen.items())


def _parameters(obj):
    """The parameters a caller passes (not ``self``, ``cls``, ``*args``, ``**kwargs``)."""
    target = obj.__init__ if inspect.isclass(obj) else obj
    if inspect.isclass(obj) and target is object.__init__:
        return []
    try:
        sig = inspect.signature(target)
    except (TypeError, ValueError):
        return []
    skip = {"self", "cls"}
    kinds = (inspect.Parameter.VAR_POSITIONAL, inspect.Parameter.VAR_KEYWORD)
    return [p.name for p in sig.parameters.values() if p.name not in skip and p.kind not in kinds]


def _section(title):
    return re.compile(rf"^{title}\n-{{{len(title)}}}\n(.*?)(?=\n[A-Z][a-z]+\n-+\n|\Z)", re.S | re.M)


_PARAMETERS, _ATTRIBUTES = _section("Parameters"), _section("Attributes")


def documented_parameters(obj):
    """Names listed in the ``Parameters`` section of the docstring, or None without one.

    For a dataclass, whose constructor takes its fields, the ``Attributes`` section counts too.
    """
    doc = inspect.getdoc(obj) or ""
    sections = [_PARAMETERS]
    if inspect.isclass(obj) and dataclasses.is_dataclass(obj):
        sections.append(_ATTRIBUTES)
    found = [m.group(1) for pattern in sections for m in [pattern.search(doc)] if m]
    if not found:
        return None
    names = set()
    for line in "\n".join(found).splitlines():
        if line and not line[0].isspace():
            head = line.split(" : ")[0]
            names |= {n.strip().lstrip("*") for n in head.split(",")}
    return names


CALLABLES = public_callables()
#: The callables that take parameters: each must document them.
WITH_PARAMETERS = [(name, obj) for name, obj in CALLABLES if _parameters(obj)]


def test_the_walk_finds_the_public_api():
    names = dict(CALLABLES)
    assert len(CALLABLES) > 100
    # keyed by the module that defines each object (a package's private room, for a package)
    import ftjam.cli
    import ftjam.combination
    import ftjam.study

    found = {id(obj) for obj in names.values()}
    for expected in (ftjam.combination.combine, ftjam.cli.main, ftjam.study.run_study):
        assert id(expected) in found, expected.__qualname__


@pytest.mark.parametrize("name, obj", WITH_PARAMETERS, ids=[n for n, _ in WITH_PARAMETERS])
def test_every_parameter_is_documented(name, obj):
    params = _parameters(obj)
    documented = documented_parameters(obj)
    assert documented is not None, f"{name}{inspect.signature(obj)} has no Parameters section"
    missing = [p for p in params if p not in documented]
    assert not missing, f"{name}: parameters {missing} are not in its Parameters section"


def test_the_section_parser_reads_numpydoc():
    def f(a, b, c=1):
        """Summary.

        Parameters
        ----------
        a, b : float
            Two numbers.
        c : int, optional

        Returns
        -------
        float
        """

    assert documented_parameters(f) == {"a", "b", "c"}
    assert documented_parameters(lambda x: x) is None
