"""No schema default restated in code (issue #12: defaults applied once).

Kind: invariant on the code structure (an AST reader, exact set comparison). The schema
validator fills in every ``default`` of ``config/schema.yaml`` once, when the study is loaded
(:func:`pipeline.config.load.validate_schema`); a stage or study module that reads such a key
with ``mapping.get("key", fallback)`` restates the default and can drift from the schema. The
test finds every ``.get`` call whose first argument is the name of a defaulted schema property
and whose fallback is a literal equal to that property's default; :data:`RESTATED` is a
ratchet of the ones still to be removed (it may only shrink).
"""

from __future__ import annotations

import ast

from pipeline.config.load import load_schema
from pipeline.provenance import PACKAGE_DIR

#: ``file::function: key`` of the ``.get(key, fallback)`` calls still restating a default.
RESTATED: set[str] = {
    "stages/spectra.py::options_from_slice: spectra",
}


def defaulted_keys(node, out: dict | None = None) -> dict[str, list]:
    """Name → defaults of the object properties with a ``default`` anywhere in the schema
    ``node`` (a name may have several, in different objects)."""
    out = {} if out is None else out
    if isinstance(node, dict):
        for name, sub in (node.get("properties") or {}).items():
            if isinstance(sub, dict) and "default" in sub:
                out.setdefault(name, []).append(sub["default"])
        for value in node.values():
            defaulted_keys(value, out)
    elif isinstance(node, list):
        for value in node:
            defaulted_keys(value, out)
    return out


def _literal(node):
    try:
        return True, ast.literal_eval(node)
    except ValueError:
        return False, None


def restated(rel: str, source: str, keys: dict[str, list]) -> set[str]:
    """``rel::function: key`` of every ``x.get("key", fallback)`` whose fallback is a literal
    equal to a schema default of ``key``."""
    found = set()

    def visit(node, function):
        for child in ast.iter_child_nodes(node):
            name = child.name if isinstance(child, ast.FunctionDef) else function
            if (isinstance(child, ast.Call) and isinstance(child.func, ast.Attribute)
                    and child.func.attr == "get" and len(child.args) == 2
                    and isinstance(child.args[0], ast.Constant)
                    and child.args[0].value in keys
                    and any(_literal(child.args[1]) == (True, d)
                            for d in keys[child.args[0].value])):
                found.add(f"{rel}::{function}: {child.args[0].value}")
            visit(child, name)

    visit(ast.parse(source), "<module>")
    return found


def test_no_default_is_restated():
    keys = defaulted_keys(load_schema())
    assert {"harmonics", "dedendum_coefficient", "mesh_ratio"} <= set(keys)  # the reader works
    found = set()
    for path in sorted(PACKAGE_DIR.rglob("*.py")):
        rel = path.relative_to(PACKAGE_DIR).as_posix()
        if rel.startswith("config/"):  # the loader and the schema's own reader
            continue
        found |= restated(rel, path.read_text(), keys)
    new, gone = sorted(found - RESTATED), sorted(RESTATED - found)
    assert not new, f"read these keys with [key] (the schema fills their default): {new}"
    assert not gone, f"gone, remove from RESTATED: {gone}"


def test_the_reader_on_a_known_sample():
    source = ("def f(g):\n    a = g.get('slices', 1)\n    b = g.get('mass')\n"
              "    c = g['slices']\n    return g.get('other', 2)\n")
    assert restated("x.py", source, {"slices": [1], "mass": [0.0], "other": [3]}) == {
        "x.py::f: slices"}
