"""Finite-element core of the drive-train model (pure physics, SI units).

Modules
-------
frames       local shaft frames (x = spin axis) and rotations to the housing frame
beam         3D Timoshenko shaft element (12×12 K, M, G per unit speed) and shaft meshing
disk         rigid disks / gear bodies (6×6 M, G) and annulus inertias
bearing      6×6 bearing/coupling matrices, to ground or between two nodes
mesh_vector  gear-mesh coupling vector D (cylindrical and spiral bevel)
distributed_mesh  mesh element distributed over the face width (slices D_s, lead gaps)
model        frozen-dataclass drive-train description (nodes, elements, meshes, DriveTrain)
builder      DriveTrainBuilder: a DriveTrain by shaft names and stations; mesh damping
assembly     DoF table and sparse assembly (M, K, C, G_s, D, SystemMatrices)
static       static solution with the kinematic mode(s) removed by projection; mesh and
             bearing loads

Elements only return local matrices; assembly and solves are free functions on matrices.
Nodal DoFs: u, v, w, θX, θY, θZ in the housing frame (small rotations).
"""

from .assembly import (
    DofTable,
    SystemMatrices,
    assemble,
    damping_matrix,
    dof_table,
    gyroscopic_matrices,
    mass_matrix,
    mesh_rows,
    mesh_vectors,
    stiffness_matrix,
)
from .beam import HollowSection, ShaftMesh, beam_matrices, cowper_shear_factor, mesh_shaft
from .bearing import bearing_matrix, bearing_to_housing, link_element
from .builder import DriveTrainBuilder, mesh_damping, mesh_equivalent_mass
from .disk import annulus_inertia, disk_gyroscopic, disk_mass
from .distributed_mesh import MeshSlices, distributed_mesh, face_slices, lead_gaps
from .frames import local_frame
from .mesh_vector import (
    MeshGeometry,
    bevel_mesh,
    bevel_thrust_case,
    cylindrical_mesh,
    mesh_vector_from,
)
from .model import (
    DOF_NAMES,
    BeamElement,
    Bearing,
    Disk,
    DriveTrain,
    Inertia,
    Material,
    Mesh,
    Node,
    Shaft,
)
from .static import (
    SingularSupportError,
    balanced_torque_load,
    bearing_load_operators,
    bearing_loads,
    expected_rigid_modes,
    gap_load,
    mesh_forces,
    mesh_frequency_per_rpm,
    null_space,
    rigid_modes,
    shaft_speed_ratios,
    slice_loads,
    solve_static,
    torque_load,
)

__all__ = [
    "DOF_NAMES", "BeamElement", "Bearing", "Disk", "DofTable", "DriveTrain", "DriveTrainBuilder",
    "HollowSection", "Inertia", "Material", "Mesh", "MeshGeometry", "MeshSlices", "Node",
    "Shaft", "ShaftMesh",
    "SingularSupportError", "SystemMatrices", "annulus_inertia", "assemble",
    "balanced_torque_load", "beam_matrices", "bearing_load_operators", "bearing_loads",
    "bearing_matrix", "bearing_to_housing", "bevel_mesh", "bevel_thrust_case",
    "cowper_shear_factor", "cylindrical_mesh", "damping_matrix", "disk_gyroscopic", "disk_mass",
    "distributed_mesh", "dof_table", "expected_rigid_modes", "face_slices", "gap_load",
    "gyroscopic_matrices", "lead_gaps", "link_element", "local_frame",
    "mass_matrix", "mesh_damping", "mesh_equivalent_mass", "mesh_forces",
    "mesh_frequency_per_rpm", "mesh_shaft",
    "mesh_rows", "mesh_vector_from", "mesh_vectors", "null_space", "rigid_modes",
    "shaft_speed_ratios", "slice_loads", "solve_static", "stiffness_matrix", "torque_load",
]
