"""A small chain of real result files (ste → ... → response) written by the stages' command
lines in-process, and the argument lists that rerun each reading stage on copies of its
inputs: the material of tests/test_result_files.py and tests/test_properties_results.py."""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from pipeline.canonical import canonical_json
from pipeline.stages import basis, model, modes, response, spectra, ste, stiffness
from pipeline.study.cases import prepare_study
from pipeline.study.slices import (
    basis_slice,
    model_slice,
    modes_slice,
    response_slice,
    spectra_slice,
    ste_slice,
    stiffness_slice,
)

from support import small_study

#: reading stage -> its command line's main
MAINS = {"stiffness": stiffness.main, "model": model.main, "basis": basis.main,
         "modes": modes.main, "response": response.main, "spectra": spectra.main}

#: reading stage -> (option, stage of the file read) of each input (``model``: one per mesh)
INPUTS = {"stiffness": (("--ste", "ste:spur"),),
          "model": (("--stiffness", "stiffness:spur"), ("--stiffness", "stiffness:bevel")),
          "basis": (("--model", "model"),),
          "modes": (("--model", "model"), ("--basis", "basis")),
          "response": (("--model", "model"), ("--basis", "basis")),
          "spectra": (("--input", "response"),)}


@dataclass(frozen=True)
class Chain:
    """The files of one small run (optimal case, 500 N*m, block ``nominal``).

    Attributes
    ----------
    files : dict
        ``ste:spur``, ``stiffness:bevel``, ``model``, ... -> path.
    slices : dict
        Reading stage -> canonical JSON of its config slice.
    """

    files: dict[str, Path]
    slices: dict[str, str]

    def argv(self, stage: str, output: Path, replaced: dict[str, Path] | None = None) -> list:
        """Command line of ``stage`` on the chain's inputs (``replaced``: key -> other file),
        writing ``output``."""
        replaced = replaced or {}
        out = ["--slice", self.slices[stage], "--output", str(output)]
        for option, key in INPUTS[stage]:
            path = str(replaced.get(key, self.files[key]))
            if option == "--stiffness":   # one option, MESH=FILE items (nargs="+")
                out += [option] * (option not in out) + [f"{key.split(':')[1]}={path}"]
            else:
                out += [option, path]
        return out

    def copies(self, stage: str, folder: Path) -> dict[str, Path]:
        """Copies in ``folder`` of the input files of ``stage`` (key -> copy)."""
        out = {}
        for _, key in INPUTS[stage]:
            out[key] = Path(shutil.copy(self.files[key], folder / f"{key.replace(':', '_')}.nc"))
        return out


def build_chain(folder: Path, case_name: str = "optimal") -> Chain:
    """Run ste, stiffness, model, basis, modes and response on one case of the small study
    (:func:`support.small_study`: ``optimal`` synthetic, ``designed`` analytic with a
    face-resolved bevel mesh, ``tabulated`` with an STE table) into ``folder`` (2 to 4 s)."""
    study = prepare_study(small_study(folder), folder)
    case, label, block = study.case(case_name), "500", "nominal"
    files: dict[str, Path] = {}
    slices = {"model": model_slice(case, label), "basis": basis_slice(case, label),
              "modes": modes_slice(case, label), "response": response_slice(case, label, block),
              "spectra": spectra_slice(case, label, block)}
    slices = {k: canonical_json(v) for k, v in slices.items()}
    for mesh in case.meshes:
        files[f"ste:{mesh}"] = folder / f"ste_{mesh}.nc"
        table = case.config["meshes"][mesh]["excitation"].get("file")
        ste.main(["--slice", canonical_json(ste_slice(case, mesh, label)),
                  "--output", str(files[f"ste:{mesh}"]),
                  *(["--table", str(folder / table)] if table else [])])
        files[f"stiffness:{mesh}"] = folder / f"stiffness_{mesh}.nc"
        slices["stiffness"] = canonical_json(stiffness_slice(case, mesh, label))
        stiffness.main(["--slice", slices["stiffness"], "--ste", str(files[f"ste:{mesh}"]),
                        "--output", str(files[f"stiffness:{mesh}"])])
    slices["stiffness"] = canonical_json(stiffness_slice(case, "spur", label))
    chain = Chain(files, slices)
    for stage in ("model", "basis", "modes", "response"):
        files[stage] = folder / f"{stage}.nc"
        MAINS[stage](chain.argv(stage, files[stage]))
    return chain


