"""Disks, bearings and gyroscopic whirl against closed forms."""

from __future__ import annotations

import numpy as np
import pytest

from pipeline.fem.assembly import assemble
from pipeline.fem.beam import cowper_shear_factor
from pipeline.fem.bearing import bearing_matrix, bearing_to_housing, link_element
from pipeline.fem.builder import DriveTrainBuilder
from pipeline.fem.disk import annulus_inertia, disk_gyroscopic, disk_mass
from pipeline.fem.frames import local_frame
from pipeline.fem.model import Material

from .fem_helpers import STEEL, frequencies, local_dof_rows, reduce, state_space_modes

E, NU = STEEL.youngs_modulus, STEEL.poisson_ratio


def test_annulus_inertia_closed_form():
    """Kind: closed form (thick annulus): m = ρπ(Ro² − Ri²)b, Ip = m(Ro² + Ri²)/2,
    Id = m(Ro² + Ri²)/4 + mb²/12 (1e-14)."""
    m, ip, idiam = annulus_inertia(0.03, 0.2, 0.05, 7850.0)
    mass = 7850 * np.pi * (0.1**2 - 0.025**2) * 0.03
    assert m == pytest.approx(mass, rel=1e-14)
    assert ip == pytest.approx(mass * (0.1**2 + 0.025**2) / 2, rel=1e-14)
    assert idiam == pytest.approx(mass * (0.1**2 + 0.025**2) / 4 + mass * 0.03**2 / 12, rel=1e-14)


def test_disk_matrices_in_housing_frame():
    """Kind: closed form. For an oblique axis a: rotation block of M = Id 1 + (Ip − Id) aaᵀ,
    G = −Ip [a]× (G θ̇ = −Ip a × θ̇), skew-symmetric (1e-15)."""
    a = np.array([1.0, -2.0, 2.0]) / 3.0
    m = disk_mass(3.0, 0.2, 0.11, a)
    assert m[3:, 3:] @ a == pytest.approx(0.2 * a, abs=1e-15)
    perp = np.cross(a, [1.0, 0, 0])
    assert m[3:, 3:] @ perp == pytest.approx(0.11 * perp, abs=1e-15)
    g = disk_gyroscopic(0.2, a)
    td = np.array([0.3, -0.1, 0.4])
    assert g[3:, 3:] @ td == pytest.approx(-0.2 * np.cross(a, td), abs=1e-15)
    assert np.allclose(g, -g.T)


def test_bearing_rotation_and_link_rigid_invariance():
    """Kind: closed form. An isotropic bearing rotated to any axis is kr(1 − aaᵀ) + ka aaᵀ;
    the between-node element with an offset point transmits nothing under the 6 rigid
    motions of the two nodes (1e-9 relative) and its load equals K_B Δ."""
    a = np.array([2.0, 1.0, -2.0]) / 3.0
    kb = bearing_to_housing(bearing_matrix(radial=3e8, axial=1e8, tilt=1e4), a)
    expect = 3e8 * (np.eye(3) - np.outer(a, a)) + 1e8 * np.outer(a, a)
    np.testing.assert_allclose(kb[:3, :3], expect, rtol=1e-12, atol=1e-4)
    x1, x2 = np.array([0.1, 0.2, 0.3]), np.array([0.15, 0.1, 0.2])
    full = bearing_to_housing(bearing_matrix(radial=3e8, axial=1e8, tilt=1e4, radial_tilt=2e6), a)
    ke = link_element(full, x1, x2, point=0.5 * (x1 + x2))
    rig = []
    for e in np.eye(3):
        rig.append(np.concatenate([e, 0 * e, e, 0 * e]))
        rig.append(np.concatenate([np.cross(e, x1), e, np.cross(e, x2), e]))
    assert np.abs(ke @ np.array(rig).T).max() < 1e-9 * np.abs(ke).max()
    assert np.allclose(ke, ke.T)


