"""The speed-independent reduced balance of the lattice solvers (docs/solvers.md §2, §2.1, §2.2).

With the mesh receptances H the harmonic balance collapses onto the mesh-row deflections,
(I + H T) y = H f (docs/solvers.md §2). This module builds the parts that do not depend on the
speed, once per block: the lattice of mesh and shaft orders (:mod:`pipeline.dynamics.lattice`),
the Toeplitz coupling T [N/m] of the two-sided δk_r lines g_{r,o} at the lattice offsets
o = n e_{d(r)} + j e_{s(d(r))} of row r's mesh dimension d(r) and that mesh's shaft dimension,
the forcing f [N] (lines of k_r δ_s,r) and the STE s [m] (lines of δ_s,r), placed by
:mod:`pipeline.dynamics.placement` (docs/solvers.md §2.1). Row r's unknown at lattice point p
sits at index p·R + r (R rows: one per single-point mesh, one per slice of a distributed mesh,
docs/solvers.md §2.2). Two-sided coefficients follow docs/conventions.md §2:
c_0 = X_0, c_n = X_n/2, c_−n = conj(X_n)/2.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from .lattice import Lattice, LineGroups, build_lattice, group_lines, reachable
from .model import MeshExcitation, row_dimensions
from .placement import ShaftLayout, place_lines, shaft_layout, two_sided_shaft

__all__ = ["ReducedProblem", "apply_coupling", "lattice_omegas", "reduced_problem", "two_sided"]


def two_sided(lines: np.ndarray, n_max: int) -> np.ndarray:
    """Two-sided coefficients c_n, n = −n_max…n_max, of x(t) = Re Σ_n X_n e^{inωt}
    (c_0 = X_0, c_n = X_n/2, c_−n = conj(X_n)/2), truncated to n_max."""
    x = np.zeros(2 * n_max + 1, complex)
    lines = np.asarray(lines, complex)
    n = min(lines.size - 1, n_max)
    x[n_max] = lines[0].real
    x[n_max + 1:n_max + 1 + n] = 0.5 * lines[1:n + 1]
    x[n_max - n:n_max][::-1] = 0.5 * np.conj(lines[1:n + 1])
    return x


@dataclass(frozen=True, eq=False)
class ReducedProblem:
    """Speed-independent part of the reduced balance on a lattice.

    lattice, groups : the lattice and its physical lines
    coupling : T (P·R × P·R), sparse, unknown (p, r) of row r at index p·R + r [N/m]
    forcing : f (P·R,) lines of k_r δ_s,r placed on the lattice [N]
    ste : s (P·R,) lines of δ_s,r placed on the lattice [m]
    mean_stiffness : k̄_r (R,) [N/m]; loads : W_r (R,) [N]
    layout : the shaft dimensions (:class:`~pipeline.dynamics.placement.ShaftLayout`)
    dimensions : mesh dimension d(r) of every row (R,); None: the identity (R = n_mesh)
    """

    lattice: Lattice
    groups: LineGroups
    coupling: sp.csr_matrix
    forcing: np.ndarray
    ste: np.ndarray
    mean_stiffness: np.ndarray
    loads: np.ndarray
    layout: ShaftLayout | None = None
    dimensions: np.ndarray | None = None

    @property
    def n_row(self) -> int:
        """R, the number of mesh rows (unknowns per lattice point)."""
        return int(self.mean_stiffness.size)

    @property
    def row_dimensions(self) -> np.ndarray:
        """d(r) (R,) int."""
        if self.dimensions is None:
            return np.arange(self.n_row)
        return np.asarray(self.dimensions, int)

    def base_frequencies(self, mesh_frequencies: np.ndarray) -> np.ndarray:
        """Frequency of every lattice dimension (n_s, D) [Hz] (fe_m, then f_s)."""
        fe = np.atleast_2d(np.asarray(mesh_frequencies, float))
        return fe if self.layout is None else self.layout.base_frequencies(fe)


def _mesh_terms(me: MeshExcitation, n: int, jmax: int):
    """Placed two-sided δk offsets (n, j, g) within |n| ≤ 2N, |j| ≤ 2J (origin excluded) and
    the forcing and STE lines (n, j, e), (n, j, s) within |n| ≤ N, |j| ≤ J of one mesh row."""
    p = me.mesh_periods
    ig, g = two_sided_shaft(me.stiffness_lines)
    isd, sd = two_sided_shaft(me.ste_lines)
    ns, js, sv = place_lines(isd, sd, p, n, jmax)            # STE truncated to the lattice
    kept = np.zeros_like(sd)
    kept[np.isin(isd, ns * p + js)] = sd[np.isin(isd, ns * p + js)]
    e = np.convolve(g, kept)                                 # k δ_s, shaft orders
    ie = np.arange(-(ig.size // 2) - (isd.size // 2), ig.size // 2 + isd.size // 2 + 1)
    forcing = place_lines(ie, e, p, n, jmax)
    gn, gj, gv = place_lines(ig, g, p, 2 * n, 2 * jmax)
    ok = ~((gn == 0) & (gj == 0)) & (gv != 0)
    return (gn[ok], gj[ok], gv[ok]), forcing, (ns, js, sv)


def reduced_problem(meshes: Sequence[MeshExcitation], ratios: np.ndarray,
                    harmonics: int, shaft_harmonics: int | None = None,
                    prune: bool = True,
                    dimensions: Sequence[int] | None = None) -> ReducedProblem:
    """Build T, f and s of the reduced balance (docs/solvers.md §2) for mesh frequency ratios
    ``ratios`` = fe_m/fe_0 [1] (one per mesh dimension), N = ``harmonics`` and
    J = ``shaft_harmonics`` (shaft orders kept; None: all the excitation carries within
    |n| ≤ N, 0: none).

    One row per entry of ``meshes``, on the mesh dimensions ``dimensions`` (default
    :func:`pipeline.dynamics.model.row_dimensions`: the identity unless the rows name theirs;
    the slices of a distributed mesh share one). The lattice has one dimension per mesh and
    one per shaft whose orders appear in some excitation
    (:func:`~pipeline.dynamics.placement.shaft_layout`); lines are placed by
    :mod:`pipeline.dynamics.placement`. With shaft dimensions and ``prune``, the lattice keeps
    only the points reachable from the excitation (:func:`~.lattice.reachable`); without
    shaft dimensions it is the full box |k_m| ≤ N of the plain mesh lattice.
    """
    nm = len(meshes)
    n = harmonics
    dims = row_dimensions(meshes) if dimensions is None else np.asarray(dimensions, int)
    if dims.shape != (nm,):
        raise ValueError(f"{dims.size} lattice dimension(s) for {nm} mesh row(s)")
    nd = int(dims.max()) + 1
    layout = shaft_layout(meshes, ratios, harmonics, shaft_harmonics, dims)
    jmax = layout.shaft_harmonics
    ns = layout.n_shaft
    terms = []
    for r, me in enumerate(meshes):
        terms.append(_mesh_terms(me, n, jmax if layout.mesh_shaft[dims[r]] >= 0 else 0))
    dim = nd + ns

    def offsets(r, nn, jj):
        d = int(dims[r])
        o = np.zeros((nn.size, dim), np.int64)
        o[:, d] = nn
        if layout.mesh_shaft[d] >= 0:
            o[:, nd + layout.mesh_shaft[d]] = jj
        return o

    keep = None
    if ns and prune:
        src = [np.zeros((1, dim), np.int64)]
        for r, (_, fo, so) in enumerate(terms):
            src += [offsets(r, fo[0], fo[1]), offsets(r, so[0], so[1])]
        keep = reachable(nd, n, ns, jmax, np.concatenate(src),
                         [offsets(r, *t[0][:2]) for r, t in enumerate(terms)])
    lat = build_lattice(nd, n, ns, jmax, layout.weights, layout.shafts, keep)
    if layout.weights is not None:
        groups = group_lines(lat)
    else:
        ext = np.concatenate([np.asarray(ratios, float),
                              [ratios[layout.mesh_shaft.index(s)]
                               / layout.mesh_periods[layout.mesh_shaft.index(s)]
                               for s in range(ns)]])
        groups = group_lines(lat, ext)
    p = lat.size
    tr, tc, tv = [], [], []
    f = np.zeros(p * nm, complex)
    s = np.zeros(p * nm, complex)
    rows = np.arange(p)
    for r, ((gn, gj, gv), fo, so) in enumerate(terms):
        for o, val in zip(offsets(r, gn, gj), gv, strict=True):
            src = lat.shift_by(o)
            ok = src >= 0
            tr.append(rows[ok] * nm + r)
            tc.append(src[ok] * nm + r)
            tv.append(np.full(int(ok.sum()), val))
        for vec, (nn, jj, val) in ((f, fo), (s, so)):
            idx = lat.lookup(offsets(r, nn, jj))
            ok = idx >= 0
            np.add.at(vec, idx[ok] * nm + r, val[ok])
    kbar = np.array([me.mean_stiffness for me in meshes])
    loads = np.array([me.load() for me in meshes])
    if tr:
        t = sp.csr_matrix((np.concatenate(tv), (np.concatenate(tr), np.concatenate(tc))),
                          shape=(p * nm, p * nm))
    else:
        t = sp.csr_matrix((p * nm, p * nm), dtype=complex)
    return ReducedProblem(lat, groups, t, f, s, kbar, loads, layout,
                          None if dimensions is None and np.array_equal(dims, np.arange(nm))
                          else dims)


def apply_coupling(prob: ReducedProblem, y: np.ndarray) -> np.ndarray:
    """T y for lattice coefficients y (n_s, P·M) → (n_s, P·M) [N]."""
    return np.asarray((prob.coupling @ np.asarray(y).T).T)


def lattice_omegas(prob: ReducedProblem, mesh_frequencies: np.ndarray) -> np.ndarray:
    """Angular frequency of every lattice point at every speed (n_s, P) [rad/s]."""
    return 2.0 * np.pi * prob.lattice.frequencies(prob.base_frequencies(mesh_frequencies))
