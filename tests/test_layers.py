"""The package's architecture holds (issue 13, docs/architecture.md): layers import only downward, no import
cycle, every import at module top, no private name used across modules, short modules and functions.

Read from the source with ``ast`` (no import of the package): each test lists every offender as
``file:line`` so one run shows all that is left to fix.
"""

from __future__ import annotations

import ast
import sys
from dataclasses import dataclass
from functools import cache
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"
PACKAGE = SRC / "kirigami"

# bottom to top: a module may import from its own layer or the layers below it
LAYERS = ["files", "units", "geometry", "fem", "inputs", "models", "design", "checks", "plots", "pipeline", "cli"]
MAX_MODULE_LINES = 400
MAX_FUNCTION_LINES = 80


@dataclass(frozen=True)
class Import:
    """One import statement's link: ``importer`` -> ``target`` (modules of the package), with the names it takes."""

    importer: str
    target: str
    names: tuple[str, ...]
    line: int
    in_function: bool


def module_name(path: Path) -> str:
    parts = list(path.relative_to(SRC).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


@cache
def modules() -> dict[str, Path]:
    """Every module of the package: dotted name -> file."""
    return {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


@cache
def tree(name: str) -> ast.Module:
    return ast.parse(modules()[name].read_text(), filename=str(modules()[name]))


def where(name: str, line: int) -> str:
    return f"{modules()[name].relative_to(SRC.parent)}:{line}"


def layer(name: str) -> int | None:
    """The layer index of a module (``kirigami.models.cell`` -> models), None for the package itself or an unknown room."""
    parts = name.split(".")
    if len(parts) == 1:
        return None
    room = parts[1]
    return LAYERS.index(room) if room in LAYERS else None


def _absolute(importer: str, node: ast.ImportFrom) -> str:
    """The absolute module an ``ImportFrom`` names (relative imports resolved against ``importer``)."""
    if not node.level:
        return node.module or ""
    package = importer.split(".") if modules()[importer].name == "__init__.py" else importer.split(".")[:-1]
    base = package[: len(package) - node.level + 1]
    return ".".join(base + ([node.module] if node.module else []))


def _function_nodes(module: ast.Module) -> set[int]:
    """ids of the import nodes that sit inside a function body (at any depth)."""
    inside = set()
    for fn in ast.walk(module):
        if isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
            inside |= {id(n) for n in ast.walk(fn) if isinstance(n, (ast.Import, ast.ImportFrom))}
    return inside


@cache
def imports() -> list[Import]:
    """Every import of a package module by a package module (a ``from pkg import sub`` links to ``pkg.sub``)."""
    known, out = modules(), []
    for name in known:
        module = tree(name)
        local = _function_nodes(module)
        for node in ast.walk(module):
            if isinstance(node, ast.Import):
                for a in node.names:
                    if a.name in known:
                        out.append(Import(name, a.name, (), node.lineno, id(node) in local))
            elif isinstance(node, ast.ImportFrom):
                base = _absolute(name, node)
                if base not in known:
                    continue
                plain = tuple(a.name for a in node.names if f"{base}.{a.name}" not in known)
                if plain or base == "kirigami":
                    out.append(Import(name, base, plain, node.lineno, id(node) in local))
                for a in node.names:
                    if f"{base}.{a.name}" in known:
                        out.append(Import(name, f"{base}.{a.name}", (), node.lineno, id(node) in local))
    return out


def cycles() -> list[list[str]]:
    """The strongly connected components of more than one module (or a module importing itself), Tarjan's algorithm."""
    graph: dict[str, set[str]] = {m: set() for m in modules()}
    for i in imports():
        graph[i.importer].add(i.target)
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1 or v in graph[v]:
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def _by_place(offender: str) -> tuple[str, int]:
    """``src/x.py:12: ...`` sorts by file, then line number."""
    path, _, rest = offender.partition(":")
    line = rest.split(":", 1)[0]
    return path, int(line) if line.isdigit() else 0


def report(title: str, offenders: list[str]) -> str:
    """The failure message: how many, then every offender as ``file:line: what``, in file and line order."""
    offenders = sorted(set(offenders), key=_by_place)
    return f"{len(offenders)} {title}:\n  " + "\n  ".join(offenders)


# --------------------------------------------------------------------------- the offenders of each rule


def outside_layers() -> list[str]:
    return [where(m, 1) for m in modules() if m != "kirigami" and layer(m) is None]


def cycle_links() -> list[str]:
    """Each cycle's modules, with the import lines that close it."""
    lines = []
    for component in cycles():
        members = set(component)
        links = [f"{where(i.importer, i.line)} imports {i.target}" for i in imports()
                 if i.importer in members and i.target in members]
        lines.append(" <-> ".join(component) + "\n    " + "\n    ".join(links))
    return lines


def upward_imports() -> list[str]:
    offenders = []
    for i in imports():
        if i.importer == "kirigami":
            continue
        lo, hi = layer(i.importer), layer(i.target)
        if i.target == "kirigami":
            offenders.append(f"{where(i.importer, i.line)}: {i.importer} imports the package's API module kirigami")
        elif lo is not None and hi is not None and hi > lo:
            offenders.append(f"{where(i.importer, i.line)}: {i.importer} ({LAYERS[lo]}) imports {i.target} "
                             f"({LAYERS[hi]}, a layer above)")
    return offenders


def local_imports() -> list[str]:
    offenders = []
    for name in modules():
        module = tree(name)
        local = _function_nodes(module)
        for node in ast.walk(module):
            if id(node) in local:
                what = ", ".join(a.name for a in node.names)
                src = f"from {'.' * getattr(node, 'level', 0)}{getattr(node, 'module', '') or ''} import {what}" \
                    if isinstance(node, ast.ImportFrom) else f"import {what}"
                offenders.append(f"{where(name, node.lineno)}: {src}")
    return offenders


def _private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def private_uses() -> list[str]:
    """``from kirigami.x import _y``, and ``x._y`` on a package module bound to a name by an import."""
    offenders = [f"{where(i.importer, i.line)}: imports {i.target}.{n}"
                 for i in imports() for n in i.names if _private(n)]
    known = modules()
    for name in known:
        aliases = {}  # local name -> package module it is bound to
        for node in ast.walk(tree(name)):
            if isinstance(node, ast.Import):
                aliases.update({a.asname: a.name for a in node.names if a.asname and a.name in known})
            elif isinstance(node, ast.ImportFrom):
                base = _absolute(name, node)
                aliases.update({a.asname or a.name: f"{base}.{a.name}" for a in node.names
                                if f"{base}.{a.name}" in known})
        for node in ast.walk(tree(name)):
            if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id in aliases
                    and _private(node.attr)):
                offenders.append(f"{where(name, node.lineno)}: uses {aliases[node.value.id]}.{node.attr}")
    return offenders


def long_modules() -> list[str]:
    return [f"{where(m, 1)}: {n} lines" for m, p in modules().items()
            if (n := len(p.read_text().splitlines())) > MAX_MODULE_LINES]


def long_functions() -> list[str]:
    offenders = []
    for name in modules():
        for node in ast.walk(tree(name)):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                n = node.end_lineno - node.lineno + 1
                if n > MAX_FUNCTION_LINES:
                    offenders.append(f"{where(name, node.lineno)}: {node.name} has {n} lines")
    return offenders


# --------------------------------------------------------------------------- the rules


def test_every_module_is_in_a_layer():
    offenders = outside_layers()
    assert not offenders, report(f"modules outside the layers {', '.join(LAYERS)}", offenders)


def test_no_import_cycle():
    offenders = cycle_links()
    assert not offenders, report("import cycles", offenders)


def test_no_upward_import():
    """files < geometry < fem < inputs < models < design < checks < plots < pipeline < cli; the package's
    own ``__init__`` (its public API) may import from anything, and nothing imports it."""
    offenders = upward_imports()
    assert not offenders, report("upward imports", offenders)


def test_no_function_local_import():
    """All imports at module top (any module: the package's own and third-party ones)."""
    offenders = local_imports()
    assert not offenders, report("function-local imports", offenders)


def test_no_private_name_used_outside_its_module():
    offenders = private_uses()
    assert not offenders, report("private names used outside their module", offenders)


def test_no_module_over_400_lines():
    offenders = long_modules()
    assert not offenders, report(f"modules over {MAX_MODULE_LINES} lines", offenders)


def test_no_function_over_80_lines():
    offenders = long_functions()
    assert not offenders, report(f"functions over {MAX_FUNCTION_LINES} lines", offenders)


# --------------------------------------------------------------------------- the checker itself


FAKE = {  # a made-up package with one offence of each kind
    "__init__.py": "from kirigami.plots.a import f\n",
    "files/__init__.py": "",
    "models/__init__.py": '"""models"""\n',
    "models/m.py": "from kirigami.plots.a import _g\n\n\ndef h():\n    import os\n" + "    x = 1\n" * 90,
    "plots/__init__.py": '"""plots"""\n',
    "plots/a.py": "from kirigami.models import m\n\n\ndef f():\n    return m._secret()\n\n\ndef _g():\n    pass\n",
    "extra.py": "import kirigami\n" + "\n" * 400,
}


def test_the_checker_finds_each_kind_of_offence(tmp_path, monkeypatch):
    pkg = tmp_path / "src" / "kirigami"
    for rel, text in FAKE.items():
        (pkg / rel).parent.mkdir(parents=True, exist_ok=True)
        (pkg / rel).write_text(text)
    monkeypatch.setattr(sys.modules[__name__], "SRC", tmp_path / "src")
    monkeypatch.setattr(sys.modules[__name__], "PACKAGE", pkg)
    for fn in (modules, tree, imports):
        fn.cache_clear()
    try:
        assert cycles() == [["kirigami.models.m", "kirigami.plots.a"]]
        assert outside_layers() == ["src/kirigami/extra.py:1"]
        assert upward_imports() == [
            "src/kirigami/extra.py:1: kirigami.extra imports the package's API module kirigami",
            "src/kirigami/models/m.py:1: kirigami.models.m (models) imports kirigami.plots.a (plots, a layer above)"]
        assert local_imports() == ["src/kirigami/models/m.py:5: import os"]
        assert sorted(private_uses()) == ["src/kirigami/models/m.py:1: imports kirigami.plots.a._g",
                                          "src/kirigami/plots/a.py:5: uses kirigami.models.m._secret"]
        assert long_modules() == ["src/kirigami/extra.py:1: 401 lines"]
        assert long_functions() == ["src/kirigami/models/m.py:4: h has 92 lines"]
    finally:
        for fn in (modules, tree, imports):
            fn.cache_clear()