#: file-level mutations (:func:`mutate_file`) and variable-level ones (:func:`mutate_variable`)
FILE_MUTATIONS = ("truncate", "not_netcdf", "no_provenance", "other_stage", "other_version")
VARIABLE_MUTATIONS = ("delete", "dims", "dtype", "units", "nan", "shift")


def _rewrite(ds: xr.Dataset, path: Path) -> None:
    """Write ``ds`` over ``path`` as it is (no checks: a foreign or damaged result)."""
    ds.to_netcdf(path, engine="netcdf4", auto_complex=True)


def _load(path: Path) -> xr.Dataset:
    with xr.open_dataset(path, engine="netcdf4", auto_complex=True) as ds:
        return ds.load()


def mutate_file(path: Path, kind: str) -> None:
    """Damage the result ``path`` as a whole, in place: cut it to half its bytes, replace it by
    text, strip its provenance, or claim another stage or pipeline version."""
    if kind == "truncate":
        data = path.read_bytes()
        path.write_bytes(data[: len(data) // 2])
        return
    if kind == "not_netcdf":
        path.write_text("speed,load\n1,2\n", encoding="utf-8")
        return
    ds = _load(path)
    if kind == "no_provenance":
        ds.attrs = {k: v for k, v in ds.attrs.items()
                    if k not in ("stage", "pipeline_version", "config_hash")}
    elif kind == "other_stage":
        ds.attrs["stage"] = "spectra" if ds.attrs["stage"] != "spectra" else "model"
    elif kind == "other_version":
        ds.attrs["pipeline_version"] = "9.0.0"
    else:
        raise ValueError(kind)
    _rewrite(ds, path)


def mutate_variable(path: Path, name: str, kind: str) -> bool:
    """Change the variable ``name`` of the result ``path`` in place: delete it, give it other
    dimensions, another dtype or units, a NaN, or shifted values (a coordinate of another
    run). Returns False (file untouched) when ``kind`` does not apply to it (NaN in text,
    other dimensions of an index coordinate)."""
    ds = _load(path)
    var = ds.variables[name]
    values = var.values
    if kind == "delete":
        ds = ds.drop_vars(name)
    elif kind == "units":
        ds[name].attrs["units"] = "furlong"
    elif kind == "dims":
        if name in ds.dims:   # an index coordinate cannot leave its dimension in xarray
            return False
        if var.ndim >= 2:
            new = var.transpose(*reversed(var.dims))
        elif var.ndim == 1:
            new = xr.Variable((f"{var.dims[0]}_other",), values, var.attrs)
        else:
            new = xr.Variable(("extra",), values[None], var.attrs)
        ds = ds.drop_vars(name).assign({name: new})
    elif kind == "dtype":
        swap = {"f": np.int64, "c": np.float64, "i": np.float64, "u": np.float64}
        target = swap.get(values.dtype.kind)
        new_values = (values.real if values.dtype.kind == "c" else values).astype(target) \
            if target is not None else np.zeros(values.shape)
        ds = _replace(ds, name, new_values)
    elif kind == "nan":
        if values.dtype.kind not in "fc" or values.size == 0:
            return False
        values = values.copy()
        values.flat[0] = np.nan
        ds = _replace(ds, name, values)
    elif kind == "shift":
        if values.dtype.kind not in "fiuc":
            return False
        ds = _replace(ds, name, values + values.dtype.type(1))
    else:
        raise ValueError(kind)
    _rewrite(ds, path)
    return True


def _replace(ds: xr.Dataset, name: str, values: np.ndarray) -> xr.Dataset:
    """``ds`` with the values of ``name`` replaced (dims and attributes kept, the stored
    encoding dropped so that the new dtype is written)."""
    var = ds.variables[name]
    new = xr.Variable(var.dims, values, var.attrs)
    if name in ds.dims:
        return ds.assign_coords({name: new})
    return ds.drop_vars(name).assign({name: new})


def drop_attribute(path: Path, key: str) -> None:
    """Remove the global attribute ``key`` of the result ``path``, in place."""
    ds = _load(path)
    del ds.attrs[key]
    _rewrite(ds, path)
