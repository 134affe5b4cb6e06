"""Stage ``model``: the finite-element drive train of one case at one torque.

The configuration boundary of the finite-element core (:mod:`pipeline.fem`): the study's
shafts, gears, disks, bearings, couplings, inertias and meshes become a
:class:`pipeline.fem.model.DriveTrain` in the housing frame (SI), with the mean mesh
stiffnesses k̄ of the ``stiffness`` stage at this torque. The stage then

- assembles the sparse M, K̄ (mean mesh stiffness k̄ DᵀD included), the damping C of the
  bearings and meshes (c_m = 2ζ_m √(k̄ m_eq); the group damping of
  ``damping.rayleigh_stiffness`` and ``damping.modal_ratio`` is added by the basis stage,
  :mod:`pipeline.stages.basis`; nothing acts on an inertial ground) and the gyroscopic matrices
  G_s per unit speed of each shaft
  (docs/equations.md §3, §4);
- finds the rigid kinematic mode (all shafts turning together through the meshes) as the
  null space of K̄ and reports any other zero-energy motion as a singular support;
- solves the static problem K̄ q = F under the input torque balanced by the output reaction,
  with the kinematic mode removed by projection, and gives the mean mesh forces k̄ D q and the
  mean bearing loads K_B q_B (the load of the shaft on the housing);
- a mesh with ``meshes.<name>.slices`` S ≥ 2 is distributed over the face width
  (:mod:`pipeline.fem.distributed_mesh`: S Gauss slices, the share w_s of k̄ each, slice
  separations from the lead crowning and helix slope of both gears and the misalignment,
  weighted mean removed; for an analytic cylindrical pair the rows' shares, separations and
  their own stiffness and STE lines come from the tooth contact's thin slices instead,
  :func:`face_contact`, :mod:`pipeline.excitation.face`): the static load adds
  Σ k̄ w_s e_s D_sᵀ, the file holds the slice rows (``mesh_row`` dimension) with their
  static loads and each mesh's load centroid, and slices whose static load is negative
  (opened contact: the linear element is not valid there) are counted in
  ``mesh_open_slices`` and logged as a warning;
- writes everything the modes and response stages need (docs/architecture.md §1) to
  ``results/{case}/model/T{torque}.nc``.

Gear bodies are rigid disks from the gear geometry unless mass and inertias are given: an
annulus from the root diameter to the bore over the face width (cylindrical gears) or from
the mean root diameter to the bore (bevel gears), teeth neglected.
"""

from __future__ import annotations

import json
import logging
import sys
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import xarray as xr

from pipeline import numerics, registry
from pipeline.cli import run_main, run_stage, stage_parser
from pipeline.config.errors import ConfigError
from pipeline.excitation.face import FaceRows, face_rows
from pipeline.fem import assembly, record, static
from pipeline.fem.distributed_mesh import face_slices, open_slices
from pipeline.fem.model import DOF_NAMES, DriveTrain
from pipeline.io import needs, read_dataset
from pipeline.study import damping as physical
from pipeline.study.train import BuiltModel, build_drive_train
from pipeline.study.train_spec import TrainSpec, train_spec

LOG = logging.getLogger("pipeline.stages.model")

MESH_DOFS = tuple(f"{dof}_{end}" for end in ("driver", "driven") for dof in DOF_NAMES)


class MeshLoadError(ValueError):
    """A mesh whose static mean force is not a compression (the linear mesh model assumes
    contact on the configured flank)."""


@dataclass(frozen=True)
class StaticSolution:
    """Static solution of one torque (SI).

    displacement : (n_dof,) m, rad; mesh_force : (n_mesh,) N along each STE direction;
    bearing_load : (n_bearing, 6) N, N·m; output_torque : N·m (reaction at the output);
    speed_ratio : dict shaft → spin per unit input spin [1]; kinematic_mode : (n_dof,)
    row_load : (n_row,) N, static load of every mesh row (slice) k̄_r (D_r q − e_r)
    condition : κ₁ of the static system [1] (:func:`pipeline.fem.static.static_condition`,
        guard ``static_condition`` of :mod:`pipeline.numerics`)
    """

    displacement: np.ndarray
    mesh_force: np.ndarray
    bearing_load: np.ndarray
    output_torque: float
    speed_ratio: dict
    kinematic_mode: np.ndarray
    row_load: np.ndarray = field(default_factory=lambda: np.zeros(0))
    condition: float = float("nan")


