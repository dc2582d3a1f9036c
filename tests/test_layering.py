"""The layers import one way (STYLE.md, principle 1): the model knows nothing of solvers,
the solver nothing of the model, studies nothing of the paper, and nothing imports the face
(CLI, files, figures, report), which sits on top.

Every module under ``src/scaledskin`` is parsed (not imported) and each of its imports,
relative ones resolved, module-level or inside a function or ``TYPE_CHECKING`` block, is
checked against the rules. The one exception: ``scaledskin.save`` and ``scaledskin.plot`` (and
``scaledskin.load_result``) in the package root load
``scaledskin.face.io`` lazily, inside the function, so that ``import scaledskin`` stays free
of the face and of matplotlib (checked at run time below).
"""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

import scaledskin

pytestmark = pytest.mark.unit

PACKAGE = Path(scaledskin.__file__).resolve().parent
ROOT_NAME = "scaledskin"

#: layer -> the layers it must not import
FORBIDDEN = {
    "model": ("solve", "studies", "paper", "face"),
    "solve": ("model", "studies", "paper", "face"),
    "studies": ("paper", "face", "sweeps"),
    "sweeps": ("paper", "face"),
    "paper": ("face", "sweeps"),
}


def _module_name(path: Path) -> tuple[str, bool]:
    """Dotted name of a module file, and whether it is a package ``__init__``."""
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    is_package = parts[-1] == "__init__"
    if is_package:
        parts.pop()
    return ".".join(parts), is_package


def _imports(path: Path) -> list[tuple[str, int, bool]]:
    """``(imported module, line, inside a function)`` for every import of a module file;
    ``from X import y`` yields both ``X`` and ``X.y`` (``y`` may be a submodule)."""
    name, is_package = _module_name(path)
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    in_function = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.Lambda):
            in_function.update(id(n) for n in ast.walk(node) if n is not node)
    found = []
    for node in ast.walk(tree):
        lazy = id(node) in in_function
        if isinstance(node, ast.Import):
            found += [(alias.name, node.lineno, lazy) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                package = name.split(".") if is_package else name.split(".")[:-1]
                base = ".".join(package[:len(package) - node.level + 1])
                module = f"{base}.{node.module}" if node.module else base
            else:
                module = node.module
            found.append((module, node.lineno, lazy))
            found += [(f"{module}.{alias.name}", node.lineno, lazy) for alias in node.names]
    return found


def _within(module: str, layer: str) -> bool:
    prefix = f"{ROOT_NAME}.{layer}"
    return module == prefix or module.startswith(prefix + ".")


MODULES = sorted(PACKAGE.rglob("*.py"))


def test_every_module_is_checked():
    names = {_module_name(p)[0] for p in MODULES}
    assert {"scaledskin", "scaledskin.face.cli", "scaledskin.studies.compression",
            "scaledskin.solve.newton", "scaledskin.model.beam"} <= names


def test_relative_imports_are_resolved():
    plot = {module for module, _, _ in _imports(PACKAGE / "face" / "plot.py")}
    assert "scaledskin.model.geometry" in plot
    root = {(module, lazy) for module, _, lazy in _imports(PACKAGE / "__init__.py")}
    assert ("scaledskin.face.io", True) in root and ("scaledskin.design", False) in root


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_nothing_outside_the_face_imports_it(path):
    name, _ = _module_name(path)
    if _within(name, "face") or name == f"{ROOT_NAME}.__main__":  # the command, on top
        return
    bad = [f"line {line}: {module}" for module, line, lazy in _imports(path)
           if _within(module, "face") and not (name == ROOT_NAME and lazy)]
    assert not bad, f"{name} imports the face, which nothing may import: {bad}"


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_lower_layers_import_one_way(path):
    name, _ = _module_name(path)
    layer = next((layer for layer in FORBIDDEN if _within(name, layer)), None)
    if layer is None:
        return
    bad = [f"line {line}: {module}" for module, line, _ in _imports(path)
           if any(_within(module, other) for other in FORBIDDEN[layer])]
    assert not bad, f"{name} ({layer}/) imports {', '.join(FORBIDDEN[layer])}: {bad}"


def test_import_scaledskin_loads_neither_the_face_nor_matplotlib():
    code = ("import sys, scaledskin; "
            "print(sorted(m for m in sys.modules if m.startswith(('scaledskin.face', "
            "'matplotlib'))))")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120, check=True)
    assert proc.stdout.strip() == "[]", proc.stdout
