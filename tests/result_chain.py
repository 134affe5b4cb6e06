"""A small chain of real result files (ste → ... → response) written by the stages' command
lines in-process, and the argument lists that rerun each reading stage on copies of its
inputs: the material of tests/test_result_files.py and tests/test_properties_results.py."""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path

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


def build_chain(folder: Path) -> Chain:
    """Run ste, stiffness, model, basis, modes and response on the small study
    (:func:`support.small_study`) into ``folder`` (about 2 s)."""
    study = prepare_study(small_study(folder), folder)
    case, label, block = study.case("optimal"), "500", "nominal"
    files: dict[str, Path] = {}
    slices = {"model": model_slice(case, label), "basis": basis_slice(case, label),
              "modes": modes_slice(case, label), "response": response_slice(case, label, block),
              "spectra": spectra_slice(case, label, block)}
    slices = {k: canonical_json(v) for k, v in slices.items()}
    for mesh in case.meshes:
        files[f"ste:{mesh}"] = folder / f"ste_{mesh}.nc"
        ste.main(["--slice", canonical_json(ste_slice(case, mesh, label)),
                  "--output", str(files[f"ste:{mesh}"])])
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
