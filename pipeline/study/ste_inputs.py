"""Typed inputs of the ``ste`` stage: a ste slice turned once into frozen dataclasses (SI).

:func:`ste_inputs` is the one entry point: it turns a config slice
(:func:`pipeline.study.slices.ste_slice`) into :class:`SteInputs`, the pair's measuring
geometry (:class:`MeasuringGeometry`), the excitation of its method and the ``ste`` settings,
at the config boundary (degrees → radians). The stage (:func:`pipeline.stages.ste.compute_ste`)
calls it once and the physics it calls never sees a dict; the configuration checks
(:mod:`pipeline.study.checks`) use the same per-method conversions, so a check runs what the
stage runs.

Excitation methods (``meshes.<name>.excitation``, config/schema.yaml):

- ``synthetic``: :class:`SyntheticExcitation`, the paper's section 5 stiffness signal
  k(θ₁) = k̄ (1 + Σ_h a_h f(h z₁ θ₁ + φ_h)) (:mod:`pipeline.excitation.synthetic`);
- ``table``: :class:`TableExcitation`, an STE table of an external tooth-contact code
  (:mod:`pipeline.excitation.table`);
- ``analytic``: :class:`pipeline.study.pair.AnalyticExcitation`, the loaded tooth-contact
  model (:mod:`pipeline.gears.analytic`).

The schema fills in ``harmonics``, ``waveform``, ``angle_span``, ``interpolation``, each
harmonic's ``phase_deg``, the gears' ``helix_angle_deg`` and the ``ste`` settings
(:func:`pipeline.config.load.validate_schema`): they are read with ``[key]``, no default is
restated here.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from pipeline.gears import geometry
from pipeline.gears.spec import GearPairSpec
from pipeline.study.pair import AnalyticExcitation, analytic_excitation, analytic_pair


@dataclass(frozen=True)
class MeasuringGeometry:
    """What the ste stage needs of a pair's geometry: where its STE is measured (SI).

    (Not :class:`pipeline.fem.mesh_vector.MeshGeometry`, the mesh-coupling vector of the
    finite-element model.)

    Attributes
    ----------
    kind : {"spur", "helical", "spiral_bevel"}
    driver_teeth, driven_teeth : int
        z₁, z₂.
    measuring_radius : float, m
        r_b1 (cylindrical, eq. 2 and 4) or rm₁ (bevel, eq. 3 and 6).
    """

    kind: str
    driver_teeth: int
    driven_teeth: int
    measuring_radius: float


def measuring_geometry(piece: Mapping) -> MeasuringGeometry:
    """The measuring geometry of a ste slice: r_b1 = (z₁ m_n / (2 cos β)) cos α_t of the
    driver (ISO 21771) or the bevel pinion's mean radius rm₁ = R_m sin δ₁ (ISO 23509)."""
    g1, g2 = piece["gears"]["driver"], piece["gears"]["driven"]
    kind = g1["kind"]
    if kind == "spiral_bevel":
        sigma = math.radians(piece["shaft_angle_deg"])
        radius, _ = geometry.bevel_mean_radii(g1["teeth"], g2["teeth"], g1["module"],
                                              g1["face_width"], sigma)
    else:
        radius = float(geometry.base_radius(
            g1["teeth"], g1["module"], math.radians(g1["pressure_angle_deg"]),
            math.radians(g1["helix_angle_deg"]),
        ))
    return MeasuringGeometry(kind, int(g1["teeth"]), int(g2["teeth"]), float(radius))


@dataclass(frozen=True)
class Harmonic:
    """One harmonic of the synthetic stiffness fluctuation.

    Attributes
    ----------
    order : int
        h, in mesh orders (1 = the mesh frequency).
    amplitude : float, 1
        a_h, relative to the mean stiffness.
    phase : float, rad
        φ_h at pinion angle 0 (``phase_deg`` of the config).
    """

    order: int
    amplitude: float
    phase: float


@dataclass(frozen=True)
class SyntheticExcitation:
    """The synthetic excitation of a mesh (paper, section 5).

    Attributes
    ----------
    mean_stiffness : float, N/m
        k̄ along the STE measuring direction.
    harmonics : tuple of :class:`Harmonic`
    waveform : {"sine", "cosine"}
        The function f of the harmonics.
    """

    mean_stiffness: float
    harmonics: tuple[Harmonic, ...]
    waveform: str

    @property
    def orders(self) -> tuple[int, ...]:
        """Harmonic orders h."""
        return tuple(h.order for h in self.harmonics)

    @property
    def amplitudes(self) -> tuple[float, ...]:
        """Relative amplitudes a_h [1]."""
        return tuple(h.amplitude for h in self.harmonics)

    @property
    def phases(self) -> tuple[float, ...]:
        """Phases φ_h [rad]."""
        return tuple(h.phase for h in self.harmonics)


