"""Incremental construction of a :class:`~pipeline.fem.model.DriveTrain` by shaft names and
stations, and the mesh damping it derives from a damping ratio.

:class:`DriveTrainBuilder` meshes each shaft when it is added
(:func:`pipeline.fem.beam.mesh_shaft`), so every station where a component sits must be given
with the shaft. Bearings are given in the shaft's local frame and rotated to the housing frame
(docs/frames.md §2, §3.3). Gear meshes are added with their vector D
(:mod:`pipeline.fem.mesh_vector`: cylindrical pairs docs/mesh-vector.md §2, spiral bevel pairs
§3, the apex being the intersection of the two shaft axes within :data:`APEX_TOLERANCE`) at one
point or distributed over the face width (docs/mesh-vector.md §6). A mesh damping ratio ζ_m
becomes c_m = 2 ζ_m √(k̄ m_eq) with the torsional equivalent mass
m_eq = I₁I₂ / (I₁ r₂² + I₂ r₁²) of the two gear bodies (docs/equations.md §4). SI units
throughout (m, kg, N, s, rad).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from pipeline.gears.geometry import axes_intersection

from .beam import mesh_shaft
from .bearing import bearing_to_housing
from .distributed_mesh import MeshSlices, distributed_mesh
from .frames import unit
from .mesh_vector import MeshGeometry, bevel_mesh, bevel_thrust_case, cylindrical_mesh
from .model import BeamElement, Bearing, Disk, DriveTrain, Inertia, Material, Mesh, Node, Shaft

#: [m] largest miss distance of two bevel shaft axes taken as intersecting (the apex is then
#: the midpoint of the shortest segment); the configuration check uses the same value
APEX_TOLERANCE = 1e-4


def mesh_equivalent_mass(inertia_1, inertia_2, lever_1, lever_2) -> float:
    """Torsional equivalent mass m_eq = I₁I₂ / (I₁ r₂² + I₂ r₁²) [kg] (docs/equations.md §4).

    inertia_i : polar inertias [kg·m²]; lever_i : torsional levers r_b (or rm for bevel) [m].
    """
    return float(inertia_1 * inertia_2 / (inertia_1 * lever_2**2 + inertia_2 * lever_1**2))


def mesh_damping(stiffness, damping_ratio, inertia_1, inertia_2, lever_1, lever_2) -> float:
    """Mesh damping c_m = 2 ζ_m √(k̄ m_eq) [N·s/m] (docs/equations.md §4).

    stiffness : k̄ [N/m]; damping_ratio : ζ_m [1]; inertias [kg·m²]; levers [m].
    """
    meq = mesh_equivalent_mass(inertia_1, inertia_2, lever_1, lever_2)
    return float(2.0 * damping_ratio * np.sqrt(stiffness * meq))


class DriveTrainBuilder:
    """Incremental construction of a :class:`DriveTrain` by shaft names and stations.

    Shafts are meshed when added (:func:`pipeline.fem.beam.mesh_shaft`), so every station where
    a component sits must be listed in ``stations`` of :meth:`add_shaft`.
    """

    def __init__(self):
        self._nodes: list[Node] = []
        self._shafts: list[Shaft] = []
        self._disks: list[Disk] = []
        self._bearings: list[Bearing] = []
        self._inertias: list[Inertia] = []
        self._meshes: list[Mesh] = []
        self._index: dict[str, tuple[int, np.ndarray]] = {}

    def add_shaft(
        self,
        name: str,
        material: Material,
        axis,
        origin,
        sections: Sequence[tuple[float, float, float]],
        stations: Sequence[float] = (),
        max_element_length: float | None = None,
        elements_per_section: int | None = None,
        shear: bool = True,
        rotary_inertia: bool = True,
    ) -> np.ndarray:
        """Mesh and add a shaft; returns the global indices of its nodes.

        Parameters
        ----------
        name : shaft name (unique)
        material : :class:`Material`
        axis : spin-axis direction (housing frame) [1]; normalised
        origin : position of station 0 [m]
        sections : consecutive (length [m], outer_diameter [m], inner_diameter [m])
        stations : stations [m] where nodes are required (components, bearings)
        max_element_length, elements_per_section : refinement (see ``mesh_shaft``)
        """
        if name in self._index:
            raise ValueError(f"duplicate shaft name {name!r}")
        secs = np.asarray(sections, dtype=float).reshape(-1, 3)
        mesh = mesh_shaft(secs[:, 0], stations, max_element_length, elements_per_section)
        a = unit(axis)
        o = np.asarray(origin, dtype=float).reshape(3)
        first = len(self._nodes)
        for s in mesh.stations:
            self._nodes.append(Node(name, float(s), tuple((o + s * a).tolist())))
        idx = first + np.arange(mesh.stations.size)
        elements = tuple(
            BeamElement((int(idx[e]), int(idx[e + 1])), float(length), float(secs[k, 1]),
                        float(secs[k, 2]), material)
            for e, (length, k) in enumerate(zip(mesh.lengths, mesh.section, strict=True))
        )
        self._shafts.append(Shaft(name, tuple(a.tolist()), tuple(o.tolist()), elements, shear,
                                  rotary_inertia))
        self._index[name] = (first, mesh.stations)
        return idx

    def node(self, shaft: str, station: float, tol: float = 1e-9) -> int:
        """Global index of the node of ``shaft`` at ``station`` [m]."""
        if shaft not in self._index:
            raise KeyError(f"unknown shaft {shaft!r}")
        first, stations = self._index[shaft]
        i = int(np.argmin(np.abs(stations - station)))
        if abs(stations[i] - station) > tol * max(stations[-1], 1e-300):
            raise KeyError(
                f"shaft {shaft!r} has no node at station {station} m (nearest {stations[i]} m)"
            )
        return first + i

    def position(self, shaft: str, station: float) -> np.ndarray:
        """Position [m] of the node at ``station`` of ``shaft``."""
        return np.asarray(self._nodes[self.node(shaft, station)].position)

    def axis(self, shaft: str) -> np.ndarray:
        for s in self._shafts:
            if s.name == shaft:
                return np.asarray(s.axis)
        raise KeyError(f"unknown shaft {shaft!r}")

    def add_disk(self, shaft, station, mass, polar_inertia, diametral_inertia, name="") -> int:
        """Rigid disk [kg, kg·m², kg·m²] at a station; returns its node."""
        n = self.node(shaft, station)
        self._disks.append(Disk(n, float(mass), float(polar_inertia), float(diametral_inertia),
                                name))
        return n

    def add_inertia(self, shaft, station, polar_inertia, name="") -> int:
        """External polar inertia [kg·m²] on the spin rotation; returns its node."""
        n = self.node(shaft, station)
        self._inertias.append(Inertia(n, float(polar_inertia), name))
        return n

    def add_bearing(self, shaft, station, stiffness_local, damping_local=None, to=None,
                    name="", point=None) -> None:
        """Bearing with 6×6 matrices in ``shaft``'s local frame (see ``bearing_matrix``).

        ``to`` = (other_shaft, other_station) for a bearing or coupling between shafts, acting
        at ``point`` [m] (default: the first node's position).
        """
        a = self.axis(shaft)
        k = bearing_to_housing(stiffness_local, a)
        c = np.zeros((6, 6)) if damping_local is None else bearing_to_housing(damping_local, a)
        n = self.node(shaft, station)
        other = None if to is None else self.node(*to)
        pt = None if point is None else tuple(np.asarray(point, dtype=float).reshape(3).tolist())
        self._bearings.append(Bearing(n, k, c, other, pt, name))

    def add_mesh(self, driver, driven, vector, stiffness, damping=0.0, name="",
                 slices: MeshSlices | None = None) -> None:
        """Mesh between (shaft, station) of the driver and of the driven gear.

        vector : D (12,) [1, m]; stiffness k̄ [N/m]; damping c_m [N·s/m]; slices : None
        (single point) or the slices of a distributed element
        """
        n1, n2 = self.node(*driver), self.node(*driven)
        self._meshes.append(Mesh((n1, n2), np.asarray(vector, float).reshape(12),
                                 float(stiffness), float(damping), name, slices))

    def _slices(self, geo, n1, n2, slices, face_width, lead, contact=None):
        """Slices of a distributed mesh (None: single point); ``lead`` = (crowning, slope,
        misalignment) [m]; ``contact`` = (shares, gaps) of the tooth contact or None."""
        if slices is None:
            return None
        if face_width is None:
            raise ValueError("a mesh distributed over the face width needs face_width")
        shares, gaps = (None, None) if contact is None else contact
        return distributed_mesh(geo, self._nodes[n1].position, self._nodes[n2].position,
                                face_width, slices, *lead, shares=shares, gaps=gaps)

    def _mesh_damping(self, n1, n2, geo, stiffness, damping, damping_ratio):
        if damping_ratio is None:
            return float(damping)
        i1 = sum(d.polar_inertia for d in self._disks if d.node == n1)
        i2 = sum(d.polar_inertia for d in self._disks if d.node == n2)
        if i1 <= 0 or i2 <= 0:
            raise ValueError("mesh damping_ratio needs gear bodies (disks) at both mesh nodes")
        return mesh_damping(stiffness, damping_ratio, i1, i2, geo.lever_1, geo.lever_2)

    def add_cylindrical_mesh(self, driver, driven, stiffness, pitch_radius_1, pitch_radius_2,
                             transverse_pressure_angle, base_helix_angle=0.0, drive_sense=1,
                             flank="drive", hand=None, axial_offset=0.0, damping=0.0,
                             damping_ratio=None, name="", slices=None, face_width=None,
                             lead=(0.0, 0.0, 0.0), contact=None) -> MeshGeometry:
        """External spur/helical mesh between (shaft, station) of driver and driven gear.

        Geometry arguments as :func:`pipeline.fem.mesh_vector.cylindrical_mesh` (radii [m],
        angles [rad]); stiffness k̄ [N/m]; damping c_m [N·s/m] or ``damping_ratio`` ζ_m [1]
        with c_m = 2ζ_m √(k̄ m_eq) from the polar inertias of the disks at the two nodes.
        ``slices`` S (None: the single-point element) distributes the mesh over
        ``face_width`` b [m] with the lead terms ``lead`` = (C_β,1 + C_β,2, f_Hβ,1 + f_Hβ,2,
        f_ma) [m] (:func:`pipeline.fem.distributed_mesh.distributed_mesh`), or with the slice
        stiffness shares and gaps of the tooth contact, ``contact`` = (shares, gaps).
        Add the gear-body disks first. Returns the mesh geometry.
        """
        n1, n2 = self.node(*driver), self.node(*driven)
        geo = cylindrical_mesh(self._nodes[n1].position, self._nodes[n2].position,
                               self.axis(driver[0]), self.axis(driven[0]), pitch_radius_1,
                               pitch_radius_2, transverse_pressure_angle, base_helix_angle,
                               drive_sense, flank, hand, axial_offset)
        c = self._mesh_damping(n1, n2, geo, stiffness, damping, damping_ratio)
        self._meshes.append(Mesh((n1, n2), geo.vector, float(stiffness), c, name,
                                 self._slices(geo, n1, n2, slices, face_width, lead, contact)))
        return geo

    def add_bevel_mesh(self, driver, driven, stiffness, teeth_1, teeth_2, mean_cone_distance,
                       normal_pressure_angle, mean_spiral_angle, thrust=None, drive_sense=1,
                       flank="drive", hand=None, damping=0.0, damping_ratio=None,
                       name="", slices=None, face_width=None,
                       lead=(0.0, 0.0, 0.0)) -> MeshGeometry:
        """Spiral bevel mesh between (shaft, station) of pinion and gear.

        The apex is the intersection of the two shaft axes (error if they do not intersect);
        each shaft's axis vector must point from the apex towards its gear (the shaft's axis
        vector is used as given: orient the shafts accordingly). The thrust case s = ±1 is
        given directly or derived from the pinion's spiral ``hand`` ("right"/"left"), the
        drive sense and the flank (:func:`pipeline.fem.mesh_vector.bevel_thrust_case`).
        Other arguments as :func:`pipeline.fem.mesh_vector.bevel_mesh` and
        :meth:`add_cylindrical_mesh` (the slices lie along the pitch generator, toe → heel).
        """
        if (thrust is None) == (hand is None):
            raise ValueError("give exactly one of thrust (s = ±1) and hand")
        if thrust is None:
            thrust = bevel_thrust_case(hand, drive_sense, flank)
        n1, n2 = self.node(*driver), self.node(*driven)
        p1 = np.asarray(self._nodes[n1].position)
        p2 = np.asarray(self._nodes[n2].position)
        a1, a2 = self.axis(driver[0]), self.axis(driven[0])
        apex, gap = axes_intersection(p1, a1, p2, a2)  # ValueError for parallel axes
        if gap > APEX_TOLERANCE:
            raise ValueError(f"bevel shaft axes do not intersect (offset {gap} m)")
        for p, a, who in ((p1, a1, driver), (p2, a2, driven)):
            if (p - apex) @ a <= 0:
                raise ValueError(
                    f"gear at {who} lies on the apex side opposite its shaft axis vector; the "
                    "axis vector of a bevel shaft must point from the apex towards the gear"
                )
        geo = bevel_mesh(apex, a1, a2, teeth_1, teeth_2, mean_cone_distance,
                         normal_pressure_angle, mean_spiral_angle, thrust, p1, p2, drive_sense,
                         flank)
        c = self._mesh_damping(n1, n2, geo, stiffness, damping, damping_ratio)
        self._meshes.append(Mesh((n1, n2), geo.vector, float(stiffness), c, name,
                                 self._slices(geo, n1, n2, slices, face_width, lead)))
        return geo

    def build(self) -> DriveTrain:
        return DriveTrain(tuple(self._nodes), tuple(self._shafts), tuple(self._disks),
                          tuple(self._bearings), tuple(self._inertias), tuple(self._meshes))
