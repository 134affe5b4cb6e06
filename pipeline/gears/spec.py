"""Input and output data structures of the analytic loaded-STE model (SI units, angles in rad).

Conventions
-----------
* Gear 1 is the driving pinion, gear 2 the driven wheel; per-gear quantities are pairs
  ``(pinion, wheel)``.
* Micro-geometry amounts are **material removals** (positive = less material) measured along
  the transverse line of action, in metres.
* Pinion angle θ₁ = 0 when pinion tooth 0 and wheel tooth 0 touch at the pitch point I in the
  mid-face transverse section (mean point M of the virtual pair for bevel gears).
* STE [m] is positive when the driven gear lags (paper eq. 2, along the transverse line of
  action, or eq. 3 at the mean radius rm₁ for bevel gears).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

KINDS = ("spur", "helical", "spiral_bevel")


@dataclass(frozen=True, kw_only=True)
class Material:
    """Isotropic elastic material: the one material type of the pipeline.

    The tooth-contact model reads E and ν only; the shaft finite elements
    (:mod:`pipeline.fem.assembly`) also need the density, and take the shear modulus G when it
    is given. It lives here, in the lowest physics package, so that the finite-element model
    imports it (never the reverse); the two optional fields keep a contact-only material
    (no density) valid.

    Parameters
    ----------
    youngs_modulus : E [Pa], > 0
    poisson_ratio : ν [1], in (−1, 0.5)
    density : ρ [kg/m³], ≥ 0; None for a material that only enters the tooth contact (a shaft
        element refuses it)
    shear_modulus : G [Pa], > 0; None derives G = E / (2(1 + ν))
    """

    youngs_modulus: float
    poisson_ratio: float
    density: float | None = None
    shear_modulus: float | None = None

    def __post_init__(self):
        if not self.youngs_modulus > 0:
            raise ValueError(f"youngs_modulus must be > 0 Pa, got {self.youngs_modulus}")
        if not -1.0 < self.poisson_ratio < 0.5:
            raise ValueError(f"poisson_ratio must be in (-1, 0.5), got {self.poisson_ratio}")
        if self.density is not None and not self.density >= 0:
            raise ValueError(f"density must be ≥ 0 kg/m³, got {self.density}")
        if self.shear_modulus is not None and not self.shear_modulus > 0:
            raise ValueError(f"shear_modulus must be > 0 Pa, got {self.shear_modulus}")

    @property
    def G(self) -> float:  # noqa: N802 - the usual symbol
        """Shear modulus [Pa]: ``shear_modulus``, or E / (2(1 + ν)) when it is None."""
        if self.shear_modulus is not None:
            return float(self.shear_modulus)
        return self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))


STEEL = Material(youngs_modulus=206.0e9, poisson_ratio=0.3)


@dataclass(frozen=True, kw_only=True)
class MicroGeometry:
    """Profile/lead modifications and manufacturing errors of one gear (all in m, removals > 0).

    Parameters
    ----------
    tip_relief : m, amount C_a at the tip circle
    tip_relief_start_diameter : m, diameter where the tip relief starts (or use
        ``tip_relief_length``)
    tip_relief_length : m, extent L_a of the tip relief, measured along the line of action
        (roll length) down from the tip
    tip_relief_shape : ``"linear"`` or ``"parabolic"``
    root_relief : m, amount C_f at the start of the active profile of this gear
    root_relief_start_diameter : m (or ``root_relief_length``, roll length up from the start of
        active profile)
    root_relief_shape : ``"linear"`` or ``"parabolic"``
    profile_slope : m, removal difference tip-end minus root-end of the active profile (f_Hα,
        linear, zero at mid active profile)
    profile_crowning : m, C_α, parabolic, zero at mid active profile, C_α at both ends
    lead_crowning : m, C_β, parabolic across the face, zero at mid face, C_β at both ends
    helix_slope : m, f_Hβ, removal difference between the +y and −y face ends (linear)
    pitch_errors : m, single pitch deviations f_pt,k of teeth k = 0..z−1 (their mean is
        removed so that they close over the circumference). Positive = the loaded flank of tooth
        k is advanced towards its mate relative to tooth k−1 (the pair closes earlier).
    runout : m, amplitude along the line of action of the eccentricity (F_r/2 for a pure
        eccentricity)
    runout_phase : rad, separation term ``runout·sin(θ_i + runout_phase)``, θ_i the gear angle
    """

    tip_relief: float = 0.0
    tip_relief_start_diameter: float | None = None
    tip_relief_length: float | None = None
    tip_relief_shape: str = "linear"
    root_relief: float = 0.0
    root_relief_start_diameter: float | None = None
    root_relief_length: float | None = None
    root_relief_shape: str = "linear"
    profile_slope: float = 0.0
    profile_crowning: float = 0.0
    lead_crowning: float = 0.0
    helix_slope: float = 0.0
    pitch_errors: tuple[float, ...] = ()
    runout: float = 0.0
    runout_phase: float = 0.0

    def __post_init__(self):
        for name in ("tip_relief_shape", "root_relief_shape"):
            if getattr(self, name) not in ("linear", "parabolic"):
                raise ValueError(f"{name} must be 'linear' or 'parabolic', got "
                                 f"{getattr(self, name)!r}")
        for name in ("tip_relief", "root_relief", "runout"):
            if getattr(self, name) < 0:
                raise ValueError(f"{name} must be >= 0 m, got {getattr(self, name)}")
        object.__setattr__(self, "pitch_errors", tuple(float(v) for v in self.pitch_errors))

    @property
    def has_errors(self) -> bool:
        """True if pitch errors or runout make the STE period one revolution."""
        return bool(np.any(np.asarray(self.pitch_errors) != 0.0)) or self.runout != 0.0

    @property
    def has_lead(self) -> bool:
        return self.lead_crowning != 0.0 or self.helix_slope != 0.0


NO_MODIFICATION = MicroGeometry()


@dataclass(frozen=True, kw_only=True)
class GearPairSpec:
    """A gear pair for the analytic STE model (SI, rad). Per-gear tuples are (pinion, wheel).

    Parameters
    ----------
    teeth : (z₁, z₂), tooth numbers (external gears)
    normal_module : m, m_n (spur/helical; for ``spiral_bevel`` leave None: the mean normal
        module follows from ``outer_transverse_module``)
    normal_pressure_angle : rad, α_n of the basic rack
    helix_angle : rad, β at the reference cylinder (0 for spur)
    profile_shift : (x₁, x₂), 1
    addendum_coefficient : (h_aP*/m_n) per gear, 1 (gear addendum = (h_a* + x) m_n)
    dedendum_coefficient : (h_fP*/m_n) per gear, 1 (basic-rack dedendum = tool addendum)
    tip_radius_coefficient : (ρ_fP/m_n) per gear, 1, tool tip radius of the basic rack
    face_width : m, common (contact) face width b
    bore_diameter : (d_i1, d_i2), m, bore (or shaft) diameter where the body is held; 0 for a
        solid body of unknown shaft size (then r_int = r_f/2 is assumed, see
        :mod:`pipeline.gears.compliance`)
    materials : (pinion, wheel) :class:`Material`
    kind : ``spur``, ``helical`` or ``spiral_bevel``
    outer_transverse_module : m, m_et (bevel only)
    mean_spiral_angle : rad, β_m (bevel only)
    shaft_angle : rad, Σ (bevel only)
    centre_distance : m, operating centre distance a_w (None: tight mesh, no backlash)
    micro : (pinion, wheel) :class:`MicroGeometry`
    misalignment : m, f_ma, separation difference between the +y and −y face ends along the
        line of action (linear across the face)
    error_teeth : (z₁, z₂) real tooth numbers that ``micro[i].pitch_errors`` index and that set
        the runout's wheel/pinion angle ratio (None: ``teeth``; the virtual cylindrical pair of
        a spiral bevel keeps the bevel's own)
    helix_sense : +1 or −1, the face end towards which the contact lines sweep as the pinion
        turns: the section at face position y meets the mesh cycle at the roll position
        ξ + helix_sense · y tan β_b (:mod:`pipeline.gears.slices`). With y along the
        pinion's axis vector a₁ it is the hand (+1 right, −1 left) times the sign of the
        pinion's spin about a₁ (a right-hand helix advances along a₁ as it turns positively
        about a₁, so the section at +y is ahead in the rotation); it matters only together
        with a lead slope or misalignment (which are given along the same y) and for the
        face distribution of the load, never for the STE of a symmetric pair
    """

    teeth: tuple[float, float]
    normal_module: float | None = None
    normal_pressure_angle: float = float(np.radians(20.0))
    helix_angle: float = 0.0
    profile_shift: tuple[float, float] = (0.0, 0.0)
    addendum_coefficient: tuple[float, float] = (1.0, 1.0)
    dedendum_coefficient: tuple[float, float] = (1.25, 1.25)
    tip_radius_coefficient: tuple[float, float] = (0.38, 0.38)
    face_width: float
    bore_diameter: tuple[float, float] = (0.0, 0.0)
    materials: tuple[Material, Material] = (STEEL, STEEL)
    kind: str = "spur"
    outer_transverse_module: float | None = None
    mean_spiral_angle: float | None = None
    shaft_angle: float | None = None
    centre_distance: float | None = None
    micro: tuple[MicroGeometry, MicroGeometry] = field(
        default_factory=lambda: (NO_MODIFICATION, NO_MODIFICATION))
    misalignment: float = 0.0
    error_teeth: tuple[int, int] | None = None
    helix_sense: int = 1

    def __post_init__(self):
        if self.helix_sense not in (1, -1):
            raise ValueError(f"helix_sense must be +1 or -1, got {self.helix_sense!r}")
        if self.kind not in KINDS:
            raise ValueError(f"kind must be one of {KINDS}, got {self.kind!r}")
        for name in ("teeth", "profile_shift", "addendum_coefficient", "dedendum_coefficient",
                     "tip_radius_coefficient", "bore_diameter", "materials", "micro"):
            value = tuple(getattr(self, name))
            if len(value) != 2:
                raise ValueError(f"{name} must be a (pinion, wheel) pair, got {value!r}")
            object.__setattr__(self, name, value)
        if min(self.teeth) < 5:
            raise ValueError(f"teeth must be >= 5, got {self.teeth}")
        if not self.face_width > 0:
            raise ValueError(f"face_width must be > 0 m, got {self.face_width}")
        if not 0 < self.normal_pressure_angle < np.radians(45):
            raise ValueError(f"normal_pressure_angle must be in (0, 45°), got "
                             f"{self.normal_pressure_angle} rad")
        if self.kind == "spiral_bevel":
            for name in ("outer_transverse_module", "mean_spiral_angle", "shaft_angle"):
                if getattr(self, name) is None:
                    raise ValueError(f"{name} is required for kind='spiral_bevel'")
            if not self.outer_transverse_module > 0:
                raise ValueError("outer_transverse_module must be > 0 m, got "
                                 f"{self.outer_transverse_module}")
            if not 0 < self.shaft_angle < np.pi:
                raise ValueError(f"shaft_angle must be in (0, π) rad, got {self.shaft_angle}")
            if not 0 <= abs(self.mean_spiral_angle) < np.radians(60):
                raise ValueError(f"mean_spiral_angle must be below 60°, got "
                                 f"{self.mean_spiral_angle} rad")
        else:
            if self.normal_module is None or not self.normal_module > 0:
                raise ValueError(f"normal_module must be > 0 m for kind={self.kind!r}, got "
                                 f"{self.normal_module}")
            if self.kind == "spur" and self.helix_angle != 0.0:
                raise ValueError("a spur pair must have helix_angle = 0 (use kind='helical')")
            if self.kind == "helical" and not 0 < abs(self.helix_angle) < np.radians(45):
                raise ValueError(f"helical helix_angle must be in (0, 45°) in magnitude, got "
                                 f"{self.helix_angle} rad")
        for i, z in enumerate(self.error_teeth or self.teeth):
            errs = self.micro[i].pitch_errors
            if errs and len(errs) != int(round(z)):
                raise ValueError(f"micro[{i}].pitch_errors has {len(errs)} values, expected one "
                                 f"per tooth ({int(round(z))})")
        for i, d in enumerate(self.bore_diameter):
            if d < 0:
                raise ValueError(f"bore_diameter[{i}] must be >= 0 m, got {d}")

    @property
    def has_errors(self) -> bool:
        """True when pitch errors or runout are present (STE period: one pinion revolution)."""
        return self.micro[0].has_errors or self.micro[1].has_errors

    @property
    def has_lead_terms(self) -> bool:
        return self.micro[0].has_lead or self.micro[1].has_lead or self.misalignment != 0.0


@dataclass(frozen=True, kw_only=True)
class STEOptions:
    """Numerical options of the analytic STE model.

    Parameters
    ----------
    slices : number of thin slices across the face (helical/bevel; spur uses 1 unless lead
        modifications or misalignment are present, then this number)
    coupling_length : m or None, length λ of the elastic coupling between adjacent slices of a
        tooth pair (shear-type foundation, energy ½κ∫(w′)²dy with κ = λ² k̄′; see
        :mod:`pipeline.gears.slices`). None: one normal module. 0: uncoupled slices.
    contact_model : ``"weber"`` (load-dependent line contact, default) or ``"linear"``
        (Yang & Sun constant k_h = πEb/(4(1−ν²)))
    profile_nodes : number of contact positions along the path where the tooth compliance is
        evaluated (interpolated in between)
    max_iterations : iteration cap of the contact solver
    """

    slices: int = 20
    coupling_length: float | None = None
    contact_model: str = "weber"
    profile_nodes: int = 41
    max_iterations: int = 200

    def __post_init__(self):
        if self.slices < 1:
            raise ValueError(f"slices must be >= 1, got {self.slices}")
        if self.contact_model not in ("weber", "linear"):
            raise ValueError(f"contact_model must be 'weber' or 'linear', got "
                             f"{self.contact_model!r}")
        if self.coupling_length is not None and self.coupling_length < 0:
            raise ValueError(f"coupling_length must be >= 0 m, got {self.coupling_length}")


@dataclass(frozen=True)
class LoadedSTE:
    """Loaded static transmission error of one gear pair.

    Attributes
    ----------
    torques : (n_T,) N·m, pinion torques
    angles : (n_θ,) rad, pinion angles
    ste : (n_T, n_θ) m, loaded STE (eq. 2 along the transverse line of action; eq. 3 at rm₁
        for bevel pairs), positive when the driven gear lags
    unloaded_ste : (n_θ,) m, no-load (kinematic) TE, min over pairs of the initial separation
    pair_load : (n_T, n_θ, n_pairs) N, load of each tooth pair along the STE direction (sums to
        T/r_ref at every angle)
    pair_index : (n_θ, n_pairs) int, tooth-pair number k (pinion tooth k mod z₁, wheel tooth
        k mod z₂)
    in_contact : (n_T, n_θ, n_pairs) bool, pair carries load
    contact_width : (n_T, n_θ, n_pairs) m, loaded face width of each pair (sum of loaded slice
        widths; the contact line length is this over cos β_b)
    reference_radius : m, r_b1 (cylindrical) or rm₁ (bevel): k = ∂T/(r ∂STE) (eq. 4, 6)
    span : rad, 2π/z₁ (one mesh period) or 2π (one pinion revolution, errors present)
    kind : gear kind
    info : dict of scalars (contact ratios, base pitch, ...; ``normal_load_factor``: tooth
        normal load per unit of ``pair_load``, 1/cos β_b, or 1/(cos α_vt cos β_vb) for bevel)
    face_load : (n_T, n_θ, S) N, load of each thin slice of the face (all tooth pairs), along
        the same direction as ``pair_load`` (sums to it over the slices)
    face_positions : (S,) m, slice centres y (0 at mid face, along the pinion axis vector;
        bevel: along the pitch generator of the virtual pair, towards the heel)
    """

    torques: np.ndarray
    angles: np.ndarray
    ste: np.ndarray
    unloaded_ste: np.ndarray
    pair_load: np.ndarray
    pair_index: np.ndarray
    in_contact: np.ndarray
    contact_width: np.ndarray
    reference_radius: float
    span: float
    kind: str
    info: dict
    face_load: np.ndarray | None = None
    face_positions: np.ndarray | None = None

    @property
    def peak_to_peak(self) -> np.ndarray:
        """(n_T,) m, peak-to-peak STE at each torque."""
        return np.ptp(self.ste, axis=1)
