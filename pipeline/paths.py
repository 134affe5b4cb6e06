"""Result paths of the workflow: one pattern per stage output and the log file of each job.

Infrastructure (it imports nothing of ``pipeline``): the workflow helpers
(:mod:`pipeline.workflow`, the rules) and the stages that read other stages' files (the report)
take their paths from here, so that a stage never imports the workflow.

Result paths (docs/conventions.md §5), with the wildcards ``{case}``, ``{mesh}``, ``{torque}`` (the
input torque label, :func:`pipeline.study.cases.format_torque`) and ``{block}`` (a speed block)::

    results/{case}/ste/{mesh}/T{torque}.nc
    results/{case}/stiffness/{mesh}/T{torque}.nc
    results/{case}/model/T{torque}.nc
    results/{case}/model/drivetrain.png              the drive-train figure of the case
    results/{case}/basis/T{torque}.nc                group damping and mean-system modes
    results/{case}/modes/T{torque}.nc
    results/{case}/modes/T{torque}_critical_modes.png  shapes of the most critical modes
    results/{case}/response/T{torque}/{block}.nc
    results/{case}/spectra/T{torque}/{block}.nc
    results/{case}/export/T{torque}/{block}/         CSV, NetCDF, Nastran loads (export.speeds_rpm)
    results/report/index.html                        the report of the whole study
    results/report/findings.nc                       the worst lines and what drives them
    results/report/findings.csv                      the same findings as a table
    results/report/findings_bearings.csv             overall dynamic level per bearing
    results/{case}/stiffness/{mesh}/ste_stiffness.png  STE, stiffness, load sharing, Harris map
    results/{case}/logs/{stage}/...                  one log per job
"""

from __future__ import annotations

__all__ = ["PATTERNS", "log_pattern"]

#: Path pattern of every stage's output, relative to the workflow's folder.
PATTERNS = {
    "ste": "results/{case}/ste/{mesh}/T{torque}.nc",
    "stiffness": "results/{case}/stiffness/{mesh}/T{torque}.nc",
    "model": "results/{case}/model/T{torque}.nc",
    "model_figure": "results/{case}/model/drivetrain.png",
    "basis": "results/{case}/basis/T{torque}.nc",
    "ste_figure": "results/{case}/stiffness/{mesh}/ste_stiffness.png",
    "modes": "results/{case}/modes/T{torque}.nc",
    "modes_figure": "results/{case}/modes/T{torque}_critical_modes.png",
    "response": "results/{case}/response/T{torque}/{block}.nc",
    "spectra": "results/{case}/spectra/T{torque}/{block}.nc",
    "export": "results/{case}/export/T{torque}/{block}",
    "report": "results/report/index.html",
    "findings": "results/report/findings.nc",
    "findings_csv": "results/report/findings.csv",
    "findings_bearings_csv": "results/report/findings_bearings.csv",
}


def log_pattern(stage: str) -> str:
    """Log file pattern of a stage: its result pattern under ``results/{case}/logs/``."""
    result = PATTERNS[stage].replace("results/{case}/", "results/{case}/logs/", 1)
    stem = result.rsplit(".", 1)[0] if "." in result.rsplit("/", 1)[-1] else result
    return stem + ".log"
