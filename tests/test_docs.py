"""Kind: invariant on the documentation (exact: a citation resolves or it does not).

The project's design lives in ``docs/``. Every citation ``docs/<file>.md §n`` anywhere in the
repository (``<file>.md §n`` inside ``docs/``) must name a numbered heading of that file; every
``pipeline.…`` name the documents give as code must exist; and no citation of a document that
a clone does not contain (the starting design note, the research notes, the shared folder, the
original brief) may remain in the code, the tests, the benchmarks, the configuration or the
top-level README.
"""

from __future__ import annotations

import importlib
import re
from pathlib import Path

import pytest

from support import REPO

DOCS = REPO / "docs"
#: where citations are looked for (files and folders of the repository)
SCANNED = ("pipeline", "tests", "benchmarks", "config", "rules", "docs", "README.md",
           "Snakefile")
#: where no citation of an outside document may remain
CLEAN = ("pipeline", "tests", "benchmarks", "config", "rules", "README.md", "Snakefile")
SUFFIXES = {".py", ".md", ".yaml", ".yml", ".smk", ".rst", ".txt", ""}

HEADING = re.compile(r"^#{1,6}\s+(\d+(?:\.\d+)*)\.?\s", re.MULTILINE)
SECTION = r"§\s*\d+(?:\.\d+)*(?:\s*[–-]\s*\d+(?:\.\d+)*)?"
CITATION = re.compile(r"([\w./-]+\.md)`?((?:\s*(?:,|;|and|or)?\s*" + SECTION + r")+)")
NUMBER = re.compile(r"§\s*(\d+(?:\.\d+)*)(?:\s*[–-]\s*(\d+(?:\.\d+)*))?")
DOC_FILE = re.compile(r"(?<![\w.-])docs/([\w-]+\.md)")
CODE_NAME = re.compile(r"`(pipeline(?:\.[A-Za-z_]\w*)+)`")
#: citations of documents outside the repository (the starting design note, the research
#: notes and the shared folder they live in, the original brief)
OUTSIDE = {
    "design note": re.compile(r"design\.md"),
    "research notes by section": re.compile(r"notes['’]?\s*§", re.IGNORECASE),
    "research notes by benchmark or table": re.compile(
        r"\bnotes['’]?\s+(?:B\d|table|own|list)", re.IGNORECASE),
    "named research notes": re.compile(r"gear-(?:dynamics|ste)-notes|gear-dynamics notes"
                                       r"|research notes", re.IGNORECASE),
    "shared folder": re.compile(r"shared/"),
    "original brief": re.compile(r"\bbrief\b", re.IGNORECASE),
}


def _files(roots) -> list[Path]:
    out = []
    for name in roots:
        path = REPO / name
        if path.is_file():
            out.append(path)
        elif path.is_dir():
            out.extend(p for p in sorted(path.rglob("*"))
                       if p.is_file() and p.suffix in SUFFIXES and "__pycache__" not in p.parts)
    return out


def _headings(doc: Path) -> list[str]:
    return HEADING.findall(doc.read_text(encoding="utf-8"))


def _line(text: str, index: int) -> int:
    return text.count("\n", 0, index) + 1


def test_docs_headings_are_numbered_uniquely():
    """Every document has numbered sections, each number once."""
    docs = sorted(DOCS.glob("*.md"))
    assert {d.name for d in docs} >= {"README.md", "frames.md", "mesh-vector.md",
                                      "excitation.md", "equations.md", "solvers.md",
                                      "modes.md", "conventions.md", "architecture.md"}
    for doc in docs:
        numbers = _headings(doc)
        assert numbers, f"{doc.name}: no numbered section headings"
        duplicates = sorted({n for n in numbers if numbers.count(n) > 1})
        assert not duplicates, f"{doc.name}: section numbers used twice: {duplicates}"


def test_every_docs_citation_resolves_to_a_heading():
    """``docs/<file>.md §n`` (bare ``<file>.md §n`` inside docs/) names an existing file and
    one of its numbered headings; both ends of a range resolve."""
    sections = {d.name: set(_headings(d)) for d in DOCS.glob("*.md")}
    bad, count = [], 0
    for path in _files(SCANNED):
        text = path.read_text(encoding="utf-8")
        in_docs = path.parent == DOCS
        for match in CITATION.finditer(text):
            target, cited = match.group(1), match.group(2)
            where = f"{path.relative_to(REPO)}:{_line(text, match.start())}"
            if target.startswith("docs/"):
                name = target[len("docs/"):]
            elif in_docs and "/" not in target:
                name = target
            else:
                bad.append(f"{where}: {target}{cited.strip()} is not a document of docs/")
                continue
            if name not in sections:
                bad.append(f"{where}: docs/{name} does not exist")
                continue
            for number in NUMBER.finditer(cited):
                for part in filter(None, number.groups()):
                    count += 1
                    if part not in sections[name]:
                        bad.append(f"{where}: docs/{name} has no section {part}")
    assert not bad, "\n".join(bad)
    assert count > 100   # the code cites its design: a vanished pattern must not pass


def test_every_docs_file_reference_exists():
    """A plain reference ``docs/<file>.md`` (without a section) names an existing file."""
    missing = []
    for path in _files(SCANNED):
        text = path.read_text(encoding="utf-8")
        for match in DOC_FILE.finditer(text):
            if not (DOCS / match.group(1)).is_file():
                missing.append(f"{path.relative_to(REPO)}:{_line(text, match.start())}: "
                               f"docs/{match.group(1)}")
    assert not missing, "\n".join(missing)


def _resolve(name: str) -> bool:
    parts = name.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:cut]))
        except ModuleNotFoundError:
            continue
        for attr in parts[cut:]:
            if not hasattr(obj, attr):
                return False
            obj = getattr(obj, attr)
        return True
    return False


@pytest.mark.parametrize("doc", sorted(p.name for p in DOCS.glob("*.md")))
def test_named_code_exists(doc):
    """Every `pipeline.…` name a document gives (in backticks) is an importable module or an
    attribute of one: a reader gets from a section to its code in one hop."""
    names = sorted(set(CODE_NAME.findall((DOCS / doc).read_text(encoding="utf-8"))))
    missing = [n for n in names if not _resolve(n)]
    assert not missing, f"docs/{doc} names code that does not exist: {missing}"


def test_no_citation_of_documents_outside_the_repository():
    """No docstring, comment or document outside docs/ cites the starting design note, the
    research notes, the shared folder or the brief: a clone holds none of them."""
    found = []
    for path in _files(CLEAN):
        if path == Path(__file__).resolve():
            continue   # this file names the patterns it forbids
        text = path.read_text(encoding="utf-8")
        for what, pattern in OUTSIDE.items():
            for match in pattern.finditer(text):
                found.append(f"{path.relative_to(REPO)}:{_line(text, match.start())}: "
                             f"{what} ({match.group(0)!r})")
    assert not found, "\n".join(found)


def test_readme_links_the_design_documents():
    """The top-level README points to docs/README.md."""
    assert "docs/README.md" in (REPO / "README.md").read_text(encoding="utf-8")
