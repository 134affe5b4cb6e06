"""Placement of the mesh excitation lines on the frequency lattice (mesh and shaft orders).

A mesh excitation whose lines span P mesh periods (``MeshExcitation.mesh_periods``; P = z₁
when the stiffness stage covered one pinion revolution: pitch errors, runout, tables with
``angle_span: revolution``) carries lines at the shaft orders i = 0, 1, 2, … of its shaft,
i.e. at the mesh orders i/P and the frequencies i·f_s = (i/P)·fe_m (fe_m = P f_s). Line i
sits on the lattice at the mesh order n and shaft order j of

    i = n P + j,   j = ((i + ⌊P/2⌋) mod P) − ⌊P/2⌋   (the nearest mesh harmonic, |j| ≤ P/2),

i.e. at the lattice offset n e_m + j e_s(m) (for i < 0 the mirror −n, −j, so that the
two-sided coefficients keep c_{−i} = conj c_i). Lines with |n| or |j| beyond the lattice
bounds are truncated, the 0 Hz line stays at the origin. Mesh m's stiffness line at (n, j)
shifts y_m along (k_m, j_s) jointly: T couples y_m(k) to y_m(k − n e_m − j e_s). With P = 1
(or no shaft dimension: J = 0) only the whole mesh orders i = nP remain and the placement is
the mesh lattice of the plain harmonic balance.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from .lattice import frequency_weights
from .model import MeshExcitation

__all__ = ["ShaftLayout", "place_lines", "shaft_layout", "split_order", "two_sided_shaft"]


def split_order(i, periods: int) -> tuple[np.ndarray, np.ndarray]:
    """(n, j) with i = n·P + j, |j| ≤ P/2 (nearest mesh harmonic), mirrored for i < 0."""
    i = np.asarray(i, np.int64)
    a = np.abs(i)
    h = periods // 2
    j = np.mod(a + h, periods) - h
    n = (a - j) // periods
    s = np.sign(i)
    s = np.where(s == 0, 1, s)
    return s * n, s * j


def two_sided_shaft(lines: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Shaft orders i = −I…I and two-sided coefficients c_i of x = Re Σ_{i≥0} X_i e^{i i φ}
    (c_0 = Re X_0, c_i = X_i/2, c_−i = conj X_i/2)."""
    x = np.asarray(lines, complex)
    size = x.size - 1
    c = np.zeros(2 * size + 1, complex)
    c[size] = x[0].real
    c[size + 1:] = 0.5 * x[1:]
    c[:size] = 0.5 * np.conj(x[1:])[::-1]
    return np.arange(-size, size + 1), c


@dataclass(frozen=True)
class ShaftLayout:
    """Lattice dimensions of a set of meshes.

    shafts : names of the shaft dimensions (in order of first appearance)
    mesh_shaft : per mesh dimension, the index of its shaft dimension, −1 when it has none
    shaft_harmonics : J, the bound |j_s| ≤ J of the shaft dimensions
    weights : integer frequency of every dimension (meshes, then shafts) in units of the
        common fundamental f0, or None when the frequencies are not rational
    """

    shafts: tuple[str, ...]
    mesh_shaft: tuple[int, ...]
    shaft_harmonics: int
    weights: np.ndarray | None
    mesh_periods: tuple[int, ...] = ()

    @property
    def n_shaft(self) -> int:
        return len(self.shafts)

    def base_frequencies(self, fe: np.ndarray) -> np.ndarray:
        """Frequencies of every dimension (n_s, D) [Hz]: fe_m (n_s, n_mesh), then
        f_s = fe_m / P_m of the first mesh on shaft s."""
        fe = np.atleast_2d(np.asarray(fe, float))
        if not self.n_shaft:
            return fe
        cols = [fe[:, m] / self.mesh_periods[m] for m in
                (self.mesh_shaft.index(s) for s in range(self.n_shaft))]
        return np.concatenate([fe, np.stack(cols, axis=1)], axis=1)


def _fractional(me: MeshExcitation, harmonics: int, bound: int | None) -> int:
    """Largest |j| ≠ 0 of a nonzero line of ``me`` that the lattice can hold: stiffness lines
    with |n| ≤ 2N, |j| ≤ 2J (T offsets), STE lines with |n| ≤ N, |j| ≤ J (J = ``bound``; None:
    no bound and both within |n| ≤ N); 0 when none."""
    p = me.mesh_periods
    if p == 1:
        return 0
    top = 0
    nk = 2 * harmonics if bound is not None else harmonics
    for lines, nmax in ((me.stiffness_lines, nk), (me.ste_lines, harmonics)):
        i = np.flatnonzero(np.asarray(lines) != 0)
        n, j = split_order(i, p)
        j = np.abs(j[(np.abs(n) <= nmax) & (j != 0)])
        if bound is not None:
            j = j[j <= (2 * bound if nmax == 2 * harmonics else bound)]
        if j.size:
            top = max(top, int(j.max()))
    return top


