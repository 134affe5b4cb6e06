"""The study and its cases: validated, merged and checked configurations, speed blocks.

:func:`prepare_study` turns a raw study mapping into a :class:`Study`: the base study is
validated against the schema (defaults filled in once, :mod:`pipeline.config.load`), each
entry of ``cases`` is deep-merged onto it and validated again, its physical quantities pass
the plausibility ranges of :mod:`pipeline.study.plausibility` (a unit mistake is refused or
warned about by its own key) and then the semantic checks of :mod:`pipeline.study.checks`,
before any job runs.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

from pipeline.canonical import number_label
from pipeline.config.errors import ConfigError, ConfigWarning
from pipeline.config.load import BASE_CASE, load_schema, merge_case, validate_schema
from pipeline.study.checks import check_case, check_report_study
from pipeline.study.plausibility import check_plausibility
from pipeline.study.speeds import SpeedBlock, speed_block


def format_torque(torque: float) -> str:
    """Label of an input torque in result paths: ``955.0 → '955'``, ``512.5 → '512.5'``
    (:func:`pipeline.canonical.number_label`)."""
    return number_label(torque)




@dataclass(frozen=True)
class Case:
    """One case of a study: its merged, validated and checked configuration.

    Attributes
    ----------
    name : str
    config : dict
        The merged configuration (schema defaults filled in; user units: deg, rpm).
    base_dir : Path
        Folder against which relative file names of the study are resolved.
    """

    name: str
    config: dict
    base_dir: Path

    @property
    def meshes(self) -> list[str]:
        return list(self.config["meshes"])

    @property
    def torques(self) -> list[float]:
        return [float(t) for t in self.config["operating"]["torques"]]

    @property
    def torque_labels(self) -> list[str]:
        return [format_torque(t) for t in self.torques]

    @property
    def speed_blocks(self) -> list[SpeedBlock]:
        return [speed_block(b) for b in self.config["operating"]["speeds_rpm"]]

    def torque(self, label: str) -> float:
        """The input torque [N·m] whose result-path label is ``label``."""
        for value in self.torques:
            if format_torque(value) == label:
                return value
        raise KeyError(f"case '{self.name}' has no torque labelled {label!r}")


@dataclass(frozen=True)
class Study:
    """A validated study: its cases by name (one case ``base`` without ``cases``) and the
    warnings of its plausibility checks (a case's warning only where its value differs from
    the base study's)."""

    cases: dict[str, Case] = field(default_factory=dict)
    base_dir: Path = Path(".")
    warnings: tuple[ConfigWarning, ...] = ()

    def case(self, name: str) -> Case:
        return self.cases[name]


def prepare_study(
    raw: Mapping, base_dir: str | Path = ".", schema: dict | None = None, check: bool = True
) -> Study:
    """Validate a raw study mapping and build its cases.

    Parameters
    ----------
    raw : mapping
        The study as read from YAML (it is not modified).
    base_dir : path
        Folder of the study file: relative file names (STE tables) are resolved against it.
    schema : dict, optional
        The JSON schema (default: ``config/schema.yaml``).
    check : bool
        Run the semantic checks of :func:`check_case` (default True); the plausibility ranges
        of :func:`~pipeline.study.plausibility.check_plausibility` run always.

    Returns
    -------
    Study
        The cases, and the warnings of the plausibility checks (``Study.warnings``).

    Raises
    ------
    ConfigError
        On the first problem found, before anything is computed; its ``warnings`` are the
        warnings found before it.
    """
    schema = load_schema() if schema is None else schema
    base = validate_schema(copy.deepcopy(dict(raw)), schema)
    warnings = list(check_plausibility({k: v for k, v in base.items() if k != "cases"}))
    base_dir = Path(base_dir).resolve()
    overrides = base.pop("cases", {}) or {}
    if not overrides:
        overrides = {BASE_CASE: {}}
    try:
        cases = _build_cases(base, overrides, schema, base_dir, check, warnings)
    except ConfigError as exc:
        exc.warnings = tuple(warnings)  # printed with the error: they may be its cause
        raise
    return Study(cases=cases, base_dir=base_dir, warnings=tuple(warnings))


def _build_cases(base: dict, overrides: Mapping, schema: dict, base_dir: Path, check: bool,
                 warnings: list[ConfigWarning]) -> dict[str, Case]:
    """Merge, validate and check every case; append their new warnings to ``warnings``."""
    seen = {(w.path, repr(w.value)) for w in warnings}
    cases: dict[str, Case] = {}
    for name, override in overrides.items():
        if "cases" in override:
            raise ConfigError(f"cases.{name}.cases", override["cases"], "cases cannot be nested")
        merged = merge_case(base, override)
        merged = validate_schema(merged, schema, case=name)
        merged.pop("cases", None)
        for warning in check_plausibility(merged, case=name):
            if (warning.path, repr(warning.value)) not in seen:
                seen.add((warning.path, repr(warning.value)))
                warnings.append(warning)
        if check:
            for warning in check_case(merged, base_dir, case=name):
                if (warning.path, repr(warning.value)) not in seen:
                    seen.add((warning.path, repr(warning.value)))
                    warnings.append(warning)
        cases[name] = Case(name=name, config=merged, base_dir=base_dir)
    if check:
        check_report_study({name: case.config for name, case in cases.items()})
    return cases


# --------------------------------------------------------------------------------------------
# Semantic checks
# --------------------------------------------------------------------------------------------
