"""Shared helpers of the tests/fem suite (small dense eigen-solvers and constraints)."""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from pipeline.fem.assembly import assemble
from pipeline.fem.builder import DriveTrainBuilder
from pipeline.fem.frames import local_frame
from pipeline.fem.model import Material

STEEL = Material(youngs_modulus=210e9, poisson_ratio=0.3, density=7850.0)


def one_shaft(axis=(1, 0, 0), sections=((1.0, 0.02, 0.0),), elements=20, shear=True,
              rotary_inertia=True, material=STEEL, origin=(0.0, 0.0, 0.0), stations=()):
    """A single meshed shaft; returns (model, SystemMatrices)."""
    b = DriveTrainBuilder()
    b.add_shaft("s", material, axis, origin, sections, stations=stations,
                elements_per_section=elements, shear=shear, rotary_inertia=rotary_inertia)
    model = b.build()
    return model, assemble(model)


def local_dof_rows(model, node, names):
    """Constraint rows (k, n_dof) fixing local DoFs of ``node``: names from u v w tx ty tz."""
    r = local_frame(model.axis_of(node))
    comp = {"u": (0, 0), "v": (0, 1), "w": (0, 2), "tx": (3, 0), "ty": (3, 1), "tz": (3, 2)}
    rows = []
    for name in names:
        off, k = comp[name]
        row = np.zeros(model.n_dof)
        row[6 * node + off: 6 * node + off + 3] = r[k]
        rows.append(row)
    return np.array(rows)


def reduce(constraints, *mats):
    """Project dense matrices on the kernel of the constraint rows: Tᵀ A T."""
    t = sla.null_space(np.atleast_2d(constraints))
    return t, [t.T @ (m.toarray() if hasattr(m, "toarray") else m) @ t for m in mats]


def frequencies(k, m):
    """Undamped natural angular frequencies [rad/s] (dense generalized eigh), ascending."""
    lam = sla.eigh(k, m, eigvals_only=True)
    return np.sqrt(np.clip(lam, 0.0, None))


def state_space_modes(m, c, k):
    """Eigenvalues λ and displacement eigenvectors of M q̈ + C q̇ + K q = 0 (dense)."""
    n = m.shape[0]
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(m, k), -np.linalg.solve(m, c)]])
    lam, vec = np.linalg.eig(a)
    return lam, vec[:n]