def synthetic_excitation(excitation: Mapping) -> SyntheticExcitation:
    """The :class:`SyntheticExcitation` of a ``meshes.<name>.excitation`` block (deg → rad)."""
    harmonics = tuple(Harmonic(order=int(h["order"]), amplitude=float(h["amplitude"]),
                               phase=math.radians(h["phase_deg"]))
                      for h in excitation["harmonics"])
    return SyntheticExcitation(mean_stiffness=float(excitation["mean_stiffness"]),
                               harmonics=harmonics, waveform=excitation["waveform"])


@dataclass(frozen=True)
class TableExcitation:
    """The tabulated excitation of a mesh (format in :mod:`pipeline.excitation.table`).

    Attributes
    ----------
    file : str
        The table file as the config gives it (relative to the study file; the stage gets
        the resolved path from the workflow).
    angle_span : {"mesh_period", "revolution"}
        The table's angles cover one mesh period 2π/z₁ or one pinion revolution 2π.
    interpolation : {"linear", "spline"}
        Interpolant in pinion angle.
    """

    file: str
    angle_span: str
    interpolation: str

    def mesh_periods(self, driver_teeth: int) -> int:
        """Mesh periods the table covers: z₁ over a revolution, else 1."""
        return driver_teeth if self.angle_span == "revolution" else 1


def table_excitation(excitation: Mapping) -> TableExcitation:
    """The :class:`TableExcitation` of a ``meshes.<name>.excitation`` block."""
    return TableExcitation(file=str(excitation["file"]), angle_span=excitation["angle_span"],
                           interpolation=excitation["interpolation"])


@dataclass(frozen=True)
class SteInputs:
    """Everything the ste stage computes from, for one mesh at one input torque (SI).

    Attributes
    ----------
    mesh : str
        The mesh's name.
    method : {"synthetic", "table", "analytic"}
    geometry : :class:`MeasuringGeometry`
    excitation : :class:`SyntheticExcitation`, :class:`TableExcitation` or
        :class:`pipeline.study.pair.AnalyticExcitation`, of ``method``
    input_torque : float, N·m
        T_in on the input shaft.
    driver_torque : float, N·m
        T₁ on the mesh's driver (T_in times the ratio through the train).
    points_per_period : int
        Pinion positions per mesh period (``ste.points_per_period``).
    relative_torque_step : float, 1
        s of the torque levels T₁(1 ∓ s) of eq. 5 (``ste.relative_torque_step``).
    gear_names : (str, str)
        The driver's and the driven gear's names.
    gear_pair : :class:`pipeline.gears.spec.GearPairSpec` or None
        The pair's gears as the analytic model reads them, whatever the method (the stage's
        gear and mesh summary, :mod:`pipeline.gears.summary`): the analytic excitation's own
        pair, or the same conversion of the gears of a synthetic or table mesh; None when that
        spec refuses the gears of such a mesh (its STE does not need them).
    """

    mesh: str
    method: str
    geometry: MeasuringGeometry
    excitation: SyntheticExcitation | TableExcitation | AnalyticExcitation
    input_torque: float
    driver_torque: float
    points_per_period: int
    relative_torque_step: float
    gear_names: tuple[str, str]
    gear_pair: GearPairSpec | None


def ste_inputs(piece: Mapping) -> SteInputs:
    """The typed inputs of a ste slice (:func:`pipeline.study.slices.ste_slice`).

    Raises
    ------
    ValueError
        An excitation method the ste stage does not have.
    """
    excitation = piece["mesh_config"]["excitation"]
    method = excitation["method"]
    if method == "synthetic":
        spec = synthetic_excitation(excitation)
    elif method == "table":
        spec = table_excitation(excitation)
    elif method == "analytic":
        spec = analytic_excitation(piece)
    else:
        raise ValueError(f"excitation method {method!r} is not available in the ste stage")
    settings = piece["ste_settings"]
    if isinstance(spec, AnalyticExcitation):
        pair = spec.pair
    else:
        try:
            pair, _ = analytic_pair(piece)
        except ValueError:
            pair = None
    names = (str(piece["mesh_config"]["driver"]), str(piece["mesh_config"]["driven"]))
    return SteInputs(mesh=piece["mesh"], method=method, geometry=measuring_geometry(piece),
                     excitation=spec, input_torque=float(piece["input_torque"]),
                     driver_torque=float(piece["driver_torque"]),
                     points_per_period=int(settings["points_per_period"]),
                     relative_torque_step=float(settings["relative_torque_step"]),
                     gear_names=names, gear_pair=pair)