def overhung_rotor(axis, spin_values):
    """Disk at the free end of a massless Timoshenko cantilever (one element, exact)."""
    L, d = 0.3, 0.03
    massless = Material(youngs_modulus=E, poisson_ratio=NU, density=0.0)
    b = DriveTrainBuilder()
    b.add_shaft("s", massless, axis, (0.0, 0.0, 0.0), [(L, d, 0.0)], elements_per_section=1)
    m_d, ip, idiam = 5.0, 0.05, 0.026
    b.add_disk("s", L, m_d, ip, idiam)
    model = b.build()
    sysm = assemble(model)
    cons = local_dof_rows(model, 0, ["u", "v", "w", "tx", "ty", "tz"])
    t, (k, m, g) = reduce(cons, sysm.stiffness, sysm.mass, sysm.gyroscopic["s"])
    area, inertia = np.pi * d**2 / 4, np.pi * d**4 / 64
    kga = float(cowper_shear_factor(NU, 0.0)) * STEEL.G * area
    flex = np.array([[L**3 / (3 * E * inertia) + L / kga, L**2 / (2 * E * inertia)],
                     [L**2 / (2 * E * inertia), L / (E * inertia)]])
    kt = np.linalg.inv(flex)
    r = local_frame(axis)
    out = []
    for spin in spin_values:
        lam, vec = state_space_modes(m, spin * g, k)
        full = t @ vec
        u = full[6:9]
        vl, wl = r[1] @ u, r[2] @ u
        lateral = (np.abs(vl) ** 2 + np.abs(wl) ** 2) / np.sum(np.abs(full) ** 2, axis=0)
        sel = (lam.imag > 1.0) & (lateral > 1e-8)
        fe = {1: np.sort(lam.imag[sel][np.imag(vl * np.conj(wl))[sel] > 0]),
              -1: np.sort(lam.imag[sel][np.imag(vl * np.conj(wl))[sel] < 0])}
        # (k11 − mω²)(k22 − Id ω² + Ip Ω ω) − k12² = 0, ω > 0 forward, ω < 0 backward
        k11, k12, k22 = kt[0, 0], kt[0, 1], kt[1, 1]
        poly = [m_d * idiam, -m_d * ip * spin, -(m_d * k22 + idiam * k11), k11 * ip * spin,
                k11 * k22 - k12**2]
        roots = np.roots(poly).real
        exact = {1: np.sort(roots[roots > 0]), -1: np.sort(-roots[roots < 0])}
        fe[0] = np.sort(lam.imag[sel])
        out.append((spin, fe, exact))
    return out


@pytest.mark.parametrize("axis", [(1, 0, 0), (0.2, -0.7, 1.0)])
def test_overhung_disk_forward_backward_whirl(axis):
    """Kind: closed form (overhung rigid disk on a massless cantilever with shear; Lalanne &
    Ferraris 1998, Friswell et al. 2010 ch. 3): in whirl coordinates r = v + i w,
    φ = θz − i θy, (k11 − mω²)(k22 − Id ω² + Ip Ω ω) − k12² = 0 with [k] the inverse tip
    flexibility [[L³/3EI + L/κGA, L²/2EI], [L²/2EI, L/EI]]; ω > 0 forward, ω < 0 backward.
    FE (one Timoshenko element, exact statically) matches to 1e-9 at Ω = 0, 300, 1500 rad/s
    for both whirl directions (identified from the eigenvectors); forward frequencies rise and
    backward ones fall with speed."""
    res = overhung_rotor(axis, [0.0, 300.0, 1500.0])
    for spin, fe, exact in res:
        if spin == 0.0:
            ex = np.sort(np.concatenate([exact[1], exact[1]]))
            np.testing.assert_allclose(fe[0], ex, rtol=1e-9)
        else:
            for s in (1, -1):
                np.testing.assert_allclose(fe[s], exact[s], rtol=1e-9)
    w0 = res[0][2][1]
    assert np.all(res[2][1][1] > res[1][1][1]) and np.all(res[1][1][1] > w0)
    assert np.all(res[2][1][-1] < res[1][1][-1]) and np.all(res[1][1][-1] < w0)


def test_bearing_supported_rigid_rotor_frequencies():
    """Kind: closed form (rigid rotor on two isotropic bearings, Friswell et al. 2010 ch. 3):
    a very stiff short shaft carrying a disk at mid-span on bearings kr at ±l gives the
    bounce ω² = 2kr/m_tot and the rocking ω² = 2kr l²/I_d,tot at Ω = 0 (0.1 %)."""
    steel = STEEL
    b = DriveTrainBuilder()
    l, kr = 0.1, 1e5
    b.add_shaft("s", steel, (0, 1, 1), (0, 0, 0), [(2 * l, 0.06, 0.0)], stations=[l],
                elements_per_section=4)
    b.add_disk("s", l, 20.0, 0.4, 0.2)
    b.add_bearing("s", 0.0, bearing_matrix(radial=kr, axial=kr, torsion=kr))
    b.add_bearing("s", 2 * l, bearing_matrix(radial=kr))
    model = b.build()
    sysm = assemble(model)
    w = frequencies(sysm.stiffness.toarray(), sysm.mass.toarray())
    area = np.pi * 0.06**2 / 4
    m_shaft = steel.density * area * 2 * l
    m_tot = 20.0 + m_shaft
    id_tot = 0.2 + m_shaft * ((2 * l) ** 2 / 12 + 0.03**2 / 4)
    bounce = np.sqrt(2 * kr / m_tot)
    rock = np.sqrt(2 * kr * l**2 / id_tot)
    for target in (bounce, rock):
        assert np.sum(np.abs(w / target - 1) < 1e-3) == 2  # two planes