def _dimension_meshes(meshes: Sequence[MeshExcitation], dimensions: Sequence[int] | None,
                      harmonics: int, bound: int | None):
    """Per mesh dimension d: its first row (name, shaft, mesh_periods) and the largest
    :func:`_fractional` |j| over its rows. ValueError when the rows of one dimension (the
    slices of a distributed mesh) disagree on ``mesh_periods`` or ``shaft``."""
    dims = np.arange(len(meshes)) if dimensions is None else np.asarray(dimensions, int)
    reps: list[MeshExcitation] = []
    need: list[int] = []
    for d in range(int(dims.max()) + 1 if dims.size else 0):
        rows = [meshes[r] for r in np.flatnonzero(dims == d)]
        first = rows[0]
        for me in rows[1:]:
            if me.mesh_periods != first.mesh_periods or me.shaft != first.shaft:
                raise ValueError(f"rows of lattice dimension {d} ({first.name!r}, "
                                 f"{me.name!r}) differ in mesh_periods or shaft")
        reps.append(first)
        need.append(max(_fractional(me, harmonics, bound) for me in rows))
    return reps, need


def shaft_layout(meshes: Sequence[MeshExcitation], ratios: np.ndarray, harmonics: int,
                 shaft_harmonics: int | None,
                 dimensions: Sequence[int] | None = None) -> ShaftLayout:
    """Shaft dimensions of the lattice: one per shaft whose rotation orders appear (nonzero
    lines at j ≠ 0) in some excitation, none when ``shaft_harmonics`` J = 0; J = None takes
    the largest |j| the STE lines carry within |n| ≤ N. Meshes naming the same ``shaft``
    share its dimension (their f_s = fe_m/P_m must agree). Integer weights in units of the
    common fundamental f0 when the frequency ratios are rational.

    ``dimensions`` : mesh dimension d(r) of every row of ``meshes`` (the slices of a
    distributed mesh share theirs); None: one dimension per row. ``ratios`` and the returned
    ``mesh_shaft`` / ``mesh_periods`` are per mesh dimension."""
    if shaft_harmonics is not None and shaft_harmonics < 0:
        raise ValueError(f"shaft_harmonics must be ≥ 0, got {shaft_harmonics}")
    meshes, need = _dimension_meshes(meshes, dimensions, harmonics, shaft_harmonics)
    if shaft_harmonics is None:
        shaft_harmonics = max(need + [0])
    shafts: list[str] = []
    mesh_shaft = []
    fr = []
    try:
        fr = [Fraction(float(r)).limit_denominator(10**6) for r in ratios]
        if any(abs(float(f) - r) > 1e-9 * r for f, r in zip(fr, ratios, strict=True)):
            fr = []
    except (ValueError, OverflowError):
        fr = []
    shaft_ratio: dict[str, Fraction | float] = {}
    for m, me in enumerate(meshes):
        if need[m] == 0 or shaft_harmonics == 0:
            mesh_shaft.append(-1)
            continue
        name = me.shaft if me.shaft is not None else f"mesh {me.name or m}"
        r = fr[m] / me.mesh_periods if fr else float(ratios[m]) / me.mesh_periods
        if name in shaft_ratio:
            if abs(float(shaft_ratio[name]) - float(r)) > 1e-9 * float(r):
                raise ValueError(f"meshes on shaft {name!r} give different shaft speeds "
                                 f"(fe_m/mesh_periods): check mesh_periods and shaft")
        else:
            shaft_ratio[name] = r
            shafts.append(name)
        mesh_shaft.append(shafts.index(name))
    weights = None
    if fr:
        weights = frequency_weights(fr + [shaft_ratio[s] for s in shafts])
    return ShaftLayout(tuple(shafts), tuple(mesh_shaft), int(shaft_harmonics) if shafts else 0,
                       weights, tuple(me.mesh_periods for me in meshes))


def place_lines(lines_i: np.ndarray, coeff: np.ndarray, periods: int, n_max: int,
                j_max: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(n, j, c) of the two-sided coefficients ``coeff`` at shaft orders ``lines_i`` that fall
    inside |n| ≤ n_max, |j| ≤ j_max (j = 0 only when the mesh has no shaft dimension)."""
    n, j = split_order(lines_i, periods)
    ok = (np.abs(n) <= n_max) & (np.abs(j) <= j_max) & (coeff != 0)
    ok |= (lines_i == 0)
    return n[ok], j[ok], coeff[ok]
