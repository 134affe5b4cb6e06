"""Code fingerprints: every ``pipeline`` module a stage's code imports is in its fingerprint,
so that an edit to it reruns the stage (README, "editing a stage's code reruns that stage")."""

from __future__ import annotations

import json
import platform
import subprocess
import sys
from importlib import metadata
from pathlib import Path

import netCDF4
import pytest
import xarray as xr

from pipeline import __version__
from pipeline.canonical import config_hash
from pipeline.io import provenance as attrs_of
from pipeline.io import read_dataset, write_dataset
from pipeline.provenance import PACKAGE_DIR, STAGE_MODULES, code_fingerprint, main
from pipeline.registry import RESULTS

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


# ------------------------------------------------- what a result file records, and its printout


def _result(path: Path, piece: dict) -> Path:
    """A result file of one registered scalar variable, written by :func:`write_dataset`."""
    name = next(iter(RESULTS))
    entry = RESULTS[name]
    ds = xr.Dataset({name: ((), 2.0, {"units": entry.units, "long_name": entry.long_name})})
    return write_dataset(ds, path, stage="stiffness", config_slice=piece, code_fingerprint="fp1")


def test_result_records_versions_of_python_and_libraries(tmp_path):
    """Kind: invariant. A result file records the versions of Python, numpy, scipy, xarray,
    netCDF4 and the netCDF-C and HDF5 libraries, equal to the running ones (importlib.metadata,
    a second reading), next to the version, slice, hash and fingerprint."""
    piece = {"solver": {"method": "harmonic_balance", "tolerance": 1e-10}}
    info = attrs_of(read_dataset(_result(tmp_path / "x.nc", piece)))
    versions = json.loads(info["dependency_versions"])
    assert versions == {"python": platform.python_version(),
                        **{n: metadata.version(n) for n in ("numpy", "scipy", "xarray",
                                                             "netCDF4")},
                        "netcdf-c": netCDF4.__netcdf4libversion__,
                        "hdf5": netCDF4.__hdf5libversion__}
    assert info["pipeline_version"] == __version__
    assert json.loads(info["config_slice"]) == piece
    assert info["config_hash"] == config_hash(piece)
    assert info["code_fingerprint"] == "fp1"


def test_provenance_command_prints_a_result(tmp_path, capsys):
    """Kind: output check. ``python -m pipeline.provenance FILE`` prints the stage, version,
    fingerprint, hash, dependency versions and the slice, pretty-printed (one key a line)."""
    piece = {"solver": {"method": "harmonic_balance", "tolerance": 1e-10}, "torque": "500"}
    path = _result(tmp_path / "x.nc", piece)
    assert main([str(path)]) == 0
    out = capsys.readouterr().out
    lines = out.splitlines()
    assert lines[0] == str(path)
    assert lines[1].split() == ["stage", "stiffness"]
    assert lines[2].split() == ["pipeline", "version", __version__]
    assert lines[3].split() == ["code", "fingerprint", "fp1"]
    assert lines[4].split() == ["config", "hash", config_hash(piece)]
    assert lines[5].split()[:3] == ["dependencies", "python", platform.python_version() + ","]
    assert "numpy" in lines[5] and "netCDF4" in lines[5]
    assert lines[6].strip() == "config slice:"
    assert json.loads("\n".join(lines[7:])) == piece
    assert '    "tolerance": 1e-10' in out


def test_provenance_command_refuses_a_non_result_in_one_line(tmp_path):
    """Kind: error message check, through ``python -m`` (the module's ``__main__``). A CSV
    file, a missing file and a NetCDF file without provenance each get one line on standard
    error; the result among them is still printed; exit status 1."""
    csv = tmp_path / "findings.csv"
    csv.write_text("a,b\n1,2\n")
    bare = tmp_path / "bare.nc"
    xr.Dataset({"v": ((), 1.0)}).to_netcdf(bare, engine="netcdf4")
    good = _result(tmp_path / "x.nc", {"a": 1})
    files = [str(csv), str(tmp_path / "missing.nc"), str(bare), str(good)]
    run = subprocess.run([sys.executable, "-m", "pipeline.provenance", *files],
                         capture_output=True, text=True, cwd=tmp_path)
    assert run.returncode == 1
    errors = run.stderr.strip().splitlines()
    assert errors == [f"error: {csv}: not a NetCDF file; a pipeline result is a NetCDF file "
                      f"under results/",
                      f"error: {tmp_path / 'missing.nc'}: no such file; a pipeline result is "
                      f"a NetCDF file under results/",
                      f"error: {bare}: a NetCDF file without the provenance attributes of a "
                      f"pipeline result (stage, config_slice)"]
    assert run.stdout.splitlines()[0] == str(good)
