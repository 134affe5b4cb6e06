"""Helpers shared by the tests: repository paths, a small study, a Snakemake runner."""

from __future__ import annotations

import ast
import copy
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import yaml

from pipeline.provenance import PACKAGE_DIR
from pipeline.stages.basis import compute_basis
from pipeline.study.slices import basis_slice

REPO = Path(__file__).resolve().parents[1]
SNAKEFILE = REPO / "Snakefile"
DEFAULT_CONFIG = REPO / "config" / "config.yaml"


def default_config() -> dict:
    """A fresh copy of the default study."""
    with open(DEFAULT_CONFIG, encoding="utf-8") as handle:
        return yaml.safe_load(handle)


def write_yaml(data: dict, path: Path) -> Path:
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return path


def run_snakemake(args: list[str], cwd: Path, check: bool = True,
                  env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    """Run the workflow's Snakemake from ``cwd`` with ``-s`` pointing into the repository
    (``env``: variables set on top of this process's environment)."""
    command = [sys.executable, "-m", "snakemake", "-s", str(SNAKEFILE), "--cores", "2", *args]
    env = {**os.environ, **(env or {})}
    result = subprocess.run(command, cwd=cwd, capture_output=True, text=True, env=env)
    if check and result.returncode != 0:
        raise AssertionError(f"snakemake failed ({result.returncode}):\n{result.stdout}\n"
                             f"{result.stderr}")
    return result


def linear_table(path: Path, teeth: int, torques, points: int = 48, slope_scale: float = 1.0):
    """Write an STE table linear in torque: STE = e(θ) + T·c(θ) (the slope c is returned)."""
    span = 360.0 / teeth
    angles = np.arange(points) * span / points
    phase = np.radians(angles) * teeth
    offset = 2e-6 * np.cos(phase)                            # unloaded error, m
    slope = slope_scale * 1.2e-8 * (1.0 + 0.2 * np.sin(phase))  # m per N·m
    rows = ["# synthetic test table", "torque_Nm,pinion_angle_deg,ste_m"]
    for torque in torques:
        for a, e, c in zip(angles, offset, slope, strict=True):
            rows.append(f"{float(torque):.17g},{float(a):.17g},{float(e + torque * c):.17g}")
    path.write_text("\n".join(rows) + "\n", encoding="utf-8")
    return np.radians(angles), slope


def small_study(tmp: Path) -> dict:
    """The default study made small: two torques, one short speed block, a table case."""
    cfg = default_config()
    cfg["operating"]["torques"] = [500.0, 955.0]
    cfg["operating"]["speeds_rpm"] = [{"name": "nominal", "start": 5900.0, "stop": 6100.0,
                                       "num": 3}]
    cfg["ste"]["points_per_period"] = 32
    cfg["solver"]["harmonics"] = 3
    cfg["modal"] = {"max_frequency": 12000.0, "campbell_speeds_rpm": [0.0, 3000.0, 6000.0, 7000.0]}
    linear_table(tmp / "bevel_ste.csv", cfg["gears"]["bevel_pinion"]["teeth"],
                 [800.0, 1600.0, 2400.0])
    cfg["cases"]["tabulated"] = copy.deepcopy(cfg["cases"]["optimal"])
    cfg["cases"]["tabulated"]["meshes"]["bevel"] = {
        "excitation": {"method": "table", "file": "bevel_ste.csv"}
    }
    return cfg


# ---------------------------------------------------------------- imports of the package's code


def module_file(name: str) -> str | None:
    """File (relative to the package) of the dotted ``pipeline`` module ``name``, or None
    (``pipeline`` itself, or a name that is not a module: a function, a constant)."""
    parts = name.split(".")[1:]
    if not parts:  # ``pipeline`` itself
        return None
    rel = Path(*parts)
    for candidate in (rel.with_suffix(".py"), rel / "__init__.py"):
        if (PACKAGE_DIR / candidate).is_file():
            return candidate.as_posix()
    return None


def import_targets(node: ast.Import | ast.ImportFrom, path: Path) -> set[str]:
    """Files of ``pipeline`` (relative to the package) that one import statement of the file
    ``path`` names: ``from pipeline.gears import geometry`` needs geometry.py, not the package;
    ``from pipeline.signal.lines import order_label`` needs signal/lines.py."""
    package = path.parent.relative_to(PACKAGE_DIR).parts
    names = []
    if isinstance(node, ast.ImportFrom):
        if node.level:
            base = list(package[: len(package) - node.level + 1])
            names.append(".".join(["pipeline", *base, *(node.module or "").split(".")])
                         .rstrip("."))
            names += [f"{names[0]}.{a.name}" for a in node.names]
        elif node.module and node.module.split(".")[0] == "pipeline":
            subs = [f"{node.module}.{a.name}" for a in node.names]
            modules = [s for s in subs if module_file(s)]
            names += modules if len(modules) == len(subs) else [node.module, *modules]
    else:
        names += [a.name for a in node.names if a.name.split(".")[0] == "pipeline"]
    return {f for f in map(module_file, names) if f}


def imported_files(path: Path) -> set[str]:
    """Files of ``pipeline`` (relative to the package) that ``path`` imports, at module level
    or inside functions."""
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import | ast.ImportFrom):
            found |= import_targets(node, path)
    return found


def basis_of(case, label: str, model_ds, modes_up_to: float | None = None):
    """The basis stage's result for a model-stage result (``pipeline.stages.basis.compute_basis`` on
    the case's basis slice; ``modes_up_to`` [Hz] keeps more modes than the band, for tests
    that ask the response for more modes with the study's damping)."""
    return compute_basis(basis_slice(case, label), model_ds, modes_up_to)
