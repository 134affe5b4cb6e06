"""Drive-train description (frozen dataclasses) and sparse assembly of M, K, C, G_s and D.

The description is independent of any configuration format: a config builder (or a test)
fills a :class:`DriveTrain` directly or through :class:`DriveTrainBuilder`. All quantities are
SI and in the housing frame; node i owns the global DoFs 6i … 6i + 5 in the order
u, v, w, θX, θY, θZ.

Matrices (docs/equations.md §3, §4)
-----------------------------------
* M: shaft elements (consistent Timoshenko mass), disks, external polar inertias.
* K: shaft elements, bearings and couplings, mean mesh stiffnesses k̄ DᵀD (a mesh distributed
  over the face width: Σ_s k̄ w_s D_sᵀ D_s, :mod:`pipeline.fem.distributed_mesh`).
* C: stiffness-proportional damping β_s K_s of each shaft's elements, bearing damping, mesh
  damping c_m DᵀD (distributed: Σ_s c_m w_s D_sᵀ D_s, the stiffness shares; all internal or
  through the bearings, :mod:`pipeline.fem.damping`), and the library's optional Rayleigh
  α M + β K̄ (α M acts on the inertial ground: not for bearing loads).
* G_s: gyroscopic matrix per unit spin speed of shaft s (its beam elements and disks), about
  the shaft's axis vector; C(Ω) = C + Σ_s Ω_s G_s.
* D: one row per mesh row (n_row × n_dof, sparse), δ_r = D_r q: a single-point mesh owns one
  row (its D), a distributed mesh one row per slice (D_s), rows in mesh order
  (``SystemMatrices.row_mesh`` names the mesh of each row; identity without slices).

Assembly is vectorised: element matrices come in stacks and go into one COO triplet list.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from pipeline.gears.geometry import axes_intersection
from pipeline.gears.spec import Material

from .beam import beam_matrices, mesh_shaft
from .bearing import bearing_to_housing, link_element
from .disk import disk_gyroscopic, disk_mass, polar_inertia_mass
from .distributed_mesh import MeshSlices, distributed_mesh
from .frames import to_housing, unit
from .mesh_vector import MeshGeometry, bevel_mesh, bevel_thrust_case, cylindrical_mesh

DOF_NAMES = ("u", "v", "w", "theta_x", "theta_y", "theta_z")
"""Names of the six nodal DoFs (housing frame; translations [m], small rotations [rad])."""


@dataclass(frozen=True)
class Node:
    """A shaft node: ``station`` [m] along the shaft axis from its origin, ``position`` [m]."""

    shaft: str
    station: float
    position: tuple[float, float, float]


@dataclass(frozen=True)
class BeamElement:
    """One Timoshenko shaft element between global nodes ``nodes`` (hollow circular section).

    length, outer_diameter, inner_diameter in m; ``material``
    (:class:`pipeline.gears.spec.Material`) with its density.
    """

    nodes: tuple[int, int]
    length: float
    outer_diameter: float
    inner_diameter: float
    material: Material

    def __post_init__(self):
        if self.material.density is None:
            raise ValueError("a shaft element's material needs a density [kg/m³]")


@dataclass(frozen=True)
class Shaft:
    """A shaft: spin axis (housing frame, unit vector), origin [m] and its beam elements.

    ``shear`` and ``rotary_inertia`` switch the Timoshenko terms (False/False: Euler–Bernoulli).
    ``stiffness_damping`` β_s [s] and ``mass_damping`` α_s [1/s]: the shaft's internal viscous
    damping C_s = β_s K_s + α_s M̃_s (:func:`shaft_damping`); neither transmits a force for a
    rigid motion of the shaft, so neither acts on the inertial ground.
    """

    name: str
    axis: tuple[float, float, float]
    origin: tuple[float, float, float]
    elements: tuple[BeamElement, ...]
    shear: bool = True
    rotary_inertia: bool = True
    stiffness_damping: float = 0.0
    mass_damping: float = 0.0


@dataclass(frozen=True)
class Disk:
    """Rigid disk or gear body at ``node``: mass [kg], polar and diametral inertia [kg·m²]."""

    node: int
    mass: float
    polar_inertia: float
    diametral_inertia: float
    name: str = ""


@dataclass(frozen=True, eq=False)
class Bearing:
    """Bearing or coupling: 6×6 stiffness [N/m, N·m/rad …] and damping [N·s/m …] (housing frame).

    ``other`` None: from ``node`` to ground. Otherwise between ``node`` and ``other`` acting at
    ``point`` [m] (default: ``node``'s position); see :mod:`pipeline.fem.bearing`.
    """

    node: int
    stiffness: np.ndarray
    damping: np.ndarray = field(default_factory=lambda: np.zeros((6, 6)))
    other: int | None = None
    point: tuple[float, float, float] | None = None
    name: str = ""


@dataclass(frozen=True)
class Inertia:
    """External polar inertia [kg·m²] on the spin rotation of ``node`` (engine, rotor, load)."""

    node: int
    polar_inertia: float
    name: str = ""


@dataclass(frozen=True, eq=False)
class Mesh:
    """Gear mesh between ``nodes`` = (driver node, driven node).

    vector : D (12,) over the 12 DoFs of the two nodes [1, m] (at the mesh point)
    stiffness : mean mesh stiffness k̄ along the STE direction [N/m]
    damping : mesh damping c_m [N·s/m] (see :func:`mesh_damping`)
    slices : None for the single-point element k̄ DᵀD; else the slices of the element
        distributed over the face width (:class:`pipeline.fem.distributed_mesh.MeshSlices`)
    """

    nodes: tuple[int, int]
    vector: np.ndarray
    stiffness: float
    damping: float = 0.0
    name: str = ""
    slices: MeshSlices | None = None

    def rows(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(D_r (R, 12) [1, m], k̄_r (R,) [N/m], c_r (R,) [N·s/m], e_r (R,) [m]) of the mesh
        rows: (D, k̄, c_m, 0) for a single point, (D_s, k̄ w_s/c, c_m w_s/c, e_s) per slice
        (:attr:`pipeline.fem.distributed_mesh.MeshSlices.shares`)."""
        if self.slices is None:
            return (np.asarray(self.vector, float).reshape(1, 12), np.array([self.stiffness]),
                    np.array([self.damping]), np.zeros(1))
        s = self.slices
        return (s.vectors, self.stiffness * s.shares, self.damping * s.shares, s.gaps)


@dataclass(frozen=True)
class DriveTrain:
    """Complete drive-train description (housing frame, SI)."""

    nodes: tuple[Node, ...]
    shafts: tuple[Shaft, ...]
    disks: tuple[Disk, ...] = ()
    bearings: tuple[Bearing, ...] = ()
    inertias: tuple[Inertia, ...] = ()
    meshes: tuple[Mesh, ...] = ()

    def __post_init__(self):
        names = [s.name for s in self.shafts]
        if len(set(names)) != len(names):
            raise ValueError(f"duplicate shaft names in {names}")
        known = set(names)
        nn = len(self.nodes)
        for i, n in enumerate(self.nodes):
            if n.shaft not in known:
                raise ValueError(f"node {i} refers to unknown shaft {n.shaft!r}")

        def check(node, what):
            if not 0 <= int(node) < nn:
                raise ValueError(f"{what} refers to node {node}, but there are {nn} nodes")

        for s in self.shafts:
            for e in s.elements:
                for n in e.nodes:
                    check(n, f"a beam element of shaft {s.name!r}")
                    if self.nodes[n].shaft != s.name:
                        raise ValueError(f"beam element {e.nodes} of shaft {s.name!r} uses node "
                                         f"{n} of shaft {self.nodes[n].shaft!r}")
        for d in self.disks:
            check(d.node, f"disk {d.name!r}")
            if min(d.mass, d.polar_inertia, d.diametral_inertia) < 0:
                raise ValueError(f"disk {d.name!r} has a negative mass or inertia")
        for i in self.inertias:
            check(i.node, f"inertia {i.name!r}")
            if i.polar_inertia < 0:
                raise ValueError(f"inertia {i.name!r} is negative")
        for s in self.shafts:
            if not (s.stiffness_damping >= 0 and s.mass_damping >= 0):
                raise ValueError(f"shaft {s.name!r} has a negative damping coefficient")
        for b in self.bearings:
            check(b.node, f"bearing {b.name!r}")
            if b.other is not None:
                check(b.other, f"bearing {b.name!r}")
            if np.shape(b.stiffness) != (6, 6) or np.shape(b.damping) != (6, 6):
                raise ValueError(f"bearing {b.name!r} needs 6x6 stiffness and damping")
        for m in self.meshes:
            for n in m.nodes:
                check(n, f"mesh {m.name!r}")
            if np.shape(m.vector) != (12,):
                raise ValueError(f"mesh {m.name!r} needs a 12-vector D")
            if m.stiffness < 0 or m.damping < 0:
                raise ValueError(f"mesh {m.name!r} has a negative stiffness or damping")
            if m.slices is not None:
                s = m.slices
                n_s = s.positions.size
                if (s.weights.shape != (n_s,) or s.vectors.shape != (n_s, 12)
                        or s.gaps.shape != (n_s,) or s.levers.shape != (n_s,)):
                    raise ValueError(f"mesh {m.name!r}: slice arrays of inconsistent sizes")
                if np.any(s.weights <= 0) or abs(s.weights.sum() - 1.0) > 1e-12:
                    raise ValueError(f"mesh {m.name!r}: slice weights must be > 0 and sum to 1")

    @property
    def n_dof(self) -> int:
        return 6 * len(self.nodes)

    def shaft(self, name: str) -> Shaft:
        for s in self.shafts:
            if s.name == name:
                return s
        raise KeyError(f"unknown shaft {name!r}")

    def axis_of(self, node: int) -> np.ndarray:
        """Spin-axis unit vector of the shaft carrying ``node``."""
        return unit(self.shaft(self.nodes[node].shaft).axis)

    def node_index(self, shaft: str, station: float, tol: float = 1e-9) -> int:
        """Global index of the node of ``shaft`` at ``station`` [m]."""
        best, dist = -1, np.inf
        for i, n in enumerate(self.nodes):
            if n.shaft == shaft and abs(n.station - station) < dist:
                best, dist = i, abs(n.station - station)
        if best < 0:
            raise KeyError(f"unknown shaft {shaft!r}")
        if dist > tol * max(1.0, abs(station)):
            raise KeyError(f"shaft {shaft!r} has no node at station {station} m")
        return best


#: [m] largest miss distance of two bevel shaft axes taken as intersecting (the apex is then
#: the midpoint of the shortest segment); the configuration check uses the same value
APEX_TOLERANCE = 1e-4


def dofs_of(node: int) -> np.ndarray:
    """Global DoF indices 6 node … 6 node + 5."""
    return 6 * int(node) + np.arange(6)


# --------------------------------------------------------------------------- builder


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


# --------------------------------------------------------------------------- DoF table


@dataclass(frozen=True, eq=False)
class DofTable:
    """One row per global DoF.

    node [index], shaft [name], station [m], position (n, 3) [m], dof [name in DOF_NAMES].
    """

    node: np.ndarray
    shaft: np.ndarray
    station: np.ndarray
    position: np.ndarray
    dof: np.ndarray

    def __len__(self) -> int:
        return self.node.size

    def index(self, node: int, dof: str) -> int:
        """Global index of DoF ``dof`` (a name of DOF_NAMES) of ``node``."""
        return 6 * int(node) + DOF_NAMES.index(dof)

    def label(self, i: int) -> str:
        return f"{self.shaft[i]}@{self.station[i]:.6g} m:{self.dof[i]}"


def dof_table(model: DriveTrain) -> DofTable:
    """DoF table of ``model`` (node, shaft, station, position, dof name)."""
    nn = len(model.nodes)
    node = np.repeat(np.arange(nn), 6)
    shaft = np.repeat(np.array([n.shaft for n in model.nodes], dtype=object), 6)
    station = np.repeat(np.array([n.station for n in model.nodes], dtype=float), 6)
    position = np.repeat(np.array([n.position for n in model.nodes], dtype=float).reshape(-1, 3),
                         6, axis=0)
    dof = np.tile(np.array(DOF_NAMES, dtype=object), nn)
    return DofTable(node, shaft, station, position, dof)


# --------------------------------------------------------------------------- assembly


class _Triplets:
    def __init__(self, n):
        self.n = n
        self.rows, self.cols, self.vals = [], [], []

    def add(self, dofs, blocks):
        """dofs (m, k) global indices, blocks (m, k, k)."""
        dofs = np.asarray(dofs).reshape(-1, np.shape(blocks)[-1])
        k = dofs.shape[1]
        self.rows.append(np.repeat(dofs, k, axis=1).ravel())
        self.cols.append(np.tile(dofs, (1, k)).ravel())
        self.vals.append(np.asarray(blocks, dtype=float).ravel())

    def csr(self):
        if not self.vals:
            return sp.csr_matrix((self.n, self.n))
        m = sp.coo_matrix(
            (np.concatenate(self.vals), (np.concatenate(self.rows), np.concatenate(self.cols))),
            shape=(self.n, self.n),
        ).tocsr()
        m.sum_duplicates()
        m.eliminate_zeros()
        return m


def _shaft_blocks(shaft: Shaft):
    """(element DoFs (n, 12), K, M, G housing-frame stacks (n, 12, 12))."""
    if not shaft.elements:
        z = np.zeros((0, 12, 12))
        return np.zeros((0, 12), dtype=int), z, z, z
    els = shaft.elements
    arr = np.array([[e.length, e.outer_diameter, e.inner_diameter, e.material.youngs_modulus,
                     e.material.poisson_ratio, e.material.density, e.material.G] for e in els])
    k, m, g = beam_matrices(arr[:, 0], arr[:, 1], arr[:, 2], arr[:, 3], arr[:, 4], arr[:, 5],
                            arr[:, 6], shear=shaft.shear, rotary_inertia=shaft.rotary_inertia)
    k, m, g = (to_housing(x, shaft.axis) for x in (k, m, g))
    nodes = np.array([e.nodes for e in els])
    dofs = np.concatenate([6 * nodes[:, :1] + np.arange(6), 6 * nodes[:, 1:] + np.arange(6)],
                          axis=1)
    return dofs, k, m, g


def _pair_dofs(a, b):
    return np.concatenate([dofs_of(a), dofs_of(b)])


def mass_matrix(model: DriveTrain) -> sp.csr_matrix:
    """Global mass matrix M [kg, kg·m²] (shafts, disks, external inertias)."""
    t = _Triplets(model.n_dof)
    for s in model.shafts:
        dofs, _, m, _ = _shaft_blocks(s)
        t.add(dofs, m)
    for d in model.disks:
        t.add(dofs_of(d.node)[None], disk_mass(d.mass, d.polar_inertia, d.diametral_inertia,
                                               model.axis_of(d.node))[None])
    for i in model.inertias:
        t.add(dofs_of(i.node)[None], polar_inertia_mass(i.polar_inertia,
                                                        model.axis_of(i.node))[None])
    return t.csr()


def _bearing_blocks(model: DriveTrain, attr: str):
    out = []
    for b in model.bearings:
        mat = np.asarray(getattr(b, attr), dtype=float)
        if b.other is None:
            out.append((dofs_of(b.node), mat))
        else:
            p1 = model.nodes[b.node].position
            p2 = model.nodes[b.other].position
            out.append((_pair_dofs(b.node, b.other), link_element(mat, p1, p2, b.point)))
    return out


def _mesh_blocks(model: DriveTrain, attr: str):
    """(DoFs, Σ_r x_r D_rᵀ D_r) per mesh, x = k̄_r (``attr`` "stiffness") or c_r."""
    out = []
    for m in model.meshes:
        if m.slices is None:  # the single-point element, literally k̄ DᵀD
            out.append((_pair_dofs(*m.nodes), getattr(m, attr) * np.outer(m.vector, m.vector)))
            continue
        vec, k, c, _ = m.rows()
        x = k if attr == "stiffness" else c
        out.append((_pair_dofs(*m.nodes), (vec.T * x) @ vec))
    return out


def shaft_stiffness(model: DriveTrain, shaft: Shaft) -> sp.csr_matrix:
    """Stiffness K_s [N/m …] of one shaft's beam elements alone (global DoF numbering)."""
    t = _Triplets(model.n_dof)
    dofs, k, _, _ = _shaft_blocks(shaft)
    t.add(dofs, k)
    return t.csr()


def node_rigid_motions(positions) -> np.ndarray:
    """E (6 n_node × 6) [m, rad]: unit translations along X, Y, Z and unit small rotations
    about the X, Y, Z axes through the housing origin (u = e × p, θ = e at a node at p)."""
    pos = np.asarray(positions, dtype=float).reshape(-1, 3)
    e = np.zeros((pos.shape[0], 6, 6))
    e[:, :3, :3] = np.eye(3)
    e[:, 3:, 3:] = np.eye(3)
    for k in range(3):
        axis = np.zeros(3)
        axis[k] = 1.0
        e[:, :3, 3 + k] = np.cross(axis, pos)
    return e.reshape(-1, 6)


def shaft_damping_factors(model: DriveTrain, shaft: Shaft, mass: sp.spmatrix | None = None
                          ) -> tuple[sp.csr_matrix, sp.csr_matrix, np.ndarray]:
    """Sparse and low-rank parts of one shaft's internal damping, C_s = S + U W Uᵀ.

    S = β_s K_s + α_s M_s (sparse), U = M_s R (n_dof × 6, sparse), W = −α_s (Rᵀ M_s R)⁻¹
    (6 × 6) with R the shaft's rigid motions (see :func:`shaft_damping`); U, W empty when
    α_s = 0. ``mass``: the assembled M (assembled when not given) [SI].
    """
    n = model.n_dof
    c = sp.csr_matrix((n, n))
    if shaft.stiffness_damping:
        c = c + shaft.stiffness_damping * shaft_stiffness(model, shaft)
    if not shaft.mass_damping:
        return sp.csr_matrix(c), sp.csr_matrix((n, 0)), np.zeros((0, 0))
    nodes = [i for i, nd in enumerate(model.nodes) if nd.shaft == shaft.name]
    idx = (6 * np.asarray(nodes)[:, None] + np.arange(6)).ravel()
    select = sp.csr_matrix((np.ones(idx.size), (idx, idx)), shape=(n, n))
    m_s = select @ sp.csr_matrix(mass_matrix(model) if mass is None else mass) @ select
    r = np.zeros((n, 6))
    r[idx] = node_rigid_motions([model.nodes[i].position for i in nodes])
    u = sp.csr_matrix(m_s @ r)
    w = -shaft.mass_damping * np.linalg.inv(r.T @ (m_s @ r))
    return sp.csr_matrix(c + shaft.mass_damping * m_s), u, 0.5 * (w + w.T)


def shaft_damping(model: DriveTrain, shaft: Shaft, mass: sp.spmatrix | None = None
                  ) -> sp.csr_matrix:
    """Internal damping of one shaft, C_s = β_s K_s + α_s M̃_s [N·s/m …] (global numbering).

    K_s is the stiffness of the shaft's beam elements; M̃_s = M_s − M_s R (Rᵀ M_s R)⁻¹ Rᵀ M_s
    is the mass of the shaft (elements, disks, inertias on its nodes: M couples no two shafts)
    with its six rigid motions R removed, so α_s M̃_s damps the velocity relative to the
    shaft's own mean rigid motion (Rayleigh's α M made internal). Both vanish on rigid
    motions of the shaft: C_s R = 0. ``mass``: the assembled M (assembled when not given).
    M̃_s is dense over the shaft's DoFs; :func:`shaft_damping_factors` gives it as sparse plus
    rank 6 for sparse solvers.
    """
    c, u, w = shaft_damping_factors(model, shaft, mass)
    return sp.csr_matrix(c + u @ sp.csr_matrix(w) @ u.T) if w.size else c


def damping_factors(model: DriveTrain, mass: sp.spmatrix | None = None
                    ) -> tuple[sp.csr_matrix, sp.csr_matrix, np.ndarray] | None:
    """The physical damping (:func:`damping_matrix` without Rayleigh terms) as C = S + U W Uᵀ,
    S sparse, U (n_dof × 6 n_shaft) sparse, W block diagonal; None when no shaft has
    relative-mass damping (then C is sparse as it is)."""
    if not any(s.mass_damping for s in model.shafts):
        return None
    parts = [shaft_damping_factors(model, s, mass) for s in model.shafts
             if s.stiffness_damping or s.mass_damping]
    t = _Triplets(model.n_dof)
    for dofs, mat in _bearing_blocks(model, "damping") + _mesh_blocks(model, "damping"):
        t.add(dofs[None], mat[None])
    sparse = t.csr() + sum((p[0] for p in parts), sp.csr_matrix((model.n_dof, model.n_dof)))
    u = sp.hstack([p[1] for p in parts]).tocsr()
    w = np.zeros((u.shape[1], u.shape[1]))
    k = 0
    for p in parts:
        w[k:k + p[2].shape[0], k:k + p[2].shape[0]] = p[2]
        k += p[2].shape[0]
    return sp.csr_matrix(sparse), u, w


def stiffness_matrix(model: DriveTrain, include_meshes: bool = True) -> sp.csr_matrix:
    """Global mean stiffness K̄ [N/m …]: shafts, bearings/couplings and k̄ DᵀD of each mesh."""
    t = _Triplets(model.n_dof)
    for s in model.shafts:
        dofs, k, _, _ = _shaft_blocks(s)
        t.add(dofs, k)
    blocks = _bearing_blocks(model, "stiffness")
    if include_meshes:
        blocks += _mesh_blocks(model, "stiffness")
    for dofs, mat in blocks:
        t.add(dofs[None], mat[None])
    return t.csr()


def damping_matrix(
    model: DriveTrain,
    rayleigh_mass: float = 0.0,
    rayleigh_stiffness: float = 0.0,
    mass: sp.spmatrix | None = None,
    stiffness: sp.spmatrix | None = None,
) -> sp.csr_matrix:
    """Global viscous damping C = Σ_s C_s + bearing damping + Σ c_m DᵀD (+ α M + β K̄)
    [N·s/m …].

    The first three terms are the physical damping of the drive train: each shaft's C_s
    (:func:`shaft_damping`) and c_m DᵀD are internal (C r = 0 for every rigid motion r of the
    unsupported train), the bearing damping acts through the bearings and is part of the
    bearing loads (:func:`pipeline.fem.static.bearing_load_operators`). The optional Rayleigh
    terms are for library use only: α M acts on the inertial ground, and the bearing share
    β K_B of β K̄ is not in the bearing load operator (the stages express a Rayleigh β through
    :func:`pipeline.fem.damping.with_group_damping` instead).

    Parameters
    ----------
    rayleigh_mass : α [1/s]
    rayleigh_stiffness : β [s] (multiplies the full mean stiffness K̄, meshes included)
    mass, stiffness : already assembled M and K̄ (assembled here when needed and not given)
    """
    t = _Triplets(model.n_dof)
    for dofs, mat in _bearing_blocks(model, "damping") + _mesh_blocks(model, "damping"):
        t.add(dofs[None], mat[None])
    c = t.csr()
    for s in model.shafts:
        if s.stiffness_damping or s.mass_damping:
            c = c + shaft_damping(model, s, mass)
    if rayleigh_mass:
        c = c + rayleigh_mass * (mass_matrix(model) if mass is None else mass)
    if rayleigh_stiffness:
        c = c + rayleigh_stiffness * (stiffness_matrix(model) if stiffness is None else stiffness)
    return sp.csr_matrix(c)


def gyroscopic_matrices(model: DriveTrain) -> dict[str, sp.csr_matrix]:
    """Gyroscopic matrix per unit spin speed of each shaft [kg·m²], keyed by shaft name.

    Shaft s spins at Ω_s [rad/s] about its axis vector; C(Ω) = C + Σ_s Ω_s G_s. Includes the
    shaft's beam elements and the disks on its nodes (external inertias are torsional only).
    """
    out = {}
    for s in model.shafts:
        t = _Triplets(model.n_dof)
        dofs, _, _, g = _shaft_blocks(s)
        t.add(dofs, g)
        for d in model.disks:
            if model.nodes[d.node].shaft == s.name:
                t.add(dofs_of(d.node)[None], disk_gyroscopic(d.polar_inertia, s.axis)[None])
        out[s.name] = t.csr()
    return out


def mesh_rows(model: DriveTrain) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Per mesh row (see the module docstring): (mesh index (R,), k̄_r (R,) [N/m],
    e_r (R,) [m] the initial separation of the row, λ_r (R,) [1] its torsional lever over the
    mesh point's)."""
    owner, k, gap, lever = [], [], [], []
    for i, m in enumerate(model.meshes):
        _, kr, _, er = m.rows()
        owner.append(np.full(kr.size, i))
        k.append(kr)
        gap.append(er)
        lever.append(np.ones(1) if m.slices is None else m.slices.levers)
    if not owner:
        return np.zeros(0, int), np.zeros(0), np.zeros(0), np.zeros(0)
    return (np.concatenate(owner), np.concatenate(k), np.concatenate(gap),
            np.concatenate(lever))


def sum_rows_by_mesh(values, row_mesh: np.ndarray | None, axis: int = -1) -> np.ndarray:
    """Sum per-row quantities (strain energies, forces) over the rows of each mesh along
    ``axis``; ``row_mesh`` None (one row per mesh) returns them unchanged."""
    x = np.asarray(values)
    if row_mesh is None:
        return x
    owner = np.asarray(row_mesh, int)
    if np.array_equal(owner, np.arange(x.shape[axis])):
        return x
    x = np.moveaxis(x, axis, -1)
    out = np.zeros(x.shape[:-1] + (int(owner.max()) + 1,), dtype=x.dtype)
    for r, m in enumerate(owner):
        out[..., m] += x[..., r]
    return np.moveaxis(out, -1, axis)


def mesh_vectors(model: DriveTrain) -> sp.csr_matrix:
    """Mesh-row vectors as a sparse (n_row × n_dof) matrix: δ_r = D_r q [m] (one row per
    single-point mesh, one per slice of a distributed mesh, in mesh order)."""
    rows, cols, vals = [], [], []
    r0 = 0
    for m in model.meshes:
        vec = m.rows()[0]
        dofs = _pair_dofs(*m.nodes)
        for v in vec:
            rows.append(np.full(12, r0))
            cols.append(dofs)
            vals.append(np.asarray(v, float))
            r0 += 1
    if not rows:
        return sp.csr_matrix((0, model.n_dof))
    return sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(r0, model.n_dof))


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


@dataclass(frozen=True, eq=False)
class SystemMatrices:
    """Assembled model: M, K̄, C, G per shaft (keyed by shaft name), mesh-row vectors D (rows
    in ``mesh_names`` order, several per distributed mesh), mean stiffness of each row k̄_r
    [N/m], DoF table, and the names of the meshes and bearings in model order.

    row_mesh : mesh index of each row (None: one row per mesh, the identity)
    row_gap : initial separation e_r of each row [m] (None: zeros)
    row_lever : torsional lever of each row over that of its mesh point, λ_r [1] (None: ones;
        ≠ 1 only for the slices of a bevel mesh)
    damping_low_rank : C as (S, U, W) with C = S + U W Uᵀ (:func:`damping_factors`) when
        relative-mass damping makes C dense over a shaft, for sparse solvers (which check it
        against C before use); None otherwise
    """

    mass: sp.csr_matrix
    stiffness: sp.csr_matrix
    damping: sp.csr_matrix
    gyroscopic: dict[str, sp.csr_matrix]
    mesh_vectors: sp.csr_matrix
    mesh_stiffness: np.ndarray
    dofs: DofTable
    mesh_names: tuple[str, ...] = ()
    bearing_names: tuple[str, ...] = ()
    damping_low_rank: tuple | None = None
    row_mesh: np.ndarray | None = None
    row_gap: np.ndarray | None = None
    row_lever: np.ndarray | None = None

    def damping_at(self, speeds: dict[str, float]) -> sp.csr_matrix:
        """C(Ω) = C + Σ_s Ω_s G_s for shaft speeds ``speeds`` [rad/s] about the shaft axes."""
        out = self.damping.copy()
        for name, omega in speeds.items():
            out = out + float(omega) * self.gyroscopic[name]
        return sp.csr_matrix(out)


def assemble(
    model: DriveTrain, rayleigh_mass: float = 0.0, rayleigh_stiffness: float = 0.0
) -> SystemMatrices:
    """Assemble every matrix of ``model`` (see the module docstring; α [1/s], β [s])."""
    m = mass_matrix(model)
    k = stiffness_matrix(model)
    c = damping_matrix(model, rayleigh_mass, rayleigh_stiffness, m, k)
    low_rank = None if rayleigh_mass or rayleigh_stiffness else damping_factors(model, m)
    owner, k_rows, gaps, levers = mesh_rows(model)
    return SystemMatrices(
        mass=m,
        stiffness=k,
        damping=c,
        gyroscopic=gyroscopic_matrices(model),
        mesh_vectors=mesh_vectors(model),
        mesh_stiffness=k_rows,
        dofs=dof_table(model),
        mesh_names=tuple(me.name for me in model.meshes),
        bearing_names=tuple(b.name for b in model.bearings),
        damping_low_rank=low_rank,
        row_mesh=owner,
        row_gap=gaps,
        row_lever=levers,
    )
