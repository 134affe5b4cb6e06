"""One-way layers of the package, read from the imports (issue #12).

Kind: invariant on the code structure (an AST reader like ``tests/test_provenance.py``; no
tolerance: the checks are exact set comparisons). It enforces

- **no import inside a function** anywhere in ``pipeline/``, except the statements of
  :data:`FUNCTION_IMPORTS`, each with its reason (an import cycle still to be cut, or a
  wrong-direction dependency still to be moved);
- **layers**, over every import (module level and inside functions):
  infrastructure (:data:`INFRASTRUCTURE`) imports no other ``pipeline`` module than
  infrastructure; the physics packages (:data:`PHYSICS`) never import a top-level stage
  module (:data:`STAGES`) or the workflow; no stage module imports the workflow. Every
  module of the package belongs to exactly one layer, so a new module must be placed.

Both lists are ratchets: the test fails on a new function-level import or layer violation,
and also when a listed one is gone (then it must leave the list), so the lists only shrink.
"""

from __future__ import annotations

import ast
from pathlib import Path

from pipeline.provenance import PACKAGE_DIR

from support import import_targets, imported_files

#: Infrastructure: loading, I/O, result names, fingerprints, command line, result paths.
INFRASTRUCTURE = frozenset({"__init__.py", "canonical.py", "io.py", "registry.py",
                            "provenance.py", "cli.py", "paths.py"})
#: Physics: packages (every file under them).
PHYSICS = ("gears/", "fem/", "modal/", "dynamics/", "excitation/", "signal/", "plots/")
#: Top-level stage modules, with the configuration boundary (``config``, ``damping``), the
#: export's Nastran deck writer and the schema documentation tool.
STAGES = frozenset({"config.py", "model.py", "basis.py", "modes.py", "response.py", "ste.py",
                    "stiffness.py", "spectra.py", "export.py", "export_nastran.py",
                    "report.py", "damping.py", "schema_doc.py"})
#: The Snakemake workflow helpers (top of the stack: nothing below imports them).
WORKFLOW = frozenset({"workflow.py"})

#: The imports still inside a function: ``file::function: statement`` → why it stays there.
FUNCTION_IMPORTS = {
    "config.py::check_case: from pipeline.model import check_supports":
        "cycle config ↔ model (model imports config): check_supports moves to the checks "
        "module of the config split",
    "config.py::_check_analytic: from pipeline.ste import analytic_pair":
        "config → ste stage (wrong direction): analytic_pair moves below both, to the "
        "spec-to-pair module of the config split",
    "config.py::_check_ste_settings: from pipeline.excitation import table as ste_table":
        "deferred, not a cycle: every job and the Snakefile import the config, and the table "
        "reader loads scipy.interpolate (0.4 s); only studies with STE tables need it",
    "config.py::_check_analytic: from pipeline.gears.analytic import loaded_ste":
        "deferred, not a cycle: the tooth-contact model is loaded only by studies that use "
        "the analytic excitation (the config is imported by every job)",
    "config.py::_check_bevel_placement: from pipeline.fem.builder import APEX_TOLERANCE":
        "deferred, not a cycle: the finite-element package loads scipy.sparse (0.2 s) and the "
        "config is imported by every job; only bevel studies need the tolerance",
}

#: Known layer violations ``rule: importer → imported`` → why, still to be removed.
LAYER_VIOLATIONS: dict[str, str] = {}


def _files() -> list[Path]:
    return sorted(PACKAGE_DIR.rglob("*.py"))


def _rel(path: Path) -> str:
    return path.relative_to(PACKAGE_DIR).as_posix()


def _layer(rel: str) -> str | None:
    if rel in INFRASTRUCTURE:
        return "infrastructure"
    if any(rel == p or (p.endswith("/") and rel.startswith(p)) for p in PHYSICS):
        return "physics"
    if rel in STAGES:
        return "stage"
    if rel in WORKFLOW:
        return "workflow"
    return None


