"""The units of the study keys and the unit mistakes a value can show.

Every number of ``config/schema.yaml`` carries its unit in ``x-unit`` (SI, except angles in
degrees and speeds in rpm). :data:`MISTAKES` lists, per unit asked, the units a user writes by
mistake and the factor that converts a value of that unit into the unit asked
(``value_asked = value_given × factor``): a module of 3 "looks like millimetres" because
3 × 1e-3 m = 0.003 m is a module. :func:`unit_hint` picks the first mistake whose converted
value fits a range; the schema's range messages (:mod:`pipeline.config.load`) and the
plausibility checks (:mod:`pipeline.study.plausibility`) share it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass


@dataclass(frozen=True)
class Mistake:
    """A unit written instead of the one asked: ``value_asked = value_given × factor``."""

    unit: str       # the unit the value looks like, e.g. "mm"
    factor: float   # its value in the unit asked per unit given, e.g. 1e-3 (mm → m)


#: Unit asked → the units commonly written instead, most likely first.
MISTAKES: dict[str, tuple[Mistake, ...]] = {
    "m": (Mistake("mm", 1e-3), Mistake("µm", 1e-6)),
    "Pa": (Mistake("GPa", 1e9), Mistake("MPa", 1e6), Mistake("psi", 6894.757)),
    "kg/m³": (Mistake("g/cm³", 1e3), Mistake("t/mm³", 1e12)),
    "N/m": (Mistake("N/mm", 1e3), Mistake("N/µm", 1e6)),
    "N·m": (Mistake("kN·m", 1e3), Mistake("N·mm", 1e-3)),
    "N·m/rad": (Mistake("N·mm/rad", 1e-3),),
    "rpm": (Mistake("rad/s", 60.0 / (2.0 * math.pi)), Mistake("Hz", 60.0)),
    "deg": (Mistake("rad", 180.0 / math.pi),),
    "1": (Mistake("%", 1e-2),),
    "kg": (Mistake("g", 1e-3),),
    "kg·m²": (Mistake("kg·mm²", 1e-6),),
    "Hz": (Mistake("rpm", 1.0 / 60.0),),
}

#: How a message names the unit asked ("in metres"); other units: "in <unit>".
UNIT_WORDS = {"m": "in metres", "Pa": "in pascals", "kg/m³": "in kg/m³", "N/m": "in N/m",
              "N·m": "in N·m", "rpm": "in rpm", "deg": "in degrees",
              "1": "a ratio, not a percentage", "kg": "in kilograms", "s": "in seconds",
              "Hz": "in hertz"}


def unit_words(unit: str | None) -> str:
    """``"in metres"``: how a message names the unit asked."""
    return UNIT_WORDS.get(unit or "", f"in {unit}")


def number(value: float) -> str:
    """A value as the user should write it: 4 significant digits (``0.003``, ``2.06e+11``)."""
    return f"{value:.4g}"


def with_unit(value: float, unit: str | None) -> str:
    """``0.1 m``; a dimensionless value or one without unit stays bare."""
    return number(value) if unit in (None, "", "1") else f"{number(value)} {unit}"


def unit_hint(value: float, unit: str | None, fits: Callable[[float], bool]) -> str:
    """``"3 looks like mm; write 0.003"``: the first mistake of ``unit`` whose converted value
    ``fits``, or ``""`` when none does (or the value is not a finite number)."""
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        return ""
    for mistake in MISTAKES.get(unit or "", ()):
        converted = value * mistake.factor
        if fits(converted):
            return f"{number(value)} looks like {mistake.unit}; write {number(converted)}"
    return ""
