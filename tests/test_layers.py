"""Layers point down: no module under tabula/ imports a layer above its own or a sibling beside it.

The order (README.md, "Layout"); an import counts wherever it is written (module level, inside a
function, under ``if TYPE_CHECKING``), in either form (``import x``, ``from x import y``, relative):

    base (errors, files, tabula/__init__) < model < language = sketch < synthesis < program
    < picture = verify < session (session, feedback, bench, audit, workbench) < commands < studio < cli

Modules on one rank with different names (language and sketch, picture and verify)
are siblings and may not import each other. A module that is not in the table fails the test: a new
module must be placed in a layer.
"""

from __future__ import annotations

import ast
from dataclasses import dataclass
from pathlib import Path

import pytest

from conftest import REPO

LAYERS: tuple[tuple[str, int, tuple[str, ...]], ...] = (
    ("base", 0, ("tabula", "tabula.errors", "tabula.files")),
    ("model", 1, ("tabula.model",)),
    ("language", 2, ("tabula.language",)),
    ("sketch", 2, ("tabula.sketch",)),
    ("synthesis", 3, ("tabula.synthesis",)),
    ("program", 4, ("tabula.program",)),
    ("picture", 5, ("tabula.picture",)),
    ("verify", 5, ("tabula.verify",)),
    ("session", 6, ("tabula.session", "tabula.assembly", "tabula.feedback", "tabula.bench", "tabula.audit",
                    "tabula.workbench")),
    ("commands", 7, ("tabula.commands",)),
    ("studio", 8, ("tabula.studio",)),
    ("cli", 9, ("tabula.cli",)),
)
"""(layer, rank, modules): a module belongs to the layer naming it or a package above it; ``tabula`` is
only the package itself."""

# Violations that changes in flight remove (issue 14); the lead empties this set after merging them.
# An entry that no longer occurs fails test_allowed_violations_still_occur, so the set cannot go stale.
ALLOWED: frozenset[tuple[str, str]] = frozenset()
"""Known violations (source module, imported module), each with a comment saying why; empty: none."""


@dataclass(frozen=True)
class Import:
    """One import statement: where it is and the tabula module it names."""

    file: str
    line: int
    source: str
    target: str


def layer_of(module: str) -> tuple[str, int] | None:
    """The (layer, rank) of a tabula module, or None when the table does not place it."""
    best: tuple[int, str, int] | None = None
    for name, rank, prefixes in LAYERS:
        for prefix in prefixes:
            exact = module == prefix
            if exact or (prefix != "tabula" and module.startswith(prefix + ".")):
                if best is None or len(prefix) > best[0]:
                    best = (len(prefix), name, rank)
    return (best[1], best[2]) if best else None


def module_name(path: Path, root: Path) -> str:
    """``tabula/model/__init__.py`` -> ``tabula.model``; ``tabula/cli.py`` -> ``tabula.cli``."""
    parts = path.relative_to(root).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports_of(text: str, source: str, is_package: bool, file: str, known: set[str]) -> list[Import]:
    """Every import of a tabula module in ``text`` (the module ``source``), anywhere in the file.

    ``from x import y`` names ``x.y`` when that is a module in ``known``, else ``x``; relative imports
    are resolved against ``source``'s package.
    """
    package = source if is_package else source.rpartition(".")[0]
    found = []
    for node in ast.walk(ast.parse(text, filename=file)):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = _absolute(node, package)
            targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in known else base for a in node.names]
        else:
            continue
        found += [Import(file, node.lineno, source, t) for t in dict.fromkeys(targets)
                  if t == "tabula" or t.startswith("tabula.")]
    return found


def _absolute(node: ast.ImportFrom, package: str) -> str:
    """The absolute module of ``from ... import``: ``from .x`` inside ``tabula.model`` is ``tabula.model.x``."""
    if not node.level:
        return node.module or ""
    parts = package.split(".")
    base = ".".join(parts[: len(parts) - node.level + 1])
    return f"{base}.{node.module}" if node.module else base