def solve_static(built: BuiltModel, matrices: assembly.SystemMatrices,
                 input_torque: float) -> StaticSolution:
    """Static displacements under the input torque [N·m] and the balancing output reaction.

    Raises
    ------
    pipeline.fem.static.SingularSupportError
        A shaft unsupported in some direction (the zero-energy motions are named).
    """
    model = built.model
    basis = static.rigid_modes(matrices.stiffness, expected=None, dofs=matrices.dofs, model=model)
    load, output_torque = static.balanced_torque_load(model, basis, built.input_node,
                                                      built.input_torque(input_torque),
                                                      built.output_node)
    q = static.solve_static(matrices.stiffness, load + static.gap_load(model), basis=basis,
                            mass=matrices.mass)
    ratios = static.shaft_speed_ratios(model, basis, built.input_node)
    forces = static.mesh_forces(model, q)
    for mesh, force in zip(model.meshes, forces, strict=True):
        if not force > 0:
            raise MeshLoadError(
                f"mesh {mesh.name!r}: the static mean mesh force k̄ D q is {force:.6g} N at "
                f"{input_torque:g} N·m: the loaded flank is in tension (check "
                f"meshes.{mesh.name}.flank, operating.rotation and the driver/driven order)")
    rows = [static.slice_loads(model, q, m) for m in model.meshes]
    for m, w in zip(model.meshes, rows, strict=True):
        opened = open_slices(w)
        if opened.size:
            LOG.warning("mesh %s: %d of %d slices carry a negative static load (%s N): they "
                        "open, and the linear distributed mesh element is not valid there "
                        "(reduce the misalignment or lead slope, or raise the torque)", m.name,
                        opened.size, w.size, np.array2string(w[opened], precision=4))
    condition = static.static_condition(matrices.stiffness, basis, matrices.mass)
    return StaticSolution(q, forces, static.bearing_loads(model, q), output_torque, ratios,
                          basis[:, 0], np.concatenate(rows) if rows else np.zeros(0),
                          condition)


def static_guards(solution: StaticSolution) -> dict:
    """The model file's guard attributes (:mod:`pipeline.numerics`): the static system's
    condition number against :data:`pipeline.numerics.STATIC_CONDITION_LIMIT`, logged."""
    cond = solution.condition
    return numerics.collect([numerics.check(
        "static_condition", cond, not cond <= numerics.STATIC_CONDITION_LIMIT, LOG, "static",
        "a near-zero bearing stiffness or a nearly free mechanism; the static solution and "
        "the modes may have lost digits")])



# --------------------------------------------------------------------------------------------
# Result file
# --------------------------------------------------------------------------------------------


def triplets(prefix: str, matrix: sp.spmatrix) -> dict:
    """COO triplet variables ``prefix_row/col/value`` of a sparse matrix (the encoding of
    every matrix of the model and basis files; units and long names from
    :data:`pipeline.registry.RESULTS`)."""
    coo = sp.coo_matrix(matrix)
    dim = f"{prefix}_entry"
    return {
        f"{prefix}_row": (dim, coo.row.astype(np.int32), registry.attrs(f"{prefix}_row")),
        f"{prefix}_col": (dim, coo.col.astype(np.int32), registry.attrs(f"{prefix}_col")),
        f"{prefix}_value": (dim, coo.data, registry.attrs(f"{prefix}_value")),
    }


def face_contact(spec: TrainSpec, stiffness: dict[str, xr.Dataset]) -> dict[str, FaceRows]:
    """Rows from the tooth contact (:func:`pipeline.excitation.face.face_rows`) of every
    distributed mesh (``meshes.<name>.slices`` ≥ 2) whose stiffness file has the thin-slice
    data (``face_stiffness``, ``face_load``: analytic cylindrical pairs)."""
    out = {}
    for mesh in spec.meshes:
        ds = stiffness[mesh.name]
        if mesh.slices < 2 or "face_stiffness" not in ds:
            continue
        _, weights = face_slices(mesh.face_width, mesh.slices)
        try:
            out[mesh.name] = face_rows(mesh.face_width, ds["face_position"].values, weights,
                                       ds["face_stiffness"].values, ds["face_load"].values,
                                       ds["ste"].values)
        except ValueError as exc:
            raise ConfigError(f"meshes.{mesh.name}.slices", mesh.slices, str(exc)) from exc
    return out


