"""Code fingerprints: every ``pipeline`` module a stage's code imports is in its fingerprint,
so that an edit to it reruns the stage (README, "editing a stage's code reruns that stage")."""

from __future__ import annotations

from pathlib import Path

import pytest

from pipeline.provenance import PACKAGE_DIR, STAGE_MODULES, code_fingerprint

from support import imported_files


def _covered(rel: str, entries: tuple[str, ...]) -> bool:
    return any(rel == e or rel.startswith(e.rstrip("/") + "/") for e in entries)


def _files(entries: tuple[str, ...]) -> list[Path]:
    out = []
    for e in entries:
        path = PACKAGE_DIR / e
        out += sorted(path.rglob("*.py")) if path.is_dir() else [path]
    return out


@pytest.mark.parametrize("stage", sorted(s for s in STAGE_MODULES if not s.startswith("ste:")))
def test_fingerprint_covers_every_imported_module(stage):
    """Kind: consistency check of the rerun mechanism. The ste stage's per-method lists are
    exempt by design (an edit to the analytic model must not rerun synthetic meshes: ste.py
    imports each method's modules, but a mesh runs only its own)."""
    entries = STAGE_MODULES[stage]
    missing = set()
    for file in _files(entries):
        missing |= {m for m in imported_files(file) if not _covered(m, entries)}
    assert not missing, f"stage {stage}: add {sorted(missing)} to STAGE_MODULES"


def test_fingerprint_changes_with_the_code(tmp_path, monkeypatch):
    """The fingerprint is a hash of the listed files: a one-byte edit changes it."""
    import pipeline.provenance as prov

    copy = tmp_path / "pipeline"
    for file in _files(STAGE_MODULES["stiffness"]):
        rel = file.relative_to(PACKAGE_DIR)
        (copy / rel).parent.mkdir(parents=True, exist_ok=True)
        (copy / rel).write_bytes((PACKAGE_DIR / rel).read_bytes())
    monkeypatch.setattr(prov, "PACKAGE_DIR", copy)
    before = code_fingerprint("stiffness")
    (copy / "signal/fourier.py").write_text((copy / "signal/fourier.py").read_text() + "\n# edit\n")
    assert code_fingerprint("stiffness") != before
