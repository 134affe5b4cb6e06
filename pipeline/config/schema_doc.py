"""Reference table of the study keys, generated from ``config/schema.yaml`` (bounds in each
key's unit, ``x-unit``).

``config/README.md`` holds this table between the markers ``<!-- keys:start -->`` and
``<!-- keys:end -->``; ``python -m pipeline.config.schema_doc`` rewrites it in place and the tests
check that it is up to date, so the documentation cannot drift from the schema.
"""

from __future__ import annotations

import json
import sys

from pipeline.config.load import SCHEMA_PATH, load_schema

README = SCHEMA_PATH.parent / "README.md"
START, END = "<!-- keys:start -->", "<!-- keys:end -->"


def _resolve(node: dict, defs: dict) -> dict:
    while "$ref" in node:
        target = defs[node["$ref"].rsplit("/", 1)[-1]]
        merged = {**target, **{k: v for k, v in node.items() if k != "$ref"}}
        node = merged
    return node


def _bounds(node: dict) -> str:
    """The bounds of a key, in its unit (``x-unit``; none for a ratio or a term of two units:
    its description says which), as the range messages of :mod:`pipeline.config.load` say."""
    unit = node.get("x-unit")
    unit = "" if unit in (None, "1", "SI") or " or " in unit else f" {unit}"
    parts = []
    for key, sign in (("minimum", "≥"), ("exclusiveMinimum", ">"), ("maximum", "≤"),
                      ("exclusiveMaximum", "<")):
        if key in node:
            parts.append(f"{sign} {node[key]:g}{unit}")
    if "enum" in node:
        parts.append(" \\| ".join(f"`{v}`" for v in node["enum"]))
    if "minItems" in node and node.get("maxItems") == node["minItems"]:
        parts.append(f"{node['minItems']} items")
    elif "minItems" in node:
        parts.append(f"≥ {node['minItems']} items")
    elif "maxItems" in node:
        parts.append(f"≤ {node['maxItems']} items")
    return ", ".join(parts)


def _type(node: dict) -> str:
    if "oneOf" in node:
        return " or ".join(_type(n) for n in node["oneOf"])
    kind = node.get("type", "")
    if kind == "array" and isinstance(node.get("items"), dict):
        inner = node["items"].get("type", "")
        return f"list of {inner}" if inner else "list"
    return kind if isinstance(kind, str) else "/".join(kind)


def rows(schema: dict | None = None) -> list[tuple[str, str, str, str, str]]:
    """(key path, type, description, default, bounds) of every key of the schema."""
    schema = load_schema() if schema is None else schema
    defs = schema.get("$defs", {})
    out: list[tuple[str, str, str, str, str]] = []

    def walk(node: dict, path: str) -> None:
        node = _resolve(node, defs)
        if path:
            default = json.dumps(node["default"], ensure_ascii=False) if "default" in node else ""
            out.append((path, _type(node), node.get("description", "").strip(), default,
                        _bounds(node)))
        for name, child in node.get("properties", {}).items():
            walk(child, f"{path}.{name}" if path else name)
        extra = node.get("additionalProperties")
        if isinstance(extra, dict) and extra:
            walk(extra, f"{path}.<name>")
        items = node.get("items")
        if isinstance(items, dict):
            items = _resolve(items, defs)
            if items.get("properties"):
                walk(items, f"{path}[]")

    walk(schema, "")
    return out


def table(schema: dict | None = None) -> str:
    """The markdown table of every key."""
    lines = ["| key | type | description (unit) | default | bounds |", "|---|---|---|---|---|"]
    for path, kind, text, default, bounds in rows(schema):
        text = " ".join(text.split()).replace("|", "\\|")
        lines.append(f"| `{path}` | {kind} | {text} | {f'`{default}`' if default else ''} | "
                     f"{bounds} |")
    return "\n".join(lines)


def render(readme_text: str) -> str:
    """``readme_text`` with the generated table between the markers."""
    head, rest = readme_text.split(START, 1)
    _, tail = rest.split(END, 1)
    return f"{head}{START}\n{table()}\n{END}{tail}"


def main() -> int:
    README.write_text(render(README.read_text(encoding="utf-8")), encoding="utf-8")
    print(f"updated {README}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
