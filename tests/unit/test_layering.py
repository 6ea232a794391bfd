"""The package's layers: imports only point down the chain, no cycles, no private names across subpackages."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[2] / "vhip"

#: rank of each top-level part of the package; a module may import only from ranks <= its own
#: (within a subpackage, any order). Old module paths kept as deprecated aliases sit on top.
RANKS = {
    "exceptions": 0,
    "_validation": 0,
    "_optional": 0,
    "_jit": 0,
    "_parallel": 0,
    "_progress": 0,
    "_deprecated": 0,
    "_version": 0,
    "model": 1,
    "problem": 2,
    "solvers": 3,
    "control": 4,
    "stepping": 5,
    "simulation": 6,
    "scenarios": 6,
    "analysis": 7,
    "viz": 8,
    "humanoid": 9,
    "cli": 10,
    "__main__": 11,
    "__init__": 11,
}
#: package-level internal modules every layer uses (input checks, optional imports, compilation, kernels over
#: the cores, progress)
FOUNDATION = {
    "vhip._validation",
    "vhip._optional",
    "vhip._jit",
    "vhip._parallel",
    "vhip._progress",
    "vhip._deprecated",
    "vhip._version",
}

DEPRECATED = {
    "contact",
    "pendulum",
    "boundedness",
    "capture_problem",
    "solution",
    "batch",
    "stabilizers",
    "peers",
    "plans",
    "sampling",
    "plots",
    "animation",
    "compare",
    "bench",
}


def _modules() -> dict[str, Path]:
    out = {}
    for path in PACKAGE.rglob("*.py"):
        rel = path.relative_to(PACKAGE.parent).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def _imports(name: str, path: Path) -> list[tuple[str, list[str]]]:
    """(imported module, imported names) of every import in a module (relative ones resolved)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(alias.name, []) for alias in node.names if alias.name.startswith("vhip")]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            if module.startswith("vhip"):
                found.append((module, [alias.name for alias in node.names]))
    return found


def _part(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def test_every_part_has_a_rank():
    parts = {_part(name) for name in _modules()}
    assert parts <= set(RANKS) | DEPRECATED, parts - set(RANKS) - DEPRECATED


def test_imports_point_down_the_chain():
    bad = []
    for name, path in _modules().items():
        part = _part(name)
        if part in DEPRECATED:
            continue
        for module, names in _imports(name, path):
            if module == "vhip":  # ``from .. import _validation``: the submodules themselves
                pairs = [f"vhip.{n}" for n in names]
            else:
                pairs = [module]
            for target in (_part(m) for m in pairs):
                if target in DEPRECATED:
                    bad.append(f"{name} imports the deprecated {module}")
                elif target != part and RANKS[target] > RANKS[part]:
                    bad.append(f"{name} (layer {part}) imports {module} (layer {target}, above)")
    assert not bad, "\n".join(bad)


def test_no_private_names_across_subpackages():
    bad = []
    for name, path in _modules().items():
        part = _part(name)
        for module, names in _imports(name, path):
            if _part(module) == part:
                continue
            private = [
                n
                for n in names
                if n.startswith("_") and n != "__version__" and f"{module}.{n}" not in FOUNDATION
            ]
            if private:
                bad.append(f"{name} imports {private} from {module}")
    assert not bad, "\n".join(bad)


def test_no_import_cycles_between_modules():
    modules = _modules()
    graph = {name: set() for name in modules}
    for name, path in modules.items():
        for module, names in _imports(name, path):
            targets = [module] + [f"{module}.{n}" for n in names]
            graph[name] |= {t for t in targets if t in modules and t != name}
    # top-level imports only: a cycle through function-level imports is allowed (lazy loading)
    top_level = {name: set() for name in modules}
    for name, path in modules.items():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in tree.body:
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                for module, names in _imports_of_node(name, path, node):
                    targets = [module] + [f"{module}.{n}" for n in names]
                    top_level[name] |= {t for t in targets if t in modules and t != name}
    state: dict[str, int] = {}

    def visit(node: str, stack: list[str]) -> None:
        state[node] = 1
        for nxt in top_level[node]:
            if state.get(nxt) == 1:
                pytest.fail("import cycle: " + " -> ".join([*stack[stack.index(nxt) :], nxt]))
            if nxt not in state:
                visit(nxt, [*stack, nxt])
        state[node] = 2

    for node in top_level:
        if node not in state:
            visit(node, [node])


def _imports_of_node(name: str, path: Path, node: ast.AST) -> list[tuple[str, list[str]]]:
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    if isinstance(node, ast.Import):
        return [(alias.name, []) for alias in node.names if alias.name.startswith("vhip")]
    assert isinstance(node, ast.ImportFrom)
    if node.level:
        base = package.split(".")
        base = base[: len(base) - node.level + 1]
        module = ".".join(base + ([node.module] if node.module else []))
    else:
        module = node.module or ""
    return [(module, [alias.name for alias in node.names])] if module.startswith("vhip") else []


def test_the_layering_test_catches_an_upward_import(tmp_path):
    """The check itself: a model module importing the control layer is reported."""
    fake = tmp_path / "vhip" / "model"
    fake.mkdir(parents=True)
    (fake / "bad.py").write_text("from ..control import Stabilizer3D\n", encoding="utf-8")
    imports = _imports("vhip.model.bad", fake / "bad.py")
    assert imports == [("vhip.control", ["Stabilizer3D"])]
    assert RANKS[_part(imports[0][0])] > RANKS["model"]
