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
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path
from typing import Any

import netCDF4  # the writer of every result (xarray's netcdf4 engine imports it anyway)
import numpy as np
import scipy.sparse as sp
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


# ------------------------------------------------------------------------------------ reading

#: provenance attributes every stage result carries (:func:`write_dataset`); a NetCDF file
#: without them was not written by this pipeline
#: the provenance attributes a file must carry to be read as a stage result
REQUIRED_PROVENANCE = ("stage", "pipeline_version", "config_hash")


class ResultFileError(ValueError):
    """A result file a stage cannot use: unreadable (truncated, not NetCDF), foreign (no
    provenance, another stage's, an incompatible version) or inconsistent (a variable missing,
    with other dimensions, dtype or units, NaN where none may be, coordinates that differ from
    another input). The message is one line naming the file, the variable (if any) and how to
    rebuild the file.

    Parameters
    ----------
    file : path of the result file
    variable : str or None
        The offending variable or attribute (None: the file as a whole).
    reason : str
        Why the file is refused.
    stage : str or None
        The stage that writes such files (its Snakemake rule), for the rebuild hint.
    """

    def __init__(self, file: str | Path, variable: str | None, reason: str,
                 stage: str | None = None):
        self.file = str(file)
        self.variable = variable
        self.reason = " ".join(str(reason).split())   # one line
        self.stage = stage
        where = f" variable '{variable}':" if variable else ""
        force = f" (or: snakemake --forcerun {stage})" if stage else ""
        super().__init__(f"{self.file}:{where} {self.reason}; delete it and rerun snakemake "
                         f"to rebuild it{force}")


@dataclass(frozen=True)
class Field:
    """What a reader may assume of one variable (or coordinate) of a stage's result file;
    its units are the registry's (:data:`pipeline.registry.RESULTS`).

    Attributes
    ----------
    dims : tuple of str
        Its dimensions, in order (``()``: a scalar).
    kind : str
        Accepted NumPy dtype kinds: ``f`` float, ``c`` complex, ``iu`` integer, ``UOS`` text.
    finite : bool
        NaN and ±inf are refused (False: NaN marks a value that does not exist, e.g. the
        lines of a parametrically unstable speed).
    index_of : str or None
        The values index this dimension of the file: each must lie in [0, its size / per)
        (the rows and columns of the COO triplets index ``dof``, the input and output nodes
        the nodes of six DoF each).
    per : int
        DoF per index of ``index_of`` (1, or 6 for a node).
    from_zero : bool
        The values start at 0 and increase strictly (the mesh orders of the Fourier lines:
        the first line is the mean, ``k / mesh_periods`` after it).
    """

    dims: tuple[str, ...]
    kind: str = "f"
    finite: bool = True
    index_of: str | None = None
    per: int = 1
    from_zero: bool = False


_TEXT, _INT = "UOS", "iu"


def _fields(dims: tuple[str, ...], kind: str, names: str, finite: bool = True) -> dict:
    return {name: Field(dims, kind, finite) for name in names.split()}


def _triplet_fields(*prefixes: str) -> dict:
    out = {}
    for prefix in prefixes:
        entry = (f"{prefix}_entry",)
        out.update({f"{prefix}_{end}": Field(entry, _INT, index_of="dof")
                    for end in ("row", "col")})
        out.update(_fields(entry, "f", f"{prefix}_value"))
    return out


_ORDER = {"order": Field(("order",), "f", from_zero=True)}
_NODES = {name: Field((), _INT, index_of="dof", per=6) for name in ("input_node", "output_node")}
_MESH_LINES = {
    **_ORDER,
    **_fields(("order",), "c", "mesh_stiffness_harmonic ste_harmonic"),
    **_fields((), "f", "measuring_radius input_torque angle_span fourier_convergence "
                       "fourier_nodes_per_period"),
    **_fields((), _INT, "pinion_teeth"),
}

