"""The package's import graph: no import cycles, and the physics layers stay below the model.

The graph is built from the source with :mod:`ast`: every ``import`` and ``from ... import``
statement anywhere in a file (inside functions too: a deferred import is still a
dependency), relative imports resolved against the file's package, and
``from pkg import name`` taken as the submodule ``pkg.name`` when that is a module of the
package, otherwise as ``pkg``.  Cycles are the strongly connected components of more than
one module (Tarjan's algorithm, iterative).

Layering (``model/`` loads turbines and assembles the plant; ``dynamics/``, ``external/``
and ``devices/`` compute): the physics modules neither load a turbine nor compute an
operating point, and import nothing of ``wtsim.model``.
"""
from __future__ import annotations

import ast
import re
from collections import deque
from pathlib import Path

from conftest import REPO

SRC = REPO / "src"
PHYSICS = ("dynamics", "external", "devices")


def modules(src: Path, package: str = "wtsim") -> dict[str, Path]:
    """Dotted module name -> file, for every ``.py`` file of ``package`` under ``src``."""
    out = {}
    for path in sorted((src / package).rglob("*.py")):
        parts = list(path.relative_to(src).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


def imports(module: str, path: Path, known: dict[str, Path]) -> dict[str, int]:
    """The modules of ``known`` that ``module`` imports: name -> line of the first import."""
    own_package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found: dict[str, int] = {}

    def add(name: str, line: int) -> None:
        while name and name not in known:          # a name inside a module: the module
            name = name.rpartition(".")[0]
        if name and name != module:
            found.setdefault(name, line)

    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            for alias in node.names:
                add(alias.name, node.lineno)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                parts = own_package.split(".")
                parts = parts[:len(parts) - node.level + 1]
                base = ".".join(parts + ([node.module] if node.module else []))
            else:
                base = node.module or ""
            for alias in node.names:
                sub = f"{base}.{alias.name}"
                add(sub if sub in known else base, node.lineno)
    return found


def import_graph(src: Path, package: str = "wtsim") -> tuple[dict[str, dict[str, int]], dict[str, Path]]:
    """(module -> {imported module: line}, module -> file) of ``package``."""
    known = modules(src, package)
    return {m: imports(m, p, known) for m, p in known.items()}, known


def strongly_connected(graph: dict[str, dict[str, int]]) -> list[list[str]]:
    """The strongly connected components of more than one node (Tarjan, iterative), sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    comps: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)

    for root in sorted(graph):
        if root in index:
            continue
        visit(root)
        work = [(root, iter(sorted(graph[root])))]
        while work:
            v, edges = work[-1]
            for w in edges:
                if w not in index:
                    visit(w)
                    work.append((w, iter(sorted(graph[w]))))
                    break
                if w in on_stack:
                    low[v] = min(low[v], index[w])
            else:
                work.pop()
                if work:
                    parent = work[-1][0]
                    low[parent] = min(low[parent], low[v])
                if low[v] == index[v]:
                    comp = []
                    while True:
                        w = stack.pop()
                        on_stack.discard(w)
                        comp.append(w)
                        if w == v:
                            break
                    if len(comp) > 1:
                        comps.append(sorted(comp))
    return sorted(comps)


def shortest_cycle(graph: dict[str, dict[str, int]], comp: list[str]) -> list[str]:
    """A shortest cycle through the first module of the component ``comp`` (breadth first)."""
    start, members = comp[0], set(comp)
    came = {start: None}
    queue = deque([start])
    while queue:
        v = queue.popleft()
        for w in sorted(graph[v]):
            if w == start:
                path = [v]
                while came[path[-1]] is not None:
                    path.append(came[path[-1]])
                return [start, *reversed(path[:-1]), start]
            if w in members and w not in came:
                came[w] = v
                queue.append(w)
    return comp


def describe(graph, files, comp: list[str]) -> str:
    """The component's modules and one cycle through them, each import with its file and line."""
    cycle = shortest_cycle(graph, comp)
    steps = [f"{a} -> {b} ({files[a].relative_to(REPO)}:{graph[a][b]})" for a, b in zip(cycle, cycle[1:])]
    return f"{len(comp)} modules {comp}: " + "; ".join(steps)


# --------------------------------------------------------------------------- the package


def test_the_package_has_no_import_cycles():
    graph, files = import_graph(SRC)
    cycles = [describe(graph, files, c) for c in strongly_connected(graph)]
    assert not cycles, "import cycles:\n" + "\n".join(cycles)


def _physics_files():
    return [p for d in PHYSICS for p in sorted((SRC / "wtsim" / d).rglob("*.py"))]


def test_physics_modules_neither_load_turbines_nor_compute_operating_points():
    word = re.compile(r"load_turbine|steady_operating_point")
    hits = [f"{p.relative_to(REPO)}:{i}: {line.strip()}" for p in _physics_files()
            for i, line in enumerate(p.read_text().splitlines(), 1) if word.search(line)]
    assert not hits, "the model layer's job (wtsim.model):\n" + "\n".join(hits)


def test_physics_modules_import_nothing_of_the_model():
    graph, files = import_graph(SRC)
    physics = tuple(f"wtsim.{d}" for d in PHYSICS)
    bad = [f"{files[m].relative_to(REPO)}:{line}: imports {dep}" for m in sorted(graph)
           if m in physics or m.startswith(tuple(f"{d}." for d in physics))
           for dep, line in sorted(graph[m].items()) if dep == "wtsim.model" or dep.startswith("wtsim.model.")]
    assert not bad, "\n".join(bad)


# --------------------------------------------------------------------------- the checker itself


def _write(root: Path, files: dict[str, str]) -> None:
    for name, text in files.items():
        p = root / name
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text)


def test_checker_resolves_deferred_relative_and_submodule_imports(tmp_path):
    _write(tmp_path, {
        "pk/__init__.py": "",
        "pk/a.py": "def f():\n    from . import b\n",                 # deferred, relative, submodule
        "pk/b.py": "from pk.sub.c import thing\n",                      # name inside a module
        "pk/sub/__init__.py": "from .c import thing\n",
        "pk/sub/c.py": "import os\nfrom ..a import f\nthing = 1\n",    # two levels up
        "pk/d.py": "from pk import sub\nfrom pk import missing\n",      # package, unknown name
    })
    graph, _ = import_graph(tmp_path, "pk")
    assert graph["pk.a"] == {"pk.b": 2}
    assert graph["pk.b"] == {"pk.sub.c": 1}
    assert graph["pk.sub"] == {"pk.sub.c": 1}
    assert graph["pk.sub.c"] == {"pk.a": 2}
    assert graph["pk.d"] == {"pk.sub": 1, "pk": 2}
    comps = strongly_connected(graph)
    assert comps == [["pk.a", "pk.b", "pk.sub.c"]]
    assert shortest_cycle(graph, comps[0]) == ["pk.a", "pk.b", "pk.sub.c", "pk.a"]


def test_checker_finds_every_cycle_and_no_false_one(tmp_path):
    _write(tmp_path, {
        "q/__init__.py": "",
        "q/x.py": "import q.y\n",
        "q/y.py": "def g():\n    import q.x\n",
        "q/u.py": "from q import v\n",
        "q/v.py": "from q.w import h\n",
        "q/w.py": "def h():\n    from q.u import z\n",
        "q/leaf.py": "from q import x, u\n",
    })
    graph, _ = import_graph(tmp_path, "q")
    assert strongly_connected(graph) == [["q.u", "q.v", "q.w"], ["q.x", "q.y"]]
    del graph["q.w"]["q.u"]
    assert strongly_connected(graph) == [["q.x", "q.y"]]
