"""Frequency lattice of the multi-mesh harmonic balance (docs/solvers.md §2.1, hyper-time form).

Mesh m excites at the orders n·fe_m; pitch errors, runout and eccentricity add lines at the
rotation orders j·f_s of a shaft s (sidebands n·fe_m + j·f_s, fe_m = z_m f_s for the pinion
shaft). The response of the linear time-periodic system lives on the lattice

    f_k = Σ_m k_m fe_m + Σ_s j_s f_s,   |k_m| ≤ N,  |j_s| ≤ J,

one dimension per mesh and one per shaft whose rotation orders appear in some excitation
(no shaft dimension: the mesh lattice, 1-D harmonics −N…N for one mesh, p·fe1 + q·fe2 for
two). Every dimension frequency is an integer multiple w_d of the true common fundamental f0
of the train (the gcd of the mesh and excitation-carrying shaft frequencies), so the
frequency of a point is the integer k·w in units of f0 and lattice points of equal physical
frequency (commensurate tooth counts, fe1 = z₁ f_input, ...) are grouped exactly, in integer
arithmetic. They are distinct unknowns of the torus formulation and are summed exactly once
when lines are reported. The lattice may be pruned to the points reachable from the
excitation (a set symmetric about the origin, kept in lexicographic order so that −k of
point i is point P−1−i).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

__all__ = ["Lattice", "LineGroups", "as_speed_mesh", "build_lattice", "common_period",
           "frequency_weights",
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


def frequency_weights(ratios: Sequence, max_denominator: int = 10**6,
                      rtol: float = 1e-9) -> np.ndarray:
    """Integer frequencies w_d (D,) of the lattice dimensions in units of their common
    fundamental f0 = f_0 / w_0, from the ratios f_d / f_0 [1] (floats, recognised as rationals
    with denominator ≤ ``max_denominator`` within ``rtol``, or exact ``Fraction``s);
    gcd(w) = 1. ValueError when a ratio is not rational within tolerance."""
    fr = []
    for r in ratios:
        if isinstance(r, Fraction):
            fr.append(r)
            continue
        x = Fraction(float(r)).limit_denominator(max_denominator)
        if x <= 0 or abs(float(x) - float(r)) > rtol * abs(float(r)):
            raise ValueError(f"frequency ratio {float(r)!r} is not a positive rational "
                             f"(denominator ≤ {max_denominator}): no common fundamental")
        fr.append(x)
    den = math.lcm(*(x.denominator for x in fr))
    w = [int(x * den) for x in fr]
    g = math.gcd(*w)
    return np.array([v // g for v in w], dtype=np.int64)


@dataclass(frozen=True, eq=False)
class Lattice:
    """Lattice points k (P × D integer orders; D = n_mesh + n_shaft: mesh orders k_m first,
    then shaft orders j_s) with the index of −k.

    points : orders (P, D), lexicographic, symmetric about the origin (point P//2)
    negative : index of −k for each point (P,) (= P−1−i)
    harmonics : N, the bound |k_m| ≤ N
    shaft_harmonics : J, the bound |j_s| ≤ J (0 when there is no shaft dimension)
    n_mesh : number of mesh dimensions (the first ones)
    weights : integer frequency of each dimension in units of f0 (D,), or None (then the
        frequencies are grouped by the caller's float ratios)
    shafts : names of the shaft dimensions (n_shaft,)
    """

    points: np.ndarray
    negative: np.ndarray
    harmonics: int
    shaft_harmonics: int = 0
    n_mesh: int | None = None
    weights: np.ndarray | None = None
    shafts: tuple[str, ...] = ()

    def __post_init__(self):
        if self.n_mesh is None:
            object.__setattr__(self, "n_mesh", self.points.shape[1])
        bounds = np.array([self.harmonics] * self.n_mesh
                          + [self.shaft_harmonics] * (self.n_dim - self.n_mesh))
        width = 2 * bounds + 1
        radix = np.ones(self.n_dim, dtype=np.int64)
        for d in range(self.n_dim - 2, -1, -1):
            radix[d] = radix[d + 1] * width[d + 1]
        table = np.full(int(np.prod(width)), -1, dtype=np.int64)
        table[(self.points + bounds) @ radix] = np.arange(self.size)
        object.__setattr__(self, "_bounds", bounds)
        object.__setattr__(self, "_radix", radix)
        object.__setattr__(self, "_table", table)

    @property
    def size(self) -> int:
        return self.points.shape[0]

    @property
    def n_dim(self) -> int:
        return self.points.shape[1]

    @property
    def n_shaft(self) -> int:
        return self.n_dim - self.n_mesh

    @property
    def origin(self) -> int:
        return self.size // 2

    def lookup(self, orders: np.ndarray) -> np.ndarray:
        """Index of each row of ``orders`` (…, D) (−1 outside the lattice)."""
        k = np.asarray(orders, np.int64)
        ok = np.all(np.abs(k) <= self._bounds, axis=-1)
        code = np.where(ok, (np.where(ok[..., None], k, 0) + self._bounds) @ self._radix, 0)
        return np.where(ok, self._table[code], -1)

    def index(self, orders) -> int:
        """Index of the point with orders ``orders`` (D,) (−1 when outside the lattice)."""
        return int(self.lookup(np.asarray(orders, int).reshape(1, -1))[0])

    def shift_by(self, offset) -> np.ndarray:
        """Index of k − ``offset`` (D,) for every point (−1 outside the lattice), (P,)."""
        return self.lookup(self.points - np.asarray(offset, np.int64)[None])

    def shift(self, mesh: int, j: int) -> np.ndarray:
        """Index of k − j e_mesh for every point (−1 outside the lattice), (P,)."""
        e = np.zeros(self.n_dim, np.int64)
        e[mesh] = j
        return self.shift_by(e)

    def frequencies(self, base: np.ndarray) -> np.ndarray:
        """Frequency of every point (n_s, P) for the dimension frequencies ``base`` (n_s, D)
        (fe_m then f_s; any unit)."""
        return np.atleast_2d(base) @ self.points.T.astype(float)


def _box(n_mesh: int, harmonics: int, n_shaft: int, shaft_harmonics: int) -> np.ndarray:
    rng = [range(-harmonics, harmonics + 1)] * n_mesh
    rng += [range(-shaft_harmonics, shaft_harmonics + 1)] * n_shaft
    return np.array(list(itertools.product(*rng)), dtype=np.int64).reshape(-1, n_mesh + n_shaft)


def build_lattice(n_mesh: int, harmonics: int, n_shaft: int = 0, shaft_harmonics: int = 0,
                  weights: np.ndarray | None = None, shafts: Sequence[str] = (),
                  keep: np.ndarray | None = None) -> Lattice:
    """Box lattice |k_m| ≤ N (meshes), |j_s| ≤ J (shafts), lexicographic order (so that −k
    is the mirrored index); (2N+1)^n_mesh (2J+1)^n_shaft points before pruning.

    keep : optional boolean mask over the box points (same order) of the points kept; it is
        made symmetric (k kept ⇔ −k kept) and always keeps the origin.
    """
    if harmonics < 0 or n_mesh < 1 or shaft_harmonics < 0 or n_shaft < 0:
        raise ValueError(f"need harmonics ≥ 0, shaft_harmonics ≥ 0 and at least one mesh, got "
                         f"{harmonics}, {shaft_harmonics}, {n_mesh}")
    if n_shaft and shaft_harmonics == 0:
        n_shaft = 0
    pts = _box(n_mesh, harmonics, n_shaft, shaft_harmonics)
    if keep is not None:
        keep = np.asarray(keep, bool)
        keep = keep | keep[::-1]
        keep[pts.shape[0] // 2] = True
        pts = pts[keep]
    w = None if weights is None else np.asarray(weights, np.int64)[:n_mesh + n_shaft]
    return Lattice(pts, np.arange(pts.shape[0])[::-1].copy(), harmonics,
                   shaft_harmonics if n_shaft else 0, n_mesh, w,
                   tuple(shafts)[:n_shaft])


def reachable(n_mesh: int, harmonics: int, n_shaft: int, shaft_harmonics: int,
              sources: np.ndarray, steps: Sequence[np.ndarray]) -> np.ndarray:
    """Mask of the box points (order of :func:`build_lattice`) reachable from the points
    ``sources`` (S, D) by repeated steps of the offsets ``steps[m]`` (O_m, D) of the meshes
    (the δk lines: T couples y_m(k) to y_m(k − o)), every mesh being reached at a point once
    one is (the receptances couple the meshes at one point), staying inside the box."""
    full = build_lattice(n_mesh, harmonics, n_shaft, shaft_harmonics)
    mask = np.zeros(full.size, bool)
    idx = full.lookup(np.asarray(sources, np.int64).reshape(-1, full.n_dim))
    mask[idx[idx >= 0]] = True
    moves = np.unique(np.concatenate([np.asarray(s, np.int64).reshape(-1, full.n_dim)
                                      for s in steps] or [np.zeros((0, full.n_dim), int)]),
                      axis=0)
    maps = [full.shift_by(-o) for o in moves]          # index of k + o
    while True:
        new = mask.copy()
        for tgt in maps:
            ok = mask & (tgt >= 0)
            new[tgt[ok]] = True
        if np.array_equal(new, mask):
            return mask
        mask = new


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
    orders : representative orders of each line (smallest Σ|k_d| over all dimensions, then
        lexicographically largest) (n_line, D)
    relative_frequency : f_l / fe_0 (n_line,)
    point_line : line index of each lattice point with f_k ≥ 0, −1 for f_k < 0 (P,)
    multiple : f_l / f0, the integer frequency in units of the common fundamental (n_line,)
        (None when grouped by float tolerance)
    """

    members: tuple[np.ndarray, ...]
    orders: np.ndarray
    relative_frequency: np.ndarray
    point_line: np.ndarray
    multiple: np.ndarray | None = None

    @property
    def n_line(self) -> int:
        return len(self.members)

    def collisions(self) -> list[int]:
        """Lines that sum more than one lattice point (positive frequency) or, at 0 Hz, more
        than the origin."""
        return [i for i, mem in enumerate(self.members)
                if (mem.size > 1 and self.relative_frequency[i] > 0) or
                (self.relative_frequency[i] == 0 and mem.size > 1)]


def group_lines(lattice: Lattice, ratios: np.ndarray | None = None,
                tol: float = 1e-9) -> LineGroups:
    """Group lattice points by physical frequency, keeping f ≥ 0.

    With integer ``lattice.weights`` the frequency of a point is the integer k·w (units of
    f0) and the grouping is exact; ``relative_frequency`` = k·w / w_0. Without weights, by
    Σ k_m r_m (r_m = fe_m/fe_0 = ``ratios``) within ``tol`` relative to max r_m.
    """
    if lattice.weights is not None:
        key = lattice.points @ lattice.weights
        scale = 1.0 / float(lattice.weights[0])
    else:
        rel = lattice.points @ np.asarray(ratios, float)
        scale = tol * float(np.max(np.abs(ratios)))
        key = np.round(rel / scale).astype(np.int64)
    point_line = np.full(lattice.size, -1)
    pos = np.flatnonzero(key >= 0)
    uniq, inv = np.unique(key[pos], return_inverse=True)
    point_line[pos] = inv
    order = np.argsort(inv, kind="stable")
    bounds = np.searchsorted(inv[order], np.arange(uniq.size + 1))
    members, orders = [], []
    for i in range(uniq.size):
        mem = pos[order[bounds[i]:bounds[i + 1]]]
        members.append(mem)
        pts = lattice.points[mem]
        l1 = np.abs(pts).sum(axis=1)
        best = np.lexsort(tuple(-pts[:, c] for c in range(pts.shape[1] - 1, -1, -1)) + (l1,))
        orders.append(pts[best[0]])
    return LineGroups(tuple(members), np.array(orders, int).reshape(-1, lattice.n_dim),
                      uniq * scale, point_line,
                      uniq if lattice.weights is not None else None)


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