#: stage -> variable -> :class:`Field`: the variables of each stage's result file that some
#: reader of it uses (the readers' lists are :data:`NEEDS`)
SCHEMA: dict[str, dict[str, Field]] = {
    "ste": {
        **_MESH_LINES,
        **_fields(("driver_torque",), "f", "driver_torque normal_load"),
        **_fields(("pinion_angle",), "f", "pinion_angle"),
        **_fields(("driver_torque", "pinion_angle"), "f", "ste"),
        **_fields(("face_position",), "f", "face_position"),
        **_fields(("driver_torque", "pinion_angle", "face_position"), "f", "face_load"),
        **_fields((), "f", "iso_mesh_stiffness"),
    },
    "stiffness": {
        **_MESH_LINES,
        **_fields(("pinion_angle",), "f", "pinion_angle mesh_stiffness ste"),
        **_fields((), "f", "normal_load mean_mesh_stiffness"),
        **_fields(("face_position",), "f", "face_position"),
        **_fields(("pinion_angle", "face_position"), "f", "face_stiffness face_load"),
    },
    "model": {
        **_triplet_fields("mass", "stiffness", "damping"),
        **_fields(("mesh",), _TEXT, "mesh"),
        **_fields(("shaft",), _TEXT, "shaft"),
        **_fields(("shaft",), "f", "shaft_speed_ratio"),
        **_fields(("mesh",), _INT, "pinion_teeth mesh_face_resolved"),
        **_fields(("mesh",), "f", "normal_load"),
        **_ORDER,
        **_fields(("mesh", "order"), "c", "mesh_stiffness_harmonic ste_harmonic"),
        **_NODES,
        **_fields((), "f", "input_torque"),
        **_fields(("dof",), _INT, "dof"),
    },
    "basis": {
        **_triplet_fields("damping"),
        **_fields(("dof",), _INT, "dof"),
        **_fields(("mode",), "f", "natural_frequency"),
        **_fields(("dof", "mode"), "f", "mode_shape"),
        **_fields(("dof", "rigid_mode"), "f", "rigid_shape"),
    },
    "response": {
        **_fields(("speed",), "f", "speed"),
        **_fields(("bearing",), _TEXT, "bearing"),
        **_fields(("component",), _TEXT, "component"),
        **_fields(("mesh",), _TEXT, "mesh"),
        **_fields(("shaft",), _TEXT, "shaft"),
        **_fields(("speed",), _INT, "stable"),
        **_fields(("speed", "line"), "f", "frequency", finite=False),
        **_fields(("line", "mesh"), "fiu", "mesh_order"),     # integer orders read alike
        **_fields(("line", "shaft"), "fiu", "shaft_order"),
        **_fields(("speed", "mesh"), "f", "mesh_frequency"),
        **_fields(("speed", "mesh"), "f", "minimum_mesh_force contact_margin", finite=False),
        **_fields(("speed", "mesh"), _INT, "contact_loss"),
        **_fields(("speed",), "f", "stability_margin", finite=False),
        **_fields(("bearing", "xyz"), "f", "bearing_position"),
        **_fields(("speed", "bearing", "component", "line"), "c", "bearing_load", finite=False),
        **_fields(("speed", "mesh", "line"), "c", "mesh_force dynamic_transmission_error",
                  finite=False),
    },
}


@dataclass(frozen=True)
class Needs:
    """What one stage reads of another stage's result file.

    Attributes
    ----------
    variables : tuple of str
        Variables (or coordinates) it needs, checked against :data:`SCHEMA`.
    optional : tuple of str
        Variables it uses when present (checked the same way when they are).
    attrs : tuple of str
        Global attributes it needs.
    attrs_with : tuple of (str, str)
        (variable, name): the variable or global attribute ``name`` is needed when the file
        has the optional variable (the Fourier lines of a synthetic excitation come with
        their convergence figures and method).
    """

    variables: tuple[str, ...]
    optional: tuple[str, ...] = ()
    attrs: tuple[str, ...] = ()
    attrs_with: tuple[tuple[str, str], ...] = ()