def violation(imp: Import) -> str | None:
    """Why ``imp`` breaks the layering (None when it points down or stays in its layer)."""
    source, target = layer_of(imp.source), layer_of(imp.target)
    if source is None or target is None:
        unknown = imp.source if source is None else imp.target
        return f"{imp.file}:{imp.line}: {unknown} is in no layer (add it to LAYERS in tests/test_layers.py)"
    if source[0] == target[0] or target[1] < source[1]:
        return None
    how = "sideways to its sibling" if target[1] == source[1] else "up to"
    return f"{imp.file}:{imp.line}: {imp.source} ({source[0]}) imports {how} {imp.target} ({target[0]})"


def tree_imports(root: Path) -> tuple[list[str], list[Import]]:
    """The modules under ``root/tabula`` and every tabula import they make."""
    paths = sorted((root / "tabula").rglob("*.py"))
    known = {module_name(p, root) for p in paths}
    found = []
    for path in paths:
        rel = str(path.relative_to(root))
        found += imports_of(path.read_text(encoding="utf-8"), module_name(path, root), path.name == "__init__.py",
                            rel, known)
    return sorted(known), found


MODULES, IMPORTS = tree_imports(REPO)


def test_the_tree_is_read_whole():
    """The scan sees imports inside functions (Session.program imports the fold where it folds)."""
    assert any(i.source == "tabula.session" and i.target == "tabula.program.fold" for i in IMPORTS)
    assert "tabula.cli" in MODULES and "tabula" in MODULES


def test_every_module_has_a_layer():
    unplaced = [m for m in MODULES if layer_of(m) is None]
    assert not unplaced, f"modules in no layer (add them to LAYERS in tests/test_layers.py): {unplaced}"


def test_imports_point_down():
    broken = [v for imp in IMPORTS if (imp.source, imp.target) not in ALLOWED and (v := violation(imp))]
    assert not broken, "imports against the layer order:\n" + "\n".join(broken)


def test_allowed_violations_still_occur():
    occurring = {(imp.source, imp.target) for imp in IMPORTS if violation(imp)}
    gone = [pair for pair in ALLOWED if pair not in occurring]
    assert not gone, f"no longer violated, remove from ALLOWED in tests/test_layers.py: {gone}"


# ---------------------------------------------------------------- the checker itself


def _check(text: str, source: str, is_package: bool = False) -> list[str]:
    known = {"tabula.model", "tabula.model.case", "tabula.session", "tabula.verify", "tabula.verify.structure",
             "tabula.picture", "tabula.sketch", "tabula.sketch.regions", "tabula.program"}
    return [v for imp in imports_of(text, source, is_package, "synthetic.py", known) if (v := violation(imp))]


def test_checker_catches_an_upward_import_inside_a_function():
    text = "from tabula.model import Case\n\ndef f():\n    from tabula.session import Session\n    return Session\n"
    assert _check(text, "tabula.synthesis.problem") == [
        "synthetic.py:4: tabula.synthesis.problem (synthesis) imports up to tabula.session (session)"
    ]


@pytest.mark.parametrize("text, source, package, expected", [
    ("import tabula.verify.structure\n", "tabula.picture.draw", False,
     ["synthetic.py:1: tabula.picture.draw (picture) imports sideways to its sibling tabula.verify.structure (verify)"]),
    ("from ..sketch import regions\n", "tabula.language.parser", False,
     ["synthetic.py:1: tabula.language.parser (language) imports sideways to its sibling tabula.sketch.regions "
      "(sketch)"]),
    ("from . import case\n", "tabula.model", True, []),
    ("from .. import session\n", "tabula.commands.run", False,
     []),
    ("from tabula import program\n", "tabula.model.x", False,
     ["synthetic.py:1: tabula.model.x (model) imports up to tabula.program (program)"]),
    ("import tabula.nowhere\n", "tabula.model.x", False,
     ["synthetic.py:1: tabula.nowhere is in no layer (add it to LAYERS in tests/test_layers.py)"]),
    ("import os\nfrom typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from tabula.verify import x\n",
     "tabula.program.fold", False,
     ["synthetic.py:4: tabula.program.fold (program) imports up to tabula.verify (verify)"]),
])
def test_checker_cases(text, source, package, expected):
    assert _check(text, source, package) == expected