def _contact_variables(model: DriveTrain, matrices: assembly.SystemMatrices,
                       face: dict[str, FaceRows], stiffness: dict[str, xr.Dataset],
                       orders: np.ndarray) -> dict:
    """Row lines of the meshes whose rows come from the tooth contact (zeros elsewhere)."""
    owner = np.asarray(matrices.row_mesh, int)
    k = np.zeros((owner.size, orders.size), complex)
    s = np.zeros_like(k)
    load = np.zeros(owner.size)
    for i, m in enumerate(model.meshes):
        if m.name not in face:
            continue
        rows = np.flatnonzero(owner == i)
        periods = int(stiffness[m.name].attrs.get("mesh_periods", 1))
        got, k_lines, s_lines = face[m.name].lines(periods)
        index = np.searchsorted(orders, got)
        k[np.ix_(rows, index)] = k_lines
        s[np.ix_(rows, index)] = s_lines
        load[rows] = face[m.name].load.mean(axis=1)
    flag = np.array([m.name in face for m in model.meshes], dtype=np.int8)
    return {
        "mesh_row_stiffness_harmonic": (("mesh_row", "order"), k,
                                        registry.attrs("mesh_row_stiffness_harmonic")),
        "mesh_row_ste_harmonic": (("mesh_row", "order"), s,
                                  registry.attrs("mesh_row_ste_harmonic")),
        "mesh_row_contact_load": ("mesh_row", load, registry.attrs("mesh_row_contact_load")),
        "mesh_face_resolved": ("mesh", flag, registry.attrs("mesh_face_resolved")),
    }


