"""Reading and writing stage datasets (xarray → NetCDF-4) with units and provenance.

Every stage writes its result through :func:`write_dataset`, which

- refuses a data variable or coordinate without ``units`` and ``long_name`` attributes, a
  name that is not in the registry (:mod:`pipeline.registry`), and a registered name with
  other units;
- attaches provenance (:data:`PROVENANCE_KEYS`; ``python -m pipeline.provenance FILE`` prints
  it): the package version, the stage, the canonical JSON of the config slice the stage read
  (solver settings included, every default filled in) and its SHA-256, the fingerprint of the
  stage's code, and the versions of Python and of the libraries that computed and wrote the
  numbers (:func:`dependency_versions`); no time stamp, so that a rerun of the same study with
  the same code writes identical attributes;
- writes complex variables with ``auto_complex=True`` (a netCDF-4 compound type of two
  doubles, ``r`` and ``i``, which netCDF4-python and xarray read back as complex; the
  attribute ``complex_encoding`` says so in a file that has one);
- compresses numeric variables (HDF5 byte shuffle, then zlib level 4: 5 % smaller than zlib
  alone on the response files, whose random doubles compress little; zero and NaN blocks
  shrink to almost nothing). Measured on the default model's response file (21 speeds,
  benchmarks/bench_sizes.py), kB per speed: shuffle + zlib 1 / 4 / 9: 52.9 / 52.6 / 51.5; zlib
  4 without shuffle 55.3; shuffle + zstd 9 or bzip2 9 (HDF5 plugins other readers may lack)
  55.0 and 56.5; the line amplitudes' mantissas are close to random, so no setting pays
  more than 2 %;
- writes to a temporary file in the target folder (``.NAME.XXXXXXXX.tmp``) and renames it,
  so that a failure leaves no partial file; a write first removes the temporary files an
  earlier, killed write of the same result left (SIGKILL runs no clean-up; every result has
  one writer, its job, which Snakemake's lock keeps to one run at a time).
"""

from __future__ import annotations

import glob
import os
import platform
import tempfile
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from pipeline import __version__
from pipeline.canonical import canonical_json, config_hash
from pipeline.registry import RESULTS

#: the provenance attributes of every result file (:func:`write_dataset`)
PROVENANCE_KEYS = ("stage", "pipeline_version", "config_slice", "config_hash",
                   "code_fingerprint", "dependency_versions")

#: distributions whose versions a result records (they compute or write its numbers)
DEPENDENCIES = ("numpy", "scipy", "xarray", "netCDF4")


def dependency_versions() -> dict[str, str]:
    """Versions of Python, :data:`DEPENDENCIES` and the netCDF-C and HDF5 libraries that
    netCDF4-python links (the file format's writers)."""
    import netCDF4  # imported by xarray's netCDF-4 writer anyway

    versions = {"python": platform.python_version()}
    versions.update({name: metadata.version(name) for name in DEPENDENCIES})
    versions["netcdf-c"] = netCDF4.__netcdf4libversion__
    versions["hdf5"] = netCDF4.__hdf5libversion__
    return versions


class MissingUnitsError(ValueError):
    """A variable or coordinate was about to be written without units or long name."""


class RegistryError(MissingUnitsError):
    """A variable or coordinate was about to be written under a name the registry
    (:data:`pipeline.registry.RESULTS`) does not hold, or with units other than its entry's."""


def check_metadata(ds: xr.Dataset) -> None:
    """Check units and long names of every variable and coordinate of ``ds``.

    Raises
    ------
    MissingUnitsError
        A variable or coordinate without ``units``/``long_name``.
    RegistryError
        A variable or coordinate whose name is not in the registry, or whose units differ from
        its entry.
    """
    for name, var in list(ds.data_vars.items()) + list(ds.coords.items()):
        for attr in ("units", "long_name"):
            value = var.attrs.get(attr)
            if not isinstance(value, str) or not value.strip():
                raise MissingUnitsError(f"variable '{name}' has no '{attr}' attribute; results "
                                        f"without units are refused")
        entry = RESULTS.get(str(name))
        if entry is None:
            raise RegistryError(f"variable '{name}' is not in the registry of result names "
                                f"(pipeline.registry.RESULTS); register it with its units and "
                                f"long name before writing it")
        if var.attrs["units"] != entry.units:
            raise RegistryError(f"variable '{name}' has units '{var.attrs['units']}' but the "
                                f"registry says '{entry.units}'")


def umask_mode(mode: int = 0o666) -> int:
    """``mode`` less the process umask: the permissions ``open()`` would give a new file
    (a temporary file from :func:`tempfile.mkstemp` is 0600 whatever the umask)."""
    mask = os.umask(0)
    os.umask(mask)
    return mode & ~mask


def write_dataset(
    ds: xr.Dataset,
    path: str | Path,
    *,
    stage: str,
    config_slice: Any,
    code_fingerprint: str = "",
) -> Path:
    """Write a stage result with provenance, atomically.

    Parameters
    ----------
    ds : xarray.Dataset
        The result; every variable and coordinate must carry ``units`` and ``long_name``.
    path : path of the NetCDF file to write
    stage : str
        Name of the stage (``ste``, ``stiffness``, ...).
    config_slice : JSON-serialisable
        The configuration slice the stage read.
    code_fingerprint : str
        Fingerprint of the stage's code (:func:`pipeline.provenance.code_fingerprint`).
    """
    check_metadata(ds)
    out = ds.copy()
    out.attrs.update(
        {
            "title": f"gearbox-noise {stage} stage result",
            "stage": stage,
            "pipeline_version": __version__,
            "config_slice": canonical_json(config_slice),
            "config_hash": config_hash(config_slice),
            "code_fingerprint": code_fingerprint,
            "dependency_versions": canonical_json(dependency_versions()),
        }
    )
    if any(np.iscomplexobj(var) for var in out.variables.values()):
        out.attrs["complex_encoding"] = ("complex variables are netCDF-4 compound types {r, i} "
                                         "(xarray auto_complex=True); values are one-sided "
                                         "complex peak amplitudes x(t) = Re sum_l X_l "
                                         "exp(i 2 pi f_l t)")
    encoding = {}
    for name, var in out.variables.items():
        if np.issubdtype(var.dtype, np.number) and var.ndim > 0:
            encoding[name] = {"zlib": True, "complevel": 4, "shuffle": True}
        if name in out.dims and np.issubdtype(var.dtype, np.floating):
            encoding.setdefault(name, {})["_FillValue"] = None  # CF: no fill in coordinates
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    for stale in glob.glob(os.path.join(glob.escape(str(path.parent)),
                                        f".{glob.escape(path.name)}.*.tmp")):
        os.remove(stale)   # left by a killed write of this result (module docstring)
    handle, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(handle)
    try:
        out.to_netcdf(tmp, engine="netcdf4", encoding=encoding, auto_complex=True)
        os.chmod(tmp, umask_mode())   # mkstemp makes 0600; a result is shared like a CSV
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    return path


def read_dataset(path: str | Path) -> xr.Dataset:
    """Open a stage result fully into memory (complex variables restored)."""
    with xr.open_dataset(path, engine="netcdf4", auto_complex=True) as ds:
        return ds.load()


def provenance(ds: xr.Dataset) -> dict[str, str]:
    """The provenance attributes of a stage result."""
    return {key: ds.attrs[key] for key in PROVENANCE_KEYS if key in ds.attrs}
