"""The drive-train description: frozen dataclasses of nodes, elements and meshes (SI).

A :class:`DriveTrain` is independent of any configuration format: a config builder (or a
test) fills it directly or through :class:`pipeline.fem.builder.DriveTrainBuilder`, and
:func:`pipeline.fem.assembly.assemble` turns it into matrices. Every quantity is SI and in the
housing frame (docs/frames.md §1): node i sits on a shaft at a station [m] along the shaft's
axis and owns the global DoFs 6i … 6i + 5 in the order u, v, w [m], θX, θY, θZ [rad]
(:data:`DOF_NAMES`).

Elements (docs/frames.md §3): Timoshenko shaft elements of hollow circular section
(:class:`BeamElement`, grouped by :class:`Shaft` with its spin axis and internal damping
β_s, α_s), rigid disks and gear bodies (:class:`Disk`), bearings and couplings with 6×6
stiffness and damping to ground or between two nodes (:class:`Bearing`), external polar
inertias on the spin rotation (:class:`Inertia`), and gear meshes k̄ DᵀD with the mesh vector D
of docs/mesh-vector.md §1, at one point or distributed over the face width
(:class:`Mesh`, docs/mesh-vector.md §6). :class:`Material` is
:class:`pipeline.gears.spec.Material`. :class:`DriveTrain` checks on construction that every
element names existing nodes of the right shaft and that no mass, stiffness or damping is
negative.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from pipeline.gears.spec import Material

from .distributed_mesh import MeshSlices
from .frames import unit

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
    damping C_s = β_s K_s + α_s M̃_s (:func:`pipeline.fem.assembly.shaft_damping`); neither
    transmits a force for a rigid motion of the shaft, so neither acts on the inertial
    ground.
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
    damping : mesh damping c_m [N·s/m] (see :func:`pipeline.fem.builder.mesh_damping`)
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