def model_dataset(built: BuiltModel, matrices: assembly.SystemMatrices,
                  solution: StaticSolution, stiffness: dict[str, xr.Dataset],
                  input_torque: float, face: dict[str, FaceRows] | None = None) -> xr.Dataset:
    """The ``model`` stage result (encoding documented in ``config/README.md``)."""
    model = built.model
    dofs = matrices.dofs
    names_mesh = [m.name for m in model.meshes]
    names_bearing = [b.name for b in model.bearings]
    names_shaft = [s.name for s in model.shafts]
    data = {}
    for prefix in ("mass", "stiffness", "damping"):
        data.update(triplets(prefix, getattr(matrices, prefix)))
    gyro = sp.vstack([sp.coo_matrix(matrices.gyroscopic[s]) for s in names_shaft]).tocoo() \
        if names_shaft else sp.coo_matrix((0, matrices.mass.shape[0]))
    n = matrices.mass.shape[0]
    gyro_shaft = (gyro.row // n).astype(np.int32)
    gyro = sp.coo_matrix((gyro.data, (gyro.row % n, gyro.col)), shape=(n, n))
    data.update(triplets("gyroscopic", gyro))
    data["gyroscopic_shaft"] = ("gyroscopic_entry", gyro_shaft,
                                registry.attrs("gyroscopic_shaft"))
    data["dof_node"] = ("dof", dofs.node.astype(np.int32), registry.attrs("dof_node"))
    data["dof_shaft"] = ("dof", dofs.shaft.astype(str), registry.attrs("dof_shaft"))
    data["dof_station"] = ("dof", dofs.station, registry.attrs("dof_station"))
    data["dof_position"] = (("dof", "xyz"), dofs.position, registry.attrs("dof_position"))
    data["dof_name"] = ("dof", dofs.dof.astype(str), registry.attrs("dof_name"))
    bearing_nodes = np.array([[b.node, -1 if b.other is None else b.other]
                              for b in model.bearings], dtype=np.int32).reshape(-1, 2)
    data["bearing_nodes"] = (("bearing", "end"), bearing_nodes, registry.attrs("bearing_nodes"))
    data["bearing_stiffness"] = (("bearing", "component", "component_2"),
                                 np.array([b.stiffness for b in model.bearings]).reshape(-1, 6, 6),
                                 registry.attrs("bearing_stiffness"))
    data["bearing_damping"] = (("bearing", "component", "component_2"),
                               np.array([b.damping for b in model.bearings]).reshape(-1, 6, 6),
                               registry.attrs("bearing_damping"))
    geo = [built.mesh_geometry[m] for m in names_mesh]
    data["mesh_vector"] = (("mesh", "mesh_dof"), np.array([m.vector for m in model.meshes]),
                           registry.attrs("mesh_vector"))
    data["mesh_nodes"] = (("mesh", "end"), np.array([m.nodes for m in model.meshes],
                                                     dtype=np.int32).reshape(-1, 2),
                          registry.attrs("mesh_nodes"))
    data["mean_mesh_stiffness"] = ("mesh", np.array([m.stiffness for m in model.meshes]),
                                   registry.attrs("mean_mesh_stiffness"))
    data["mesh_damping"] = ("mesh", np.array([m.damping for m in model.meshes]),
                            registry.attrs("mesh_damping"))
    data["mesh_point"] = (("mesh", "xyz"), np.array([g.point for g in geo]).reshape(-1, 3),
                          registry.attrs("mesh_point"))
    data["mesh_direction"] = (("mesh", "xyz"), np.array([g.direction for g in geo]).reshape(-1, 3),
                              registry.attrs("mesh_direction"))
    for kind in ("tangential", "radial", "axial"):
        data[f"mesh_driver_{kind}"] = ("mesh", np.array([getattr(g, f"{kind}_1") for g in geo]),
                                       registry.attrs(f"mesh_driver_{kind}"))
    # fluctuation data of the stiffness stage on a common order grid
    orders = np.unique(np.concatenate([stiffness[m]["order"].values for m in names_mesh]))
    for var in ("mesh_stiffness_harmonic", "ste_harmonic"):
        table = np.zeros((len(names_mesh), orders.size), dtype=complex)
        for i, m in enumerate(names_mesh):
            lines = stiffness[m][var]
            index = np.searchsorted(orders, lines["order"].values)
            table[i, index] = lines.values
        data[var] = (("mesh", "order"), table, registry.attrs(var))
    data["pinion_teeth"] = ("mesh", np.array([int(stiffness[m]["pinion_teeth"])
                                              for m in names_mesh], dtype=np.int32),
                            registry.attrs("pinion_teeth"))
    data["measuring_radius"] = ("mesh", np.array([float(stiffness[m]["measuring_radius"])
                                                  for m in names_mesh]),
                                registry.attrs("measuring_radius"))
    data["normal_load"] = ("mesh", np.array([float(stiffness[m]["normal_load"])
                                             for m in names_mesh]), registry.attrs("normal_load"))
    data["shaft_speed_ratio"] = ("shaft", np.array([solution.speed_ratio[s]
                                                    for s in names_shaft]),
                                 registry.attrs("shaft_speed_ratio"))
    data["kinematic_mode"] = ("dof", solution.kinematic_mode, registry.attrs("kinematic_mode"))
    data["static_displacement"] = ("dof", solution.displacement,
                                   registry.attrs("static_displacement"))
    data["mean_mesh_force"] = ("mesh", solution.mesh_force, registry.attrs("mean_mesh_force"))
    data.update(_row_variables(model, matrices, solution))
    data.update(_contact_variables(model, matrices, face or {}, stiffness, orders))
    data["mean_bearing_load"] = (("bearing", "component"), solution.bearing_load,
                                 registry.attrs("mean_bearing_load"))
    data["input_torque"] = ((), float(input_torque), registry.attrs("input_torque"))
    data["output_torque"] = ((), solution.output_torque, registry.attrs("output_torque"))
    data["input_node"] = ((), np.int32(built.input_node), registry.attrs("input_node"))
    data["output_node"] = ((), np.int32(built.output_node), registry.attrs("output_node"))
    coords = {
        "dof": ("dof", np.arange(n, dtype=np.int32), registry.attrs("dof")),
        "xyz": ("xyz", ["X", "Y", "Z"], registry.attrs("xyz")),
        "bearing": ("bearing", names_bearing, registry.attrs("bearing")),
        "component": ("component", list(registry.COMPONENTS), registry.attrs("component")),
        "component_2": ("component_2", list(registry.COMPONENTS), registry.attrs("component_2")),
        "end": ("end", ["first", "second"], registry.attrs("end")),
        "mesh": ("mesh", names_mesh, registry.attrs("mesh")),
        "mesh_dof": ("mesh_dof", list(MESH_DOFS), registry.attrs("mesh_dof")),
        "order": ("order", orders, registry.attrs("order")),
        "shaft": ("shaft", names_shaft, registry.attrs("shaft")),
    }
    attrs = {"matrix_encoding": "each sparse matrix X is stored as COO triplets X_row, X_col, "
             "X_value (0-based global DoF indices, duplicates to be summed); the gyroscopic "
             "entries carry gyroscopic_shaft, the index of their shaft: "
             "C(Omega) = C + sum_s Omega_s G_s with Omega_s = shaft_speed_ratio_s Omega_input",
             "drive_sense": json.dumps(built.drive_sense, sort_keys=True),
             "load_sense": int(built.load_sense),
             "drive_train": record.dumps(model),
             "mesh_geometry": record.dumps(dict(built.mesh_geometry)),
             "model_encoding": "drive_train and mesh_geometry: exact JSON records of the "
             "finite-element model (pipeline.fem.record); the later stages rebuild the model "
             "from them and check it against the stored M, K and C",
             **static_guards(solution)}
    return xr.Dataset(data, coords=coords, attrs=attrs)


def _row_variables(model: DriveTrain, matrices: assembly.SystemMatrices,
                   solution: StaticSolution) -> dict:
    """Mesh rows (one per single-point mesh, one per slice of a distributed mesh)."""
    pos = np.concatenate([np.zeros(1) if m.slices is None else m.slices.positions
                          for m in model.meshes]) if model.meshes else np.zeros(0)
    owner = np.asarray(matrices.row_mesh, dtype=np.int32)
    loads = solution.row_load
    opened = np.array([open_slices(loads[owner == i]).size for i in range(len(model.meshes))],
                      dtype=np.int32)
    total = np.array([loads[owner == i].sum() for i in range(len(model.meshes))])
    centroid = np.array([pos[owner == i] @ loads[owner == i] / t if t else 0.0
                         for i, t in enumerate(total)])
    return {
        "mesh_row_mesh": ("mesh_row", owner, registry.attrs("mesh_row_mesh")),
        "mesh_row_position": ("mesh_row", pos, registry.attrs("mesh_row_position")),
        "mesh_row_vector": (("mesh_row", "mesh_dof"), np.concatenate(
            [m.rows()[0] for m in model.meshes]).reshape(-1, 12),
            registry.attrs("mesh_row_vector")),
        "mesh_row_lever_ratio": ("mesh_row", np.asarray(matrices.row_lever, float),
                                 registry.attrs("mesh_row_lever_ratio")),
        "mesh_row_stiffness": ("mesh_row", np.asarray(matrices.mesh_stiffness, float),
                               registry.attrs("mesh_row_stiffness")),
        "mesh_row_gap": ("mesh_row", np.asarray(matrices.row_gap, float),
                         registry.attrs("mesh_row_gap")),
        "mean_mesh_row_load": ("mesh_row", loads, registry.attrs("mean_mesh_row_load")),
        "mesh_open_slices": ("mesh", opened, registry.attrs("mesh_open_slices")),
        "mesh_load_centroid": ("mesh", centroid, registry.attrs("mesh_load_centroid")),
    }


def compute_model(case_config: dict, stiffness: dict[str, xr.Dataset], input_torque: float,
                  case: str | None = None) -> xr.Dataset:
    """The ``model`` stage: the case's drive-train spec (:func:`train_spec` of the validated
    ``case_config``), build, assemble, solve the statics, collect the result. The model
    holds the bearing and mesh damping; the group damping of ``damping.rayleigh_stiffness``
    and ``damping.modal_ratio`` is the ``basis`` stage's (:mod:`pipeline.stages.basis`)."""
    mean = {name: float(ds["mean_mesh_stiffness"]) for name, ds in stiffness.items()}
    spec = train_spec(case_config, case)
    face = face_contact(spec, stiffness)
    built = build_drive_train(spec, mean,
                              {n: (rows.shares, rows.gaps) for n, rows in face.items()})
    for name, rows in face.items():
        LOG.info("mesh %s: %d slice rows from the tooth contact, mean stiffness shares %s, "
                 "static separations %s m", name, rows.shares.size,
                 np.array2string(rows.shares, precision=4),
                 np.array2string(rows.gaps, precision=3))
    matrices = assembly.assemble(built.model)
    LOG.info("model: %d nodes, %d DoF, %d bearings, %d meshes; nnz(K) = %d",
             len(built.model.nodes), built.model.n_dof, len(built.model.bearings),
             len(built.model.meshes), matrices.stiffness.nnz)
    solution = solve_static(built, matrices, input_torque)
    LOG.info("static: output torque %.6g N*m, mesh forces %s N", solution.output_torque,
             np.array2string(solution.mesh_force, precision=6))
    physical.check_internal(built.model, matrices.damping)
    return model_dataset(built, matrices, solution, stiffness, input_torque, face)


def stored_drive_train(model_ds: xr.Dataset, model: assembly.DriveTrain | None = None,
                       checks: tuple = ()) -> BuiltModel:
    """The drive train of a model-stage result, from the file alone: the exact record of the
    assembled model (attribute ``drive_train``, :mod:`pipeline.fem.record`: bearing and mesh
    damping; the group damping is the basis file's,
    :func:`pipeline.stages.basis.damped_drive_train`),
    the mesh geometries, senses and input/output nodes; checked against the file's M, K and C.

    ``model`` replaces the record (the basis file's damped train) and ``checks`` the matrices
    it is checked against, (matrix name, dataset, file label, stage to rerun) each; default:
    M, K and C of this file. :class:`StoredModelError` names the file and the matrix when they
    differ (a file edited or written by another version)."""
    where = _source(model_ds, "the model file")
    for key in ("drive_train", "mesh_geometry", "drive_sense"):
        if key not in model_ds.attrs:
            raise StoredModelError(f"{where}: attribute {key!r} is missing (written by an "
                                   "older pipeline version): rerun the model stage")
    if model is None:
        model = record.loads(model_ds.attrs["drive_train"])
    built = BuiltModel(model, record.loads(model_ds.attrs["mesh_geometry"]),
                       json.loads(model_ds.attrs["drive_sense"]), int(model_ds["input_node"]),
                       int(model_ds["output_node"]), int(model_ds.attrs.get("load_sense", 1)))
    if [m.name for m in model.meshes] != model_ds["mesh"].values.tolist():
        raise StoredModelError(f"{where}: the meshes of the stored model differ from its "
                               "mesh coordinate")
    assemble_one = {"mass": assembly.mass_matrix, "stiffness": assembly.stiffness_matrix,
                    "damping": assembly.damping_matrix}
    for name, ds, label, stage in checks or tuple((n, model_ds, "model", "model")
                                                  for n in assemble_one):
        stored = physical.stored_matrix(ds, name)
        gap = abs(assemble_one[name](model) - stored)
        scale = abs(stored).max() if stored.nnz else 0.0
        if gap.nnz and gap.max() > 1e-12 * max(scale, 1e-300):
            raise StoredModelError(f"{_source(ds, f'the {label} file')}: the stored drive train "
                                   f"does not reproduce the {label} file's {name} matrix "
                                   f"(largest difference {gap.max():.3e} of {scale:.3e}): "
                                   f"delete it and rerun the {stage} stage")
    return built


def _source(ds: xr.Dataset, fallback: str) -> str:
    """The file a dataset was read from (xarray's ``encoding['source']``), else ``fallback``."""
    return str(ds.encoding.get("source") or fallback)


class StoredModelError(RuntimeError):
    """A model file whose stored model is missing or does not match its matrices; the
    message names the file (when the dataset was read from one) and the stage to rerun."""


def main(argv: list[str] | None = None) -> int:
    """Command line: ``python -m pipeline.stages.model --slice JSON --stiffness MESH=FILE ...``."""
    parser = stage_parser("pipeline.stages.model", __doc__)
    parser.add_argument("--stiffness", nargs="+", required=True,
                        help="MESH=FILE results of the stiffness stage")
    args = parser.parse_args(argv)
    stiffness = {}
    for item in args.stiffness:
        name, path = item.split("=", 1)
        stiffness[name] = read_dataset(path, stage="stiffness", require=needs("model", "stiffness"),
                                       same={"mesh": name})
    run_stage("model", args, lambda piece: compute_model(
        piece["case_config"], stiffness, piece["input_torque"], piece["case"]), LOG)
    return 0


if __name__ == "__main__":
    sys.exit(run_main(main, "model"))