_MODEL_TRAIN = ("mass_row mass_col mass_value stiffness_row stiffness_col stiffness_value "
                "input_node output_node mesh pinion_teeth shaft shaft_speed_ratio dof").split()
_MODEL_RECORD = ("drive_train", "mesh_geometry", "drive_sense")
_BASIS_MODES = Needs(("damping_row", "damping_col", "damping_value", "natural_frequency",
                      "mode_shape", "rigid_shape", "dof"),
                     attrs=("drive_train", "band_top", "complete", "expected_rigid",
                            "modal_method", "modal_residual", "rigid_report"))

#: (reading stage, stage of the file) -> :class:`Needs`, measured by recording every variable
#: and attribute the stage's compute function looks up in its inputs (small study, every kind
#: of excitation of the default study)
NEEDS: dict[tuple[str, str], Needs] = {
    ("stiffness", "ste"): Needs(
        ("angle_span", "driver_torque", "input_torque", "measuring_radius", "normal_load",
         "pinion_angle", "pinion_teeth", "ste"),
        optional=("order", "mesh_stiffness_harmonic", "ste_harmonic", "fourier_convergence",
                  "fourier_nodes_per_period", "face_load", "face_position",
                  "iso_mesh_stiffness"),
        attrs_with=(("mesh_stiffness_harmonic", "fourier_method"),
                    ("mesh_stiffness_harmonic", "fourier_convergence"),
                    ("mesh_stiffness_harmonic", "fourier_nodes_per_period"),
                    ("mesh_stiffness_harmonic", "ste_harmonic"),
                    ("mesh_stiffness_harmonic", "order"),
                    ("face_load", "face_position"))),
    ("model", "stiffness"): Needs(
        ("mean_mesh_stiffness", "measuring_radius", "mesh_stiffness_harmonic", "normal_load",
         "order", "pinion_teeth", "ste_harmonic"),
        optional=("face_position", "face_stiffness", "face_load", "ste", "pinion_angle"),
        attrs=("mesh",)),
    ("basis", "model"): Needs((*_MODEL_TRAIN, "damping_row", "damping_col", "damping_value"),
                              attrs=_MODEL_RECORD),
    ("modes", "model"): Needs(tuple(_MODEL_TRAIN), attrs=_MODEL_RECORD),
    ("modes", "basis"): _BASIS_MODES,
    ("response", "model"): Needs(
        (*_MODEL_TRAIN, "input_torque", "mesh_face_resolved", "mesh_stiffness_harmonic",
         "normal_load", "order", "ste_harmonic"), attrs=_MODEL_RECORD),
    ("response", "basis"): _BASIS_MODES,
    ("spectra", "response"): Needs(
        ("speed", "bearing", "component", "mesh", "stable", "frequency", "mesh_order",
         "mesh_frequency", "bearing_load", "mesh_force", "dynamic_transmission_error"),
        optional=("shaft", "shaft_order", "bearing_position", "minimum_mesh_force",
                  "contact_margin", "contact_loss", "stability_margin")),
}


def needs(reader: str, stage: str) -> Needs:
    """What the stage ``reader`` reads of a result file of ``stage`` (:data:`NEEDS`)."""
    return NEEDS[(reader, stage)]


def compatible_version(written: str, current: str = __version__) -> bool:
    """A file written by pipeline version ``written`` is read by version ``current``: same
    major and minor version (a patch release does not change the files)."""
    return str(written).split(".")[:2] == str(current).split(".")[:2]


def _open(path: Path, stage: str | None) -> xr.Dataset:
    """The file read into memory, or :class:`ResultFileError` for a file netCDF4 cannot read
    to the end (truncated, not NetCDF, corrupt HDF5 chunks)."""
    if not path.is_file():
        raise ResultFileError(path, None, "no such result file", stage)
    try:
        with xr.open_dataset(path, engine="netcdf4", auto_complex=True) as ds:
            return ds.load()
    except (OSError, RuntimeError, ValueError, KeyError, IndexError, TypeError) as exc:
        what = f"the {stage} stage" if stage else "a stage"
        detail = str(exc).splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise ResultFileError(path, None, f"not a complete result of {what} ({detail})",
                              stage) from exc


