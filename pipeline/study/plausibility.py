"""Plausibility of the physical quantities of a study: unit mistakes named before the checks.

A study in SI units accepts ``face_width: 30`` as 30 m, ``density: 7.85`` as 7.85 kg/m³ and a
bearing of ``2e5`` N/m: the schema's bounds only say what can be computed. Each rule of
:data:`RANGES` gives a key pattern, its unit, the range of values that can be meant (outside it:
a :class:`~pipeline.config.errors.ConfigError`) and the range of usual values (outside it: a
:class:`~pipeline.config.errors.ConfigWarning`). Both messages name the unit the value looks
like and the value that would fit (:data:`pipeline.config.units.MISTAKES`: mm → m × 1e-3,
N/mm → N/m × 1e3, rad/s → rpm × 60/2π, kN·m → N·m × 1e3, rad → deg × 180/π, % → 1 × 1e-2,
GPa → Pa × 1e9, g/cm³ → kg/m³ × 1e3).

:func:`check_plausibility` runs on every validated case after the schema and before the
semantic checks of :mod:`pipeline.study.checks` (:func:`pipeline.study.cases.prepare_study`),
so that a unit mistake is named by its own key, not by what it breaks downstream (a shaft in
millimetres otherwise ends in a rigid-body-mode count of the bearings). The ranges are
documented in ``config/README.md`` (section "Plausibility ranges and warnings"), generated
from the table by :func:`render_readme`.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any

from pipeline.config.errors import ConfigError, ConfigWarning
from pipeline.config.units import MISTAKES, number, unit_hint, unit_words, with_unit

START, END = "<!-- plausibility:start -->", "<!-- plausibility:end -->"


@dataclass(frozen=True)
class Plausible:
    """One rule: the keys ``pattern`` names, in ``unit``.

    ``pattern`` is a dotted key path where ``*`` stands for any name and ``[]`` for any list
    index (``shafts.*.sections[].outer_diameter``). A value outside ``hard`` (closed interval)
    cannot be meant: an error. A value outside ``usual`` (closed) can be meant but probably is
    a unit mistake: a warning. ``zero_means_none``: 0 is the key's "none" (a bearing term not
    given, a solid shaft) and passes.
    """

    pattern: str
    quantity: str
    unit: str
    usual: tuple[float, float]
    hard: tuple[float, float]
    zero_means_none: bool = False

    def parts(self) -> list[str]:
        out: list[str] = []
        for segment in self.pattern.split("."):
            out += [segment[:-2], "[]"] if segment.endswith("[]") else [segment]
        return out


#: The plausibility rules (SI units; angles in degrees, speeds in rpm).
RANGES: tuple[Plausible, ...] = (
    Plausible("gears.*.module", "a gear module", "m", (2e-4, 0.05), (5e-5, 0.1)),
    Plausible("gears.*.face_width", "a gear face width", "m", (1e-3, 0.5), (1e-4, 2.0)),
    Plausible("gears.*.bore_diameter", "a gear bore diameter", "m", (2e-3, 2.0), (1e-4, 10.0),
              zero_means_none=True),
    Plausible("gears.*.pressure_angle_deg", "a pressure angle", "deg", (12.0, 30.0), (5.0, 35.0)),
    Plausible("gears.*.helix_angle_deg", "a helix angle", "deg", (5.0, 40.0), (1.0, 45.0),
              zero_means_none=True),
    Plausible("gears.*.spiral_angle_deg", "a spiral angle", "deg", (10.0, 50.0), (1.0, 60.0),
              zero_means_none=True),
    Plausible("shafts.*.sections[].outer_diameter", "a shaft diameter", "m", (3e-3, 1.5),
              (5e-4, 5.0)),
    Plausible("shafts.*.sections[].inner_diameter", "a shaft bore diameter", "m", (2e-3, 1.5),
              (1e-4, 5.0), zero_means_none=True),
    Plausible("shafts.*.sections[].length", "a shaft section length", "m", (1e-3, 3.0),
              (1e-4, 20.0)),
    Plausible("materials.*.youngs_modulus", "a Young's modulus", "Pa", (1e9, 1e12), (1e8, 1e13)),
    Plausible("materials.*.shear_modulus", "a shear modulus", "Pa", (4e8, 5e11), (4e7, 5e12)),
    Plausible("materials.*.density", "a density", "kg/m³", (500.0, 25000.0), (10.0, 1e5)),
    Plausible("bearings.*.stiffness.radial", "a bearing stiffness", "N/m", (1e6, 1e11),
              (1e2, 1e13), zero_means_none=True),
    Plausible("bearings.*.stiffness.axial", "a bearing stiffness", "N/m", (1e6, 1e11),
              (1e2, 1e13), zero_means_none=True),
    Plausible("meshes.*.excitation.mean_stiffness", "a mesh stiffness", "N/m", (1e7, 1e10),
              (1e4, 1e12)),
    Plausible("meshes.*.excitation.modifications.*.tip_relief", "a tip relief", "m",
              (1e-7, 3e-4), (0.0, 0.01), zero_means_none=True),
    Plausible("meshes.*.excitation.modifications.*.root_relief", "a root relief", "m",
              (1e-7, 3e-4), (0.0, 0.01), zero_means_none=True),
    Plausible("meshes.*.excitation.modifications.*.tip_relief_length", "a tip relief length",
              "m", (1e-4, 0.05), (1e-6, 0.5)),
    Plausible("meshes.*.excitation.modifications.*.root_relief_length", "a root relief length",
              "m", (1e-4, 0.05), (1e-6, 0.5)),
    Plausible("meshes.*.excitation.modifications.*.runout", "a runout", "m", (1e-7, 2e-4),
              (0.0, 0.01), zero_means_none=True),
    Plausible("meshes.*.excitation.modifications.*.lead_crowning", "a lead crowning", "m",
              (-2e-4, 2e-4), (-2e-3, 2e-3)),
    Plausible("meshes.*.excitation.modifications.*.profile_crowning", "a profile crowning", "m",
              (-2e-4, 2e-4), (-2e-3, 2e-3)),
    Plausible("meshes.*.excitation.misalignment", "a mesh misalignment", "m", (-5e-4, 5e-4),
              (-5e-3, 5e-3)),
    Plausible("meshes.*.misalignment", "a mesh misalignment", "m", (-5e-4, 5e-4),
              (-5e-3, 5e-3)),
    Plausible("meshes.*.damping_ratio", "a damping ratio", "1", (1e-4, 0.2), (0.0, 1.0),
              zero_means_none=True),
    Plausible("damping.mesh_ratio", "a damping ratio", "1", (1e-4, 0.2), (0.0, 1.0),
              zero_means_none=True),
    Plausible("damping.modal_ratio", "a damping ratio", "1", (1e-4, 0.2), (0.0, 1.0),
              zero_means_none=True),
    Plausible("operating.torques[]", "an input torque", "N·m", (1.0, 5e7), (1e-6, 1e10)),
    Plausible("operating.speeds_rpm[].start", "an input speed", "rpm", (1000.0, 1e5),
              (1e-3, 1e6)),
    Plausible("operating.speeds_rpm[].stop", "an input speed", "rpm", (1000.0, 1e5),
              (1e-3, 1e6)),
    Plausible("operating.speeds_rpm[].values[]", "an input speed", "rpm", (1000.0, 1e5),
              (1e-3, 1e6)),
)


def check_plausibility(cfg: Mapping, case: str | None = None) -> tuple[ConfigWarning, ...]:
    """The warnings of a validated study or case; raise on a value that cannot be meant.

    Parameters
    ----------
    cfg : mapping
        A study or merged case, validated against the schema (numbers are numbers).
    case : str, optional
        The case's name, for the messages.

    Raises
    ------
    ConfigError
        On the first value (in the order of :data:`RANGES`) outside its rule's hard range.
    """
    warnings = []
    for rule in RANGES:
        for path, value in _values(cfg, rule.parts(), ""):
            if isinstance(value, bool) or not isinstance(value, int | float):
                continue
            if value == 0 and rule.zero_means_none:
                continue
            if not math.isfinite(value):
                raise ConfigError(path, value, "must be a finite number", case)
            if not _inside(value, rule.hard):
                raise ConfigError(path, value, _hard_reason(rule, value), case)
            if not _inside(value, rule.usual):
                warnings.append(ConfigWarning(path, value, _usual_reason(rule, value), case))
    return tuple(warnings)


def _inside(value: float, bounds: tuple[float, float]) -> bool:
    return bounds[0] <= value <= bounds[1]


def _span(bounds: tuple[float, float], unit: str) -> str:
    return f"{number(bounds[0])} to {with_unit(bounds[1], unit)}"


def _hint(rule: Plausible, value: float) -> str:
    return unit_hint(value, rule.unit, lambda v: _inside(v, rule.usual))


def _hard_reason(rule: Plausible, value: float) -> str:
    """``"30 m is not a gear face width (in metres: 0.0001 to 2 m, usually 0.002 to 0.5 m);
    30 looks like mm; write 0.03"``."""
    hint = _hint(rule, value)
    return (f"{with_unit(value, rule.unit)} is not {rule.quantity} ({unit_words(rule.unit)}: "
            f"{_span(rule.hard, rule.unit)}, usually {_span(rule.usual, rule.unit)})"
            + (f"; {hint}" if hint else ""))