def function_imports(rel: str, source: str) -> set[str]:
    """``rel::function: statement`` of every Import/ImportFrom inside a function body of the
    source text ``source`` of the package file ``rel`` (a nested function's imports are named
    by the innermost function)."""
    found = set()

    def visit(node: ast.AST, function: str | None) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef):
                visit(child, child.name)
            elif isinstance(child, ast.Import | ast.ImportFrom):
                if function is not None:
                    found.add(f"{rel}::{function}: {ast.unparse(child)}")
            else:
                visit(child, function)

    visit(ast.parse(source), None)
    return found


def layer_violations(rel: str, imported: set[str]) -> set[str]:
    """The layer rules the imports ``imported`` of the package file ``rel`` break."""
    layer = _layer(rel)
    out = set()
    for target in sorted(imported - {rel}):
        kind = _layer(target)
        if layer == "infrastructure" and kind != "infrastructure":
            out.add(f"infrastructure imports {kind}: {rel} → {target}")
        elif layer == "physics" and kind in ("stage", "workflow"):
            out.add(f"physics imports a {kind}: {rel} → {target}")
        elif layer == "stage" and kind == "workflow":
            out.add(f"stage imports the workflow: {rel} → {target}")
    return out


def test_every_module_has_a_layer():
    """A new module of the package is placed in one layer before the rules can check it."""
    unplaced = [_rel(f) for f in _files() if _layer(_rel(f)) is None]
    assert not unplaced, f"add {unplaced} to a layer of tests/test_layers.py"


def _ratchet(found: set[str], listed: dict[str, str], new_hint: str, name: str) -> None:
    """``found`` equals the keys of ``listed`` (every entry with a reason)."""
    new = sorted(found - set(listed))
    gone = sorted(set(listed) - found)
    assert not new, f"{new_hint}: {new}"
    assert not gone, f"gone, remove from {name}: {gone}"
    assert all(reason.strip() for reason in listed.values())


def test_no_import_inside_a_function():
    """Ratchet: only the listed function-level imports remain, each with its reason."""
    found = set().union(*(function_imports(_rel(f), f.read_text()) for f in _files()))
    _ratchet(found, FUNCTION_IMPORTS, "import at module level (or list it with a reason)",
             "FUNCTION_IMPORTS")


def test_imports_go_one_way():
    """Ratchet: no layer violation beyond the listed ones, and every listed one still exists."""
    found = set().union(*(layer_violations(_rel(f), imported_files(f)) for f in _files()))
    _ratchet(found, LAYER_VIOLATIONS, "imports against the layers", "LAYER_VIOLATIONS")


def test_the_readers_on_a_known_sample():
    """The readers themselves, on hand-written statements with known answers: relative
    imports resolved from the importing file's package; a nested function's import found and
    named by its function, a module-level and a class-body import not; one example per rule."""
    newmark = PACKAGE_DIR / "dynamics" / "newmark.py"
    source = ("import numpy\nfrom .lattice import common_period\nclass A:\n    import math\n"
              "def f():\n    def g():\n        from .stability import mark_unstable\n"
              "    return g\n")
    relative = [n for n in ast.walk(ast.parse(source)) if isinstance(n, ast.ImportFrom)]
    assert [import_targets(n, newmark) for n in relative] == [{"dynamics/lattice.py"},
                                                             {"dynamics/stability.py"}]
    assert function_imports("dynamics/newmark.py", source) == {
        "dynamics/newmark.py::g: from .stability import mark_unstable"}
    assert layer_violations("fem/static.py", {"model.py", "fem/frames.py", "io.py"}) == {
        "physics imports a stage: fem/static.py → model.py"}
    assert layer_violations("io.py", {"fem/static.py", "registry.py"}) == {
        "infrastructure imports physics: io.py → fem/static.py"}
    assert layer_violations("report.py", {"workflow.py", "paths.py", "plots/modes.py"}) == {
        "stage imports the workflow: report.py → workflow.py"}
    assert layer_violations("workflow.py", {"config.py", "paths.py"}) == set()