def _check_provenance(ds: xr.Dataset, path: Path, stage: str | None) -> None:
    for key in REQUIRED_PROVENANCE:
        if key not in ds.attrs:
            raise ResultFileError(path, key, "attribute missing: a NetCDF file not written by "
                                  "this pipeline (no provenance)", stage)
    if stage is not None and ds.attrs["stage"] != stage:
        raise ResultFileError(path, "stage", f"a result of the {ds.attrs['stage']!r} stage, "
                              f"where one of the {stage!r} stage is read", stage)
    if not compatible_version(ds.attrs["pipeline_version"]):
        raise ResultFileError(path, "pipeline_version", f"written by pipeline version "
                              f"{ds.attrs['pipeline_version']!r}, which this version "
                              f"({__version__}) does not read", stage)


def check_field(ds: xr.Dataset, name: str, field: Field, path: Path, stage: str | None) -> None:
    """Refuse (:class:`ResultFileError`) the variable ``name`` of ``ds`` unless it has the
    dimensions, dtype kind, registry units, (if ``field.finite``) finite values, (if
    ``field.index_of``) indices within that dimension and (if ``field.from_zero``) values
    increasing from 0 of ``field``."""
    if name not in ds.variables:
        raise ResultFileError(path, name, "missing", stage)
    var = ds.variables[name]
    if tuple(var.dims) != field.dims:
        raise ResultFileError(path, name, f"dimensions {tuple(var.dims)}, expected "
                              f"{field.dims}", stage)
    if var.dtype.kind not in field.kind:
        raise ResultFileError(path, name, f"dtype {var.dtype}, expected kind "
                              f"{field.kind!r}", stage)
    units = RESULTS[name].units if name in RESULTS else None
    if units is not None and var.attrs.get("units") != units:
        raise ResultFileError(path, name, f"units {var.attrs.get('units')!r}, expected "
                              f"{units!r}", stage)
    if field.finite and var.dtype.kind in "fc" and not np.all(np.isfinite(var.values)):
        raise ResultFileError(path, name, "NaN or infinite values where none may be", stage)
    if field.index_of is not None:
        size = ds.sizes.get(field.index_of, 0) // field.per
        if var.size and not (var.values.min() >= 0 and var.values.max() < size):
            what = f"dimension {field.index_of!r}" + (f" / {field.per}" if field.per > 1 else "")
            raise ResultFileError(path, name, f"indices outside [0, {size}) of {what}", stage)
    if field.from_zero and var.size and not (var.values[0] == 0
                                             and np.all(np.diff(var.values) > 0)):
        raise ResultFileError(path, name, "values that do not increase from 0", stage)


def check_same(ds: xr.Dataset, path: Path, other: xr.Dataset, names: tuple[str, ...],
               stage: str | None = None) -> None:
    """Refuse (:class:`ResultFileError`) ``ds`` unless each coordinate of ``names`` equals
    that of ``other`` (read from ``other.encoding['source']``): the inputs of one stage must
    describe the same model (e.g. the DoF of a model and a basis file)."""
    source = other.encoding.get("source", "the other input")
    for name in names:
        a, b = ds.get(name), other.get(name)
        if a is None or b is None:
            continue
        if a.shape != b.shape or not np.array_equal(a.values, b.values):
            raise ResultFileError(path, name, f"{a.size} values that differ from the "
                                  f"{b.size} of {source}: the two files are not of one run",
                                  stage)