def _usual_reason(rule: Plausible, value: float) -> str:
    """``"unusual for a bearing stiffness (usually 1e+06 to 1e+11 N/m); 2e+05 looks like N/mm;
    write 2e+08 (if 2e+05 N/m is meant, ignore this warning)"``."""
    hint = _hint(rule, value)
    return (f"unusual for {rule.quantity} (usually {_span(rule.usual, rule.unit)})"
            + (f"; {hint}" if hint else "")
            + f" (if {with_unit(value, rule.unit)} is meant, ignore this warning)")


def _values(node: Any, parts: list[str], path: str) -> Iterator[tuple[str, Any]]:
    """(key path, value) of every entry of ``node`` the pattern ``parts`` names."""
    if not parts:
        yield path, node
        return
    head, rest = parts[0], parts[1:]
    if head == "[]":
        if isinstance(node, list):
            for index, item in enumerate(node):
                yield from _values(item, rest, f"{path}[{index}]")
        return
    if not isinstance(node, Mapping):
        return
    keys = list(node) if head == "*" else [head] if head in node else []
    for key in keys:
        yield from _values(node[key], rest, f"{path}.{key}" if path else str(key))


def table() -> str:
    """The markdown table of :data:`RANGES` (config/README.md)."""
    lines = ["| key | unit | usual (outside: a warning) | possible (outside: an error) "
             "| unit mistakes named |", "|---|---|---|---|---|"]
    for rule in RANGES:
        mistakes = ", ".join(f"{m.unit} (× {number(m.factor)})" for m in MISTAKES.get(rule.unit,
                                                                                       ()))
        zero = "; 0: none" if rule.zero_means_none else ""
        lines.append(f"| `{rule.pattern}` | {rule.unit} | {number(rule.usual[0])} to "
                     f"{number(rule.usual[1])} | {number(rule.hard[0])} to "
                     f"{number(rule.hard[1])}{zero} | {mistakes} |")
    return "\n".join(lines)


def render_readme(readme_text: str) -> str:
    """``readme_text`` with :func:`table` between the plausibility markers."""
    head, rest = readme_text.split(START, 1)
    _, tail = rest.split(END, 1)
    return f"{head}{START}\n{table()}\n{END}{tail}"
