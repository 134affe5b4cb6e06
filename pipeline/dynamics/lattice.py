"""Frequency lattice of the multi-mesh harmonic balance (notes §2.4, hyper-time form).

Mesh m excites at the orders n·fe_m; the response of the linear time-periodic system lives on
the lattice f_k = Σ_m k_m fe_m, k ∈ Zᴹ, |k_m| ≤ N (a box: 1-D harmonics −N…N for one mesh,
the 2-D lattice p·fe1 + q·fe2 for two, and so on). Lattice points of equal physical
frequency (commensurate mesh frequencies, e.g. fe2/fe1 = z₃/z₂) are distinct unknowns of the
torus formulation; they are summed exactly once when lines are reported.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

__all__ = ["Lattice", "LineGroups", "as_speed_mesh", "build_lattice", "common_period",
           "group_lines", "mesh_frequency_ratios"]


def as_speed_mesh(mesh_frequencies, n_mesh: int) -> np.ndarray:
    """Mesh frequencies [Hz] as (n_speed, n_mesh): a scalar is one speed of one mesh, a 1-D
    array is a sweep of one mesh (n_mesh = 1) or one speed point of every mesh."""
    fe = np.asarray(mesh_frequencies, float)
    if fe.ndim == 0:
        fe = fe.reshape(1, 1)
    elif fe.ndim == 1:
        fe = fe[:, None] if n_mesh == 1 else fe[None, :]
    if fe.ndim != 2 or fe.shape[1] != n_mesh:
        raise ValueError(f"mesh_frequencies of shape {np.shape(mesh_frequencies)} for "
                         f"{n_mesh} mesh(es): expected (n_speed, n_mesh)")
    return fe


@dataclass(frozen=True, eq=False)
class Lattice:
    """Lattice points k (P × n_mesh, integer orders) with the index of −k and of k − j e_m.

    points : orders k (P, n_mesh)
    negative : index of −k for each point (P,)
    harmonics : N, the bound |k_m| ≤ N
    """

    points: np.ndarray
    negative: np.ndarray
    harmonics: int

    @property
    def size(self) -> int:
        return self.points.shape[0]

    @property
    def n_mesh(self) -> int:
        return self.points.shape[1]

    def index(self, orders) -> int:
        """Index of the point with orders ``orders`` (−1 when outside the lattice)."""
        k = np.asarray(orders, int)
        if np.any(np.abs(k) > self.harmonics):
            return -1
        w = 2 * self.harmonics + 1
        return int(np.sum((k + self.harmonics) * w ** np.arange(self.n_mesh)[::-1]))

    def shift(self, mesh: int, j: int) -> np.ndarray:
        """Index of k − j e_mesh for every point (−1 outside the lattice), (P,)."""
        w = 2 * self.harmonics + 1
        km = self.points[:, mesh] - j
        ok = np.abs(km) <= self.harmonics
        out = np.arange(self.size) - j * w ** (self.n_mesh - 1 - mesh)
        return np.where(ok, out, -1)


def build_lattice(n_mesh: int, harmonics: int) -> Lattice:
    """Box lattice |k_m| ≤ N of ``n_mesh`` meshes, (2N+1)^n_mesh points, lexicographic order
    (so that −k is the mirrored index)."""
    if harmonics < 0 or n_mesh < 1:
        raise ValueError(f"need harmonics ≥ 0 and at least one mesh, got {harmonics}, {n_mesh}")
    rng = range(-harmonics, harmonics + 1)
    pts = np.array(list(itertools.product(rng, repeat=n_mesh)), dtype=int).reshape(-1, n_mesh)
    return Lattice(pts, np.arange(pts.shape[0])[::-1].copy(), harmonics)


def mesh_frequency_ratios(mesh_frequencies: np.ndarray, rtol: float = 1e-9) -> np.ndarray:
    """fe_m / fe_0 shared by every speed point [1]; ValueError if they vary between speeds
    (one call handles one gear train, whose ratios are fixed by tooth counts)."""
    fe = np.atleast_2d(np.asarray(mesh_frequencies, float))
    if np.any(fe <= 0):
        raise ValueError("mesh frequencies must be > 0 Hz")
    ratios = fe / fe[:, :1]
    if np.any(np.abs(ratios - ratios[0]) > rtol * np.abs(ratios[0])):
        raise ValueError("mesh frequency ratios differ between speed points; solve each "
                         "ratio set separately")
    return ratios[0]


@dataclass(frozen=True, eq=False)
class LineGroups:
    """Physical lines f_l ≥ 0 and the lattice points summed into each.

    members : for each line, the indices of the lattice points of that frequency (f ≥ 0 side;
        for the 0 Hz line both k and −k are members)
    orders : representative orders of each line (smallest Σ|k_m|, then lexicographically
        largest) (n_line, n_mesh)
    relative_frequency : f_l / fe_0 (n_line,)
    point_line : line index of each lattice point with f_k ≥ 0, −1 for f_k < 0 (P,)
    """

    members: tuple[np.ndarray, ...]
    orders: np.ndarray
    relative_frequency: np.ndarray
    point_line: np.ndarray

    @property
    def n_line(self) -> int:
        return len(self.members)

    def collisions(self) -> list[int]:
        """Lines that sum more than one lattice point (positive frequency) or, at 0 Hz, more
        than the origin."""
        return [i for i, mem in enumerate(self.members)
                if (mem.size > 1 and self.relative_frequency[i] > 0) or
                (self.relative_frequency[i] == 0 and mem.size > 1)]


def group_lines(lattice: Lattice, ratios: np.ndarray, tol: float = 1e-9) -> LineGroups:
    """Group lattice points by physical frequency Σ k_m r_m (r_m = fe_m/fe_0), keeping f ≥ 0.

    Frequencies within ``tol`` (relative to max r_m) are equal: a commensurate collision.
    """
    rel = lattice.points @ np.asarray(ratios, float)
    scale = tol * float(np.max(np.abs(ratios)))
    key = np.round(rel / scale).astype(np.int64)
    point_line = np.full(lattice.size, -1)
    pos = np.flatnonzero(key >= 0)
    uniq, inv = np.unique(key[pos], return_inverse=True)
    point_line[pos] = inv
    members = []
    orders = []
    for i in range(uniq.size):
        mem = pos[inv == i]
        members.append(mem)
        pts = lattice.points[mem]
        l1 = np.abs(pts).sum(axis=1)
        best = np.lexsort(tuple(-pts[:, c] for c in range(pts.shape[1] - 1, -1, -1)) + (l1,))
        orders.append(pts[best[0]])
    return LineGroups(tuple(members), np.array(orders, int).reshape(-1, lattice.n_mesh),
                      uniq * scale, point_line)


def common_period(mesh_frequencies: np.ndarray, max_denominator: int = 1000,
                  rtol: float = 1e-9) -> float:
    """Common period T [s] of mesh frequencies fe_m [Hz] (one speed point): T = q/fe_0 with
    fe_m/fe_0 = p_m/q rational; ValueError when a ratio is not rational within ``rtol`` and
    denominator ``max_denominator``."""
    fe = np.atleast_1d(np.asarray(mesh_frequencies, float))
    q = 1
    for r in fe[1:] / fe[0]:
        fr = Fraction(float(r)).limit_denominator(max_denominator)
        if abs(float(fr) - r) > rtol * r:
            raise ValueError(f"mesh frequency ratio {r!r} is not rational (denominator ≤ "
                             f"{max_denominator}): no common period")
        q = q * fr.denominator // np.gcd(q, fr.denominator)
    return q / fe[0]
