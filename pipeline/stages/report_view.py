"""What the report shows: the cases, the reference case, the torques, the speed per case and
torque, the bearings and components (``report.*``, chosen by :func:`select_view`).

The choice is a pure function of the report's study summary
(:func:`pipeline.workflow.report_study`: per case its name, torque labels and merged config)
and of the worst findings (:func:`worst_findings` of ``results/report/findings.nc``,
:mod:`pipeline.stages.findings`). Rules, per case shown:

* speeds: ``report.speeds_rpm`` = ``worst`` (default) is the speed of the case's worst finding
  (its first row in the findings), or of the study's worst finding when the case has none
  among the findings; a listed speed v [rpm] selects the computed speed s of the case nearest
  to it, argmin_s |s − v| over every speed block (ties: the first block). Whenever the speed
  shown differs from the one asked for by more than :data:`SPEED_TOLERANCE` a note says so;
* torques: ``report.torques`` = ``all`` (default) maps every torque (torque × speed maps) and
  shows the spectra at the worst finding's torque (the nearest torque of the case when the
  case lacks it, noted); a list sets both;
* bearings and components: ``report.bearings`` (all: every bearing of the case) and
  ``report.components``;
* study-wide: ``report.cases`` (all: every case by name) in their listed order and
  ``report.reference_case`` (empty: the first of them); the comparison shows, the reference
  first, the reference
  case's spectra points, every other case at the computed speed nearest to the reference's
  speed at the same torque (the nearest torque when it lacks it, noted), on the reference's
  bearings that every compared case has and its components.

Without a findings file or with no finding (no line above the noise floor) the worst speed and
torque fall back to the middle speed of the last block and the top torque, noted.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import xarray as xr

from pipeline.canonical import number_label
from pipeline.study.speeds import speed_block

__all__ = ["CaseView", "Comparison", "ReportView", "SPEED_TOLERANCE", "SpectraPoint", "Worst",
           "select_view", "worst_findings"]

#: a listed speed is "the" computed speed within this distance, rpm (the spectra and export
#: keys' tolerance)
SPEED_TOLERANCE = 0.005


@dataclass(frozen=True)
class Worst:
    """A finding's where and what (one row of ``findings.nc``).

    Attributes
    ----------
    case : str
    torque : float
        Input torque, N·m.
    speed_rpm : float
        Input speed of the line's peak, rpm (a computed speed of ``block``).
    block : str
    what : str
        Bearing, component, order and level, for the notes.
    """

    case: str
    torque: float
    speed_rpm: float
    block: str
    what: str


@dataclass(frozen=True)
class SpectraPoint:
    """One operating point whose spectra are shown: torque label, speed block and computed
    input speed [rpm]."""

    torque: str
    block: str
    speed_rpm: float


@dataclass(frozen=True)
class CaseView:
    """What a case's section shows.

    Attributes
    ----------
    name : str
    points : tuple of SpectraPoint
        Spectra and time histories, one set per point; their torques also draw the order
        tracks and speed × frequency maps.
    map_torques : tuple of str
        Torque labels of the torque × speed maps.
    bearings, components : tuple of str
    """

    name: str
    points: tuple[SpectraPoint, ...]
    map_torques: tuple[str, ...]
    bearings: tuple[str, ...]
    components: tuple[str, ...]

    @property
    def point_torques(self) -> tuple[str, ...]:
        """The distinct torque labels of :attr:`points`, in order."""
        return tuple(dict.fromkeys(p.torque for p in self.points))


@dataclass(frozen=True)
class Comparison:
    """One overlay of the cases: the point of each compared case, the reference first."""

    points: tuple[tuple[str, SpectraPoint], ...]

    @property
    def reference(self) -> SpectraPoint:
        return self.points[0][1]


@dataclass(frozen=True)
class ReportView:
    """Every choice of the report (:func:`select_view`).

    Attributes
    ----------
    cases : tuple of CaseView
        The cases shown, in order.
    reference_case : str
    comparisons : tuple of Comparison
        Empty with fewer than two cases shown.
    comparison_bearings, comparison_components : tuple of str
    notes : tuple of str
        Every substitution (a speed or torque shown instead of the one asked for, a fallback).
    """

    cases: tuple[CaseView, ...]
    reference_case: str
    comparisons: tuple[Comparison, ...]
    comparison_bearings: tuple[str, ...]
    comparison_components: tuple[str, ...]
    notes: tuple[str, ...]

    def case(self, name: str) -> CaseView:
        for view in self.cases:
            if view.name == name:
                return view
        raise KeyError(f"case {name!r} is not shown; shown: {[c.name for c in self.cases]}")


def worst_findings(ds: xr.Dataset) -> tuple[Worst, ...]:
    """The findings of ``findings.nc`` as :class:`Worst`, worst first (the file's order)."""
    out = []
    for i in range(ds.sizes.get("finding", 0)):
        what = (f"bearing {ds['finding_bearing'].values[i]} {ds['finding_component'].values[i]}"
                f" {ds['finding_order_label'].values[i]}, "
                f"{float(ds['finding_level_db'].values[i]):.1f} dB")
        out.append(Worst(case=str(ds["finding_case"].values[i]),
                         torque=float(ds["finding_torque"].values[i]),
                         speed_rpm=float(ds["finding_speed"].values[i]),
                         block=str(ds["finding_block"].values[i]), what=what))
    return tuple(out)


def _speeds(config: Mapping) -> list[tuple[str, np.ndarray]]:
    return [(b["name"], np.asarray(speed_block(b).speeds_rpm, float))
            for b in config["operating"]["speeds_rpm"]]


def nearest_speed(config: Mapping, speed_rpm: float) -> tuple[str, float]:
    """(block, computed speed [rpm]) of the case ``config`` nearest to ``speed_rpm``
    (argmin over every block; ties: the first)."""
    best = None
    for name, speeds in _speeds(config):
        i = int(np.argmin(np.abs(speeds - speed_rpm)))
        if best is None or abs(speeds[i] - speed_rpm) < abs(best[1] - speed_rpm):
            best = (name, float(speeds[i]))
    return best


def _nearest_torque(labels: Sequence[str], torque: float) -> str:
    values = np.array([float(t) for t in labels])
    return labels[int(np.argmin(np.abs(values - torque)))]


def _fallback(case: Mapping) -> Worst:
    """Middle speed of the last block at the top torque (the report's pick without findings)."""
    name, speeds = _speeds(case["config"])[-1]
    return Worst(case=case["name"], torque=float(case["torques"][-1]),
                 speed_rpm=float(speeds[len(speeds) // 2]), block=name,
                 what="no finding: the middle speed of the last block at the top torque")


def _case_view(case: Mapping, worst: Worst, notes: list[str]) -> CaseView:
    name, cfg, labels = case["name"], case["config"], list(case["torques"])
    report = cfg["report"]
    if report["torques"] == "all":
        wanted = number_label(worst.torque)
        spectra_torques = [wanted if wanted in labels else _nearest_torque(labels, worst.torque)]
        if spectra_torques[0] != wanted:
            notes.append(f"case {name}: the worst finding's torque {wanted} N·m is not computed; "
                         f"shown at the nearest torque {spectra_torques[0]} N·m")
        map_torques = labels
    else:
        spectra_torques = [number_label(float(t)) for t in report["torques"]]
        map_torques = spectra_torques
    if report["speeds_rpm"] == "worst":
        asked = [(worst.speed_rpm, f"the speed of the worst finding ({worst.case}: {worst.what})")]
    else:
        asked = [(float(v), "report.speeds_rpm") for v in report["speeds_rpm"]]
    points = []
    for speed, source in asked:
        block, shown = nearest_speed(cfg, speed)
        if abs(shown - speed) > SPEED_TOLERANCE:
            notes.append(f"case {name}: {source} {speed:g} rpm is not a computed speed; shown "
                         f"at the nearest computed speed {shown:g} rpm (block {block})")
        points += [SpectraPoint(torque=t, block=block, speed_rpm=shown) for t in spectra_torques]
    bearings = (list(cfg["bearings"]) if report["bearings"] == "all"
                else list(report["bearings"]))
    return CaseView(name=name, points=tuple(points), map_torques=tuple(map_torques),
                    bearings=tuple(bearings), components=tuple(report["components"]))


def select_view(cases: Sequence[Mapping], worst: Sequence[Worst]) -> ReportView:
    """The report's choices (module docstring) from the study summary's ``cases`` (each a
    mapping with ``name``, ``torques`` (labels) and ``config``, the merged case config) and
    the findings ``worst``, worst first. The configuration is checked before any job runs
    (:func:`pipeline.study.checks.check_report_study`), so every name and torque exists."""
    by_name = {c["name"]: c for c in cases}
    first = sorted(by_name)[0]
    report = by_name[first]["config"]["report"]
    names = sorted(by_name) if report["cases"] == "all" else list(report["cases"])
    reference = report["reference_case"] or names[0]
    others = [n for n in names if n != reference]
    notes: list[str] = []
    if not worst:
        notes.append("no finding (no line above the noise floor, or no findings file): the "
                     "middle speed of the last block and the top torque stand for the worst")
    views = []
    for name in names:
        own = next((w for w in worst if w.case == name), worst[0] if worst else None)
        steered = by_name[name]["config"]["report"]
        by_worst = steered["speeds_rpm"] == "worst" or steered["torques"] == "all"
        if own is not None and own.case != name and by_worst:
            notes.append(f"case {name}: none of its lines is among the findings; the study's "
                         f"worst finding (case {own.case}) sets its speed and torque")
        views.append(_case_view(by_name[name], own or _fallback(by_name[name]), notes))
    ref_view = views[names.index(reference)]
    comparisons: list[Comparison] = []
    bearings: list[str] = []
    if len(views) > 1:
        for point in ref_view.points:
            row = [(reference, point)]
            for name in others:
                labels = list(by_name[name]["torques"])
                torque = (point.torque if point.torque in labels
                          else _nearest_torque(labels, float(point.torque)))
                if torque != point.torque:
                    notes.append(f"comparison: case {name} has no torque {point.torque} N·m; "
                                 f"compared at {torque} N·m")
                block, shown = nearest_speed(by_name[name]["config"], point.speed_rpm)
                if abs(shown - point.speed_rpm) > SPEED_TOLERANCE:
                    notes.append(f"comparison: case {name} at its nearest computed speed "
                                 f"{shown:g} rpm for {point.speed_rpm:g} rpm")
                row.append((name, SpectraPoint(torque=torque, block=block, speed_rpm=shown)))
            comparisons.append(Comparison(points=tuple(row)))
        common = set.intersection(*(set(by_name[n]["config"]["bearings"]) for n in names))
        bearings = [b for b in ref_view.bearings if b in common]
        if len(bearings) < len(ref_view.bearings):
            notes.append("comparison: bearings not in every compared case left out: "
                         + ", ".join(b for b in ref_view.bearings if b not in common))
    return ReportView(cases=tuple(views), reference_case=reference,
                      comparisons=tuple(comparisons), comparison_bearings=tuple(bearings),
                      comparison_components=ref_view.components if len(views) > 1 else (),
                      notes=tuple(dict.fromkeys(notes)))
