"""The package's layout: the modules import each other one way, with no import cycle.

Every import of every module of ``ftjam/`` is read from its source (``ast``), at the top of the
module and deferred inside functions alike. The graph of imports between ftjam modules has no
cycle, deferred imports included.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "ftjam"


def _module_name(path):
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


MODULES = {_module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def _imports(name, path):
    """``{target: deferred}`` for the ftjam modules that module ``name`` imports.

    ``deferred`` is True when every import of that target is inside a function or a class.
    """
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    top = {id(node) for node in tree.body}
    found = {}
    for node in ast.walk(tree):
        targets = []
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            for alias in node.names:
                sub = f"{module}.{alias.name}"
                targets.append(sub if sub in MODULES else module)
        elif isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        for target in targets:
            if target in MODULES and target != name:
                deferred = id(node) not in top
                found[target] = found.get(target, True) and deferred
    return found


GRAPH = {name: _imports(name, path) for name, path in MODULES.items()}


def _cycle(edges):
    """One cycle of the directed graph ``{node: set of nodes}`` as a list, or None."""
    state = {}

    def visit(node, stack):
        state[node] = "open"
        stack.append(node)
        for nxt in sorted(edges.get(node, ())):
            if state.get(nxt) == "open":
                return stack[stack.index(nxt) :] + [nxt]
            if nxt not in state:
                found = visit(nxt, stack)
                if found:
                    return found
        state[node] = "done"
        stack.pop()
        return None

    for node in sorted(edges):
        if node not in state:
            found = visit(node, [])
            if found:
                return found
    return None


def test_the_graph_reads_the_known_imports():
    assert GRAPH["ftjam.model"]["ftjam.kinematics"] is False  # at the top of the module
    assert GRAPH["ftjam.kinematics"]["ftjam.backups"] is False
    assert "ftjam.plotting.interactive" in GRAPH["ftjam.widgets"]
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set()}) is None


def test_no_import_cycle_at_the_top_of_the_modules():
    edges = {a: {b for b, deferred in t.items() if not deferred} for a, t in GRAPH.items()}
    assert _cycle(edges) is None


def test_no_import_cycle_even_through_deferred_imports():
    """Imports inside functions count too: no module reaches back up the flow, even lazily."""
    assert _cycle({a: set(t) for a, t in GRAPH.items()}) is None


def test_the_old_import_paths_still_work():
    import ftjam
    import ftjam.backups
    import ftjam.catalogue
    import ftjam.description
    import ftjam.model

    assert ftjam.model.BackupLocation is ftjam.backups.BackupLocation
    assert ftjam.BackupLocation is ftjam.backups.BackupLocation
    assert ftjam.load_manipulator is ftjam.catalogue.load_manipulator
    # the loaders' old place says where they went (a description imports no model)
    with pytest.raises(AttributeError, match=r"moved to ftjam\.catalogue\.load_manipulator"):
        _ = ftjam.description.load_manipulator
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        _ = ftjam.description.nothing


#: The rooms of the package in the order of the flow (ARCHITECTURE.md), lowest first; rooms of
#: one group do not import each other's group-mates above them either (the cycle test). A room
#: imports only from rooms of earlier groups.
FLOW = (
    ("checks", "workers"),
    ("screws", "directions", "regions"),
    ("jacobians", "description", "backups"),
    ("failure", "kinematics"),
    ("catalogue", "model", "maxmin"),
    ("poses", "combination"),
    ("study", "planar", "interactive", "reproduction"),
    ("equations", "symbolic"),
    ("methods",),
    ("link_cases", "recovery", "verify"),
    ("design",),
    ("plotting",),
    ("widgets", "bench", "exercises"),
    ("cli",),
    ("__main__",),
)


def _room(module):
    """``ftjam.combination._combine`` -> ``combination``; ``ftjam`` itself -> ``""``."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def test_every_room_is_in_the_flow_once():
    rooms = [room for group in FLOW for room in group]
    assert len(rooms) == len(set(rooms))
    # ``manipulators`` is package data (the catalogue's descriptions), no code
    assert {_room(m) for m in MODULES} - {"", "manipulators"} == set(rooms)


def test_no_room_imports_from_a_room_later_in_the_flow():
    """Deferred imports included: the data flows one way, description -> model -> poses ->
    failure cases -> combination -> study -> commands and figures."""
    rank = {room: k for k, group in enumerate(FLOW) for room in group}
    rank[""] = len(FLOW)  # the package's __init__ re-exports everything
    rank["manipulators"] = -1
    upward = [
        f"{a} -> {b}"
        for a, targets in GRAPH.items()
        for b in targets
        if _room(a) != _room(b) and rank[_room(b)] >= rank[_room(a)]
    ]
    assert not upward, "imports against the flow: " + ", ".join(sorted(upward))