def read_dataset(path: str | Path, *, stage: str | None = None, require: Needs | None = None,
                 same: dict[str, Any] | None = None) -> xr.Dataset:
    """Open a stage result fully into memory (complex variables restored), checked.

    Parameters
    ----------
    path : path of a file written by :func:`write_dataset`
    stage : str, optional
        The stage that must have written it (attribute ``stage``); with it the file must also
        carry provenance (:data:`REQUIRED_PROVENANCE`) of a compatible pipeline version.
    require : Needs, optional
        What the reader uses (:func:`needs`): each variable is checked against
        ``SCHEMA[stage]`` (:func:`check_field`), each attribute must be present.
    same : dict, optional
        Global attributes that must have these values (e.g. ``{"mesh": "spur"}``).

    Raises
    ------
    ResultFileError
        The file cannot be read to the end, is foreign, or lacks what ``require`` asks.
    """
    path = Path(path)
    ds = _open(path, stage)
    if stage is None:
        return ds
    _check_provenance(ds, path, stage)
    schema = SCHEMA.get(stage, {})
    if require is not None:
        for name in (*require.variables, *(n for n in require.optional if n in ds.variables)):
            check_field(ds, name, schema[name], path, stage)
        for key in require.attrs:
            if key not in ds.attrs:
                raise ResultFileError(path, key, "attribute missing", stage)
        for present, key in require.attrs_with:
            if present in ds.variables and key not in ds.variables and key not in ds.attrs:
                raise ResultFileError(path, key, f"missing (the file has {present!r})", stage)
    for key, value in (same or {}).items():
        if ds.attrs.get(key) != value:
            raise ResultFileError(path, key, f"attribute is {ds.attrs.get(key)!r}, expected "
                                  f"{value!r}", stage)
    return ds


def read_model_and_basis(model: str | Path, basis: str | Path,
                         reader: str) -> tuple[xr.Dataset, xr.Dataset]:
    """The model and basis files a stage ``reader`` (modes, response) uses, checked
    (:func:`read_dataset`) and of one model: the same DoF coordinate."""
    model_ds = read_dataset(model, stage="model", require=needs(reader, "model"))
    basis_ds = read_dataset(basis, stage="basis", require=needs(reader, "basis"))
    check_same(basis_ds, Path(basis), model_ds, ("dof",), "basis")
    check_rigid_shapes(model_ds, basis_ds, Path(basis))
    return model_ds, basis_ds


#: largest ‖K r‖∞ / (max|K| · max|r|) of a rigid shape r of the basis file under the model
#: file's stiffness K [1]; 7e-18 on the small study's model (round-off), 2e-3 for a shape
#: shifted by 1 (tests/result_chain.py)
RIGID_RTOL = 1e-9


def check_rigid_shapes(model_ds: xr.Dataset, basis_ds: xr.Dataset, path: Path) -> None:
    """Refuse (:class:`ResultFileError`) a basis file whose rigid shapes are not zero-energy
    motions of the model file's stiffness matrix (K r ≈ 0, :data:`RIGID_RTOL`): the static
    solution and the modal projection rely on them (``fem.static`` refuses a load that does
    work on them)."""
    n = model_ds.sizes["dof"]
    k = sp.coo_matrix((model_ds["stiffness_value"].values, (model_ds["stiffness_row"].values,
                                                            model_ds["stiffness_col"].values)),
                      shape=(n, n)).tocsr()
    shapes = basis_ds["rigid_shape"].values
    if shapes.size == 0 or k.nnz == 0:
        return
    scale = abs(k).max() * np.abs(shapes).max()
    residual = np.abs(k @ shapes).max() / scale if scale > 0 else np.inf
    if not residual <= RIGID_RTOL:
        raise ResultFileError(path, "rigid_shape", f"not rigid motions of the model file's "
                              f"stiffness (|K r| / (|K| |r|) = {residual:.3g} > {RIGID_RTOL:g})",
                              "basis")


def provenance(ds: xr.Dataset) -> dict[str, str]:
    """The provenance attributes of a stage result."""
    return {key: ds.attrs[key] for key in PROVENANCE_KEYS if key in ds.attrs}
