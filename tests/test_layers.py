"""One-way layers of the package, read from the imports (issue #12, docs/architecture.md §4).

Kind: invariant on the code structure (an AST reader like ``tests/test_provenance.py``; no
tolerance: the checks are exact set comparisons). It enforces

- **no import inside a function** anywhere in ``pipeline/``, except the statements of
  :data:`FUNCTION_IMPORTS`, each with its reason (today none);
- **layers**, over every import (module level and inside functions), in this order:
  infrastructure (:data:`INFRASTRUCTURE`: configuration loading, I/O, result names,
  fingerprints, command line, result paths) → physics (:data:`PHYSICS`) → the study layer
  (:data:`STUDY`: cases, checks, slices and the typed inputs of the physics) → stages
  (:data:`STAGES`) → the workflow helpers (:data:`WORKFLOW`). A module imports only modules of
  its own layer or of layers below it. Every module of the package belongs to exactly one
  layer, so a new module must be placed;
- **command lines only in stages**: a module-level ``main()`` only in ``stages/`` (and the
  listed developer tools of :data:`TOOLS`).

Both ratchet lists only shrink: the test fails on a new function-level import or layer
violation, and also when a listed one is gone.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

from pipeline.provenance import PACKAGE_DIR

from support import import_targets, imported_files

#: Infrastructure: loading, I/O, result names, fingerprints, command line, result paths.
INFRASTRUCTURE = ("__init__.py", "canonical.py", "io.py", "registry.py", "provenance.py",
                  "numerics.py",
                  "cli.py", "paths.py", "config/")
#: Physics: packages (every file under them).
PHYSICS = ("gears/", "fem/", "modal/", "dynamics/", "excitation/", "signal/", "plots/",
           "exchange/")
#: The study layer: the configuration turned into what the physics and the stages read.
STUDY = ("study/",)
#: The stages: one module per Snakemake rule (and the ad-hoc figure command).
STAGES = ("stages/",)
#: The Snakemake workflow helpers (top of the stack: nothing below imports them).
WORKFLOW = ("workflow.py", "resources.py")
#: Order of the layers, bottom first.
ORDER = ("infrastructure", "physics", "study", "stage", "workflow")
#: Modules with a ``main()`` outside ``stages/`` → why.
TOOLS = {"config/schema_doc.py": "developer command: regenerates the key table of "
                                 "config/README.md from the schema (no study, no result file)",
         "provenance.py": "user command: prints what produced a result file (python -m "
                          "pipeline.provenance FILE); writes nothing"}

#: The imports still inside a function: ``file::function: statement`` → why it stays there.
FUNCTION_IMPORTS: dict[str, str] = {
    "provenance.py::read_provenance: import netCDF4": "the Snakefile imports provenance.py for "
    "the code fingerprints: the command's NetCDF reader loads only when it runs",
    "provenance.py::read_provenance: from pipeline.io import PROVENANCE_KEYS": "as above: "
    "pipeline.io brings xarray and netCDF4 into the Snakefile's process",
    "workflow.py::_stored_slice: import netCDF4": "read only when a plan must name the keys a "
    "result's stored slice changed: the Snakefile's import stays light",
    "workflow.py::recorded: from snakemake.io import IOFile": "the workflow module is imported "
    "without Snakemake by the tests and tools; only the rules' params call it",
}

#: Known layer violations ``rule: importer → imported`` → why, still to be removed.
LAYER_VIOLATIONS: dict[str, str] = {}


def _files() -> list[Path]:
    return sorted(PACKAGE_DIR.rglob("*.py"))


def _rel(path: Path) -> str:
    return path.relative_to(PACKAGE_DIR).as_posix()


def _layer(rel: str) -> str | None:
    for name, entries in (("infrastructure", INFRASTRUCTURE), ("physics", PHYSICS),
                          ("study", STUDY), ("stage", STAGES), ("workflow", WORKFLOW)):
        if any(rel == e or (e.endswith("/") and rel.startswith(e)) for e in entries):
            return name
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
    """The layer rules the imports ``imported`` of the package file ``rel`` break: an import
    of a module of a higher layer (:data:`ORDER`)."""
    layer = _layer(rel)
    out = set()
    for target in sorted(imported - {rel}):
        kind = _layer(target)
        if layer and kind and ORDER.index(kind) > ORDER.index(layer):
            out.add(f"{layer} imports {kind}: {rel} → {target}")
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
    assert layer_violations("fem/static.py", {"stages/model.py", "fem/frames.py", "io.py"}) == {
        "physics imports stage: fem/static.py → stages/model.py"}
    assert layer_violations("io.py", {"fem/static.py", "registry.py"}) == {
        "infrastructure imports physics: io.py → fem/static.py"}
    assert layer_violations("study/train.py", {"fem/builder.py", "stages/ste.py"}) == {
        "study imports stage: study/train.py → stages/ste.py"}
    assert layer_violations("stages/report.py", {"workflow.py", "paths.py"}) == {
        "stage imports workflow: stages/report.py → workflow.py"}
    assert layer_violations("workflow.py", {"study/cases.py", "paths.py"}) == set()


def _mains(source: str) -> bool:
    return any(isinstance(n, ast.FunctionDef) and n.name == "main"
               for n in ast.parse(source).body)


def test_command_lines_only_in_stages():
    """Kind: structure invariant. A module-level ``main()`` (a command line) exists only in
    ``stages/``, besides the developer tools of :data:`TOOLS`, and every stage module with a
    Snakemake rule has one."""
    outside = sorted(_rel(f) for f in _files()
                     if _mains(f.read_text()) and not _rel(f).startswith("stages/")
                     and _rel(f) not in TOOLS)
    assert not outside, f"command lines outside pipeline/stages/: {outside}"
    rules = Path(PACKAGE_DIR.parent, "rules")
    commands = {m for smk in rules.glob("*.smk")
                for m in re.findall(r" -m ([A-Za-z_][\w.]*)", smk.read_text())}
    assert commands, "no stage command found in rules/"
    for command in commands:
        assert command.startswith("pipeline.stages."), command
        module = PACKAGE_DIR / "stages" / (command.split(".")[-1] + ".py")
        assert module.is_file() and _mains(module.read_text()), command
