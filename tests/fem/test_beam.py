"""Timoshenko shaft element against closed forms (docs/validation.md §8)."""

from __future__ import annotations

import numpy as np
import pytest

from pipeline.fem.beam import HollowSection, beam_matrices, cowper_shear_factor, mesh_shaft

from .fem_helpers import STEEL, frequencies, local_dof_rows, one_shaft, reduce

E, NU, RHO = STEEL.youngs_modulus, STEEL.poisson_ratio, STEEL.density
G = STEEL.G


def planar(model, sysm, names):
    """Dense submatrices (K, M) of one DoF family for a shaft along X ('v','theta_z' …)."""
    idx = np.flatnonzero(np.isin(sysm.dofs.dof, names))
    k = sysm.stiffness.toarray()[np.ix_(idx, idx)]
    m = sysm.mass.toarray()[np.ix_(idx, idx)]
    return idx, k, m


def test_cowper_published_values():
    """Kind: published value (Cowper 1966, J. Appl. Mech. 33, 335). Solid circle
    κ = 6(1+ν)/(7+6ν) = 0.88636 at ν = 0.3; thin-walled tube limit m → 1:
    κ = 2(1+ν)/(4+3ν) = 0.53061 (1e-12)."""
    assert cowper_shear_factor(0.3, 0.0) == pytest.approx(6 * 1.3 / 8.8, rel=1e-12)
    assert cowper_shear_factor(0.3, 1.0) == pytest.approx(2 * 1.3 / 4.9, rel=1e-12)
    assert HollowSection(0.05, 0.03).shear_factor(0.3) == pytest.approx(
        float(cowper_shear_factor(0.3, 0.6)), rel=1e-15)


def test_element_properties():
    """Kind: closed form. K, M symmetric, G skew; K has exactly the 6 rigid motions in its
    kernel; M's total translational mass ρAL and polar inertia ρJL (1e-12)."""
    L, do, di = 0.13, 0.06, 0.035
    k, m, g = beam_matrices(L, do, di, E, NU, RHO)
    assert np.allclose(k, k.T, atol=1e-6 * abs(k).max())
    assert np.allclose(m, m.T, atol=1e-15)
    assert np.allclose(g, -g.T, atol=1e-15)
    area = np.pi * (do**2 - di**2) / 4
    ones = np.zeros(12)
    ones[[0, 6]] = 1.0
    assert ones @ m @ ones == pytest.approx(RHO * area * L, rel=1e-12)
    tw = np.zeros(12)
    tw[[3, 9]] = 1.0
    assert tw @ m @ tw == pytest.approx(RHO * 2 * np.pi * (do**4 - di**4) / 64 * L, rel=1e-12)
    # rigid motions: translations and rotations about the node-1 point
    rig = []
    for e in np.eye(3):
        rig.append(np.concatenate([e, 0 * e, e, 0 * e]))
        x2 = np.array([L, 0, 0])
        rig.append(np.concatenate([0 * e, e, np.cross(e, x2), e]))
    rig = np.array(rig)
    assert np.abs(rig @ k).max() < 1e-6 * np.abs(k).max() * 1e-3
    assert np.sum(np.linalg.eigvalsh(k) < 1e-9 * np.abs(k).max()) == 6


@pytest.mark.parametrize("n_el", [10, 40])
def test_pinned_pinned_euler_bernoulli(n_el):
    """Kind: closed form (Euler–Bernoulli, pinned–pinned): ω_n = (nπ/L)² √(EI/ρA), n = 1…4.
    Slender solid shaft L = 1 m, d = 20 mm, shear and rotary inertia off. Tolerance 0.5 %
    at 10 elements and 1e-5 at 40 (mesh convergence)."""
    L, d = 1.0, 0.02
    model, sysm = one_shaft(sections=((L, d, 0.0),), elements=n_el, shear=False,
                            rotary_inertia=False)
    idx, k, m = planar(model, sysm, ["v", "theta_z"])
    keep = np.ones(idx.size, bool)
    keep[[0, idx.size - 2]] = False  # v at both ends
    w = frequencies(k[np.ix_(keep, keep)], m[np.ix_(keep, keep)])[:4]
    area, inertia = np.pi * d**2 / 4, np.pi * d**4 / 64
    exact = (np.arange(1, 5) * np.pi / L) ** 2 * np.sqrt(E * inertia / (RHO * area))
    tol = 5e-3 if n_el == 10 else 1e-5
    np.testing.assert_allclose(w, exact, rtol=tol)


def test_free_free_euler_bernoulli():
    """Kind: closed form (free–free beam, cosh βL cos βL = 1): βL = 4.730041, 7.853205,
    10.995608, 14.137165; ω = (βL/L)² √(EI/ρA). Hollow slender shaft, 40 elements, 5e-5."""
    L, do, di = 1.2, 0.03, 0.02
    model, sysm = one_shaft(sections=((L, do, di),), elements=40, shear=False,
                            rotary_inertia=False)
    _, k, m = planar(model, sysm, ["v", "theta_z"])
    w = frequencies(k, m)
    assert np.all(w[:2] < 1e-3 * w[2])  # two rigid modes
    beta_l = np.array([4.730040745, 7.853204624, 10.995607838, 14.137165491])
    area, inertia = np.pi * (do**2 - di**2) / 4, np.pi * (do**4 - di**4) / 64
    exact = (beta_l / L) ** 2 * np.sqrt(E * inertia / (RHO * area))
    np.testing.assert_allclose(w[2:6], exact, rtol=5e-5)


def timoshenko_ss(n, L, area, inertia, kappa):
    """Lower root of Timoshenko's simply supported frequency equation (mode n) [rad/s]:
    det [[κGA k² − ρAω², −κGA k], [−κGA k, EI k² + κGA − ρIω²]] = 0, k = nπ/L
    (Timoshenko 1921, Phil. Mag. 41, 744; Han, Benaroya & Wei 1999, JSV 225(5), 935)."""
    kk = n * np.pi / L
    kga = kappa * G * area
    a = RHO * area * RHO * inertia
    b = -(RHO * area * (E * inertia * kk**2 + kga) + RHO * inertia * kga * kk**2)
    c = kga * kk**2 * (E * inertia * kk**2 + kga) - (kga * kk) ** 2
    lam = (-b - np.sqrt(b * b - 4 * a * c)) / (2 * a)
    return np.sqrt(lam)


@pytest.mark.parametrize("di", [0.0, 0.03])
def test_timoshenko_short_thick_simply_supported(di):
    """Kind: closed form (Timoshenko frequency equation, simply supported; shear + rotary
    inertia). L = 0.2 m, d_o = 50 mm (L/d = 4), solid and hollow (d_i = 30 mm, Cowper κ).
    Modes 1–3 within 0.05 % at 80 elements. The element represents a constant shear strain,
    so the error falls as h² (ratio > 3.5 from 40 to 80 elements). The Euler–Bernoulli value
    is ≥ 5 % off for mode 1, so the test sees the correction."""
    L, do = 0.2, 0.05
    area, inertia = np.pi * (do**2 - di**2) / 4, np.pi * (do**4 - di**4) / 64
    kappa = float(cowper_shear_factor(NU, di / do))
    exact = np.array([timoshenko_ss(n, L, area, inertia, kappa) for n in (1, 2, 3)])
    err = []
    for n_el in (40, 80):
        model, sysm = one_shaft(sections=((L, do, di),), elements=n_el)
        idx, k, m = planar(model, sysm, ["v", "theta_z"])
        keep = np.ones(idx.size, bool)
        keep[[0, idx.size - 2]] = False
        w = frequencies(k[np.ix_(keep, keep)], m[np.ix_(keep, keep)])[:3]
        err.append(np.abs(w / exact - 1))
    assert np.all(err[1] < 5e-4)
    assert np.all(err[0] / err[1] > 3.5)
    eb = (np.pi / L) ** 2 * np.sqrt(E * inertia / (RHO * area))
    assert eb / exact[0] - 1 > 0.05


def test_axial_and_torsional_rod_fixed_free():
    """Kind: closed form (fixed–free rod): axial ω_n = (2n−1)π/(2L) √(E/ρ), torsional
    ω_n = (2n−1)π/(2L) √(G/ρ) (circular tube, J = 2I), n = 1…3; 60 elements, 0.1 %."""
    L = 0.8
    model, sysm = one_shaft(sections=((L, 0.04, 0.025),), elements=60)
    for names, c in ((["u"], np.sqrt(E / RHO)), (["theta_x"], np.sqrt(G / RHO))):
        _, k, m = planar(model, sysm, names)
        w = frequencies(k[1:, 1:], m[1:, 1:])[:3]
        exact = (2 * np.arange(1, 4) - 1) * np.pi / (2 * L) * c
        np.testing.assert_allclose(w, exact, rtol=1e-3)


@pytest.mark.parametrize("axis", [(1, 0, 0), (0, 0, 1), (1, -2, 0.5)])
def test_cantilever_tip_deflection_with_shear(axis):
    """Kind: closed form (Timoshenko cantilever): δ = PL³/(3EI) + PL/(κGA), tip rotation
    PL²/(2EI); under a tip moment M: δ = ML²/(2EI), θ = ML/(EI). Thick hollow shaft
    (L/d = 3), any axis direction; 4 elements, 1e-9 (the element is exact for end loads)."""
    L, do, di = 0.15, 0.05, 0.02
    model, sysm = one_shaft(axis=axis, sections=((L, do, di),), elements=4)
    n_last = len(model.nodes) - 1
    free = np.arange(6, model.n_dof)
    k = sysm.stiffness.toarray()[np.ix_(free, free)]
    from pipeline.fem.frames import local_frame

    r = local_frame(axis)
    y_dir, z_dir = r[1], r[2]
    area, inertia = np.pi * (do**2 - di**2) / 4, np.pi * (do**4 - di**4) / 64
    kappa = float(cowper_shear_factor(NU, di / do))
    p = 1000.0
    f = np.zeros(model.n_dof)
    f[6 * n_last: 6 * n_last + 3] = p * y_dir
    q = np.zeros(model.n_dof)
    q[free] = np.linalg.solve(k, f[free])
    tip_u, tip_t = q[6 * n_last: 6 * n_last + 3], q[6 * n_last + 3: 6 * n_last + 6]
    exact = p * L**3 / (3 * E * inertia) + p * L / (kappa * G * area)
    assert tip_u @ y_dir == pytest.approx(exact, rel=1e-9)
    assert tip_t @ z_dir == pytest.approx(p * L**2 / (2 * E * inertia), rel=1e-9)
    assert (p * L / (kappa * G * area)) / exact > 0.05  # shear part is not negligible
    mom = 50.0
    f = np.zeros(model.n_dof)
    f[6 * n_last + 3: 6 * n_last + 6] = mom * z_dir
    q[free] = np.linalg.solve(k, f[free])
    assert q[6 * n_last: 6 * n_last + 3] @ y_dir == pytest.approx(
        mom * L**2 / (2 * E * inertia), rel=1e-9)
    assert q[6 * n_last + 3: 6 * n_last + 6] @ z_dir == pytest.approx(
        mom * L / (E * inertia), rel=1e-9)


def test_frame_invariance_free_free():
    """Kind: second solver (same model in four orientations). A stepped hollow free–free shaft
    along X, Y, Z and an oblique axis gives the same 30 elastic frequencies to 1e-9, and the
    same 6 rigid modes (ω ≈ 0)."""
    secs = ((0.3, 0.05, 0.0), (0.4, 0.04, 0.02), (0.2, 0.06, 0.03))
    ref = None
    for axis in [(1, 0, 0), (0, 1, 0), (0, 0, 1), (0.3, -1.2, 0.7)]:
        _, sysm = one_shaft(axis=axis, sections=secs, elements=4,
                            origin=(0.1, 0.2, -0.3))
        w = frequencies(sysm.stiffness.toarray(), sysm.mass.toarray())
        assert np.all(w[:6] < 1e-4 * w[6])
        if ref is None:
            ref = w[6:36]
        else:
            np.testing.assert_allclose(w[6:36], ref, rtol=1e-9)


def test_gyroscopic_spinning_rayleigh_shaft_pinned():
    """Kind: closed form (spinning Rayleigh shaft, pinned–pinned; Friswell et al. 2010 ch. 5;
    Lee 1993 'Vibration analysis of rotors'): EI k⁴ − (ρA + ρI k²) ω² ± 2ρI k² Ω ω = 0,
    k = nπ/L; + for forward whirl. Oblique axis, rotary inertia on, shear off, Ω = 0, 3000 and
    20000 rad/s, modes 1–2 forward and backward within 1e-4 at 40 elements; whirl sense from
    the eigenvectors (forward = orbit turning with the spin)."""
    from pipeline.fem.frames import local_frame

    from .fem_helpers import state_space_modes

    L, d = 0.6, 0.08
    axis = (1.0, 1.0, -0.5)
    model, sysm = one_shaft(axis=axis, sections=((L, d, 0.0),), elements=40, shear=False)
    n_last = len(model.nodes) - 1
    # pinned ends; axial and torsional DoFs (uncoupled from bending) removed to keep it small
    ends = [local_dof_rows(model, 0, ["v", "w"]), local_dof_rows(model, n_last, ["v", "w"])]
    cons = np.vstack(ends
                     + [local_dof_rows(model, i, ["u", "tx"]) for i in range(n_last + 1)])
    t, (k, m, g) = reduce(cons, sysm.stiffness, sysm.mass, sysm.gyroscopic["s"])
    area, inertia = np.pi * d**2 / 4, np.pi * d**4 / 64
    r = local_frame(axis)
    mid = len(model.nodes) // 3  # a node where modes 1 and 2 both move
    for spin in (0.0, 3000.0, 20000.0):
        lam, vec = state_space_modes(m, spin * g, k)
        full = t @ vec
        u = full[6 * mid: 6 * mid + 3]
        vl, wl = r[1] @ u, r[2] @ u
        lateral = np.abs(vl) ** 2 + np.abs(wl) ** 2
        sel = (lam.imag > 0) & (lateral > 1e-6 * lateral.max())
        sense = np.sign(np.imag(vl * np.conj(wl)))[sel]
        om = lam.imag[sel]
        for n in (1, 2):
            kk = n * np.pi / L
            a2 = RHO * area + RHO * inertia * kk**2
            for s_whirl in (1, -1):
                # a2 ω² − s 2ρIk²Ω ω − EI k⁴ = 0, ω > 0
                b = -s_whirl * 2 * RHO * inertia * kk**2 * spin
                exact = (-b + np.sqrt(b * b + 4 * a2 * E * inertia * kk**4)) / (2 * a2)
                cand = om[sense == s_whirl] if spin > 0 else om
                assert np.min(np.abs(cand - exact)) / exact < 1e-4
        if spin > 0:
            assert np.any(sense > 0) and np.any(sense < 0)


def test_mesh_shaft_stations_and_refinement():
    """Kind: closed form (node placement). Nodes at every section end and station; intervals
    split evenly under max_element_length; a station off the shaft is rejected."""
    mesh = mesh_shaft([0.1, 0.25], stations=[0.05, 0.3, 0.1 + 1e-13], max_element_length=0.04)
    for s in (0.0, 0.05, 0.1, 0.3, 0.35):
        mesh.node_at(s)
    assert np.all(mesh.lengths <= 0.04 + 1e-12)
    assert mesh.section.tolist().count(0) == 4  # 0.05/0.04 → 2 elements, twice
    assert np.isclose(mesh.stations[-1], 0.35)
    m2 = mesh_shaft([0.1, 0.2], elements_per_section=4)
    assert m2.lengths.size == 8
    with pytest.raises(ValueError, match="off the shaft"):
        mesh_shaft([0.1], stations=[0.2])


def test_gyroscopic_spinning_timoshenko_shaft_pinned():
    """Kind: closed form (spinning Timoshenko shaft, simply supported; Zu & Han 1992, J. Appl.
    Mech. 59, S197; Friswell et al. 2010 ch. 5): in whirl coordinates, mode sin(kx) e^{iωt},
    det [[κGAk² − ρAω², −κGAk], [−κGAk, EIk² + κGA − ρIω² + 2ρIΩω]] = 0, ω > 0 forward and
    ω < 0 backward. Short thick hollow shaft (L/d = 5), shear and rotary inertia on, Ω = 2e4
    rad/s: modes 1–2 forward and backward within 5e-4 at 60 elements (this checks the
    shear-dependent gyroscopic matrix)."""
    from pipeline.fem.frames import local_frame

    from .fem_helpers import state_space_modes

    L, do, di = 0.25, 0.05, 0.02
    axis = (0.0, -1.0, 1.0)
    model, sysm = one_shaft(axis=axis, sections=((L, do, di),), elements=60)
    n_last = len(model.nodes) - 1
    # pinned ends; axial and torsional DoFs (uncoupled from bending) removed to keep it small
    ends = [local_dof_rows(model, 0, ["v", "w"]), local_dof_rows(model, n_last, ["v", "w"])]
    cons = np.vstack(ends
                     + [local_dof_rows(model, i, ["u", "tx"]) for i in range(n_last + 1)])
    t, (k, m, g) = reduce(cons, sysm.stiffness, sysm.mass, sysm.gyroscopic["s"])
    area, inertia = np.pi * (do**2 - di**2) / 4, np.pi * (do**4 - di**4) / 64
    kga = float(cowper_shear_factor(NU, di / do)) * G * area
    spin = 2e4
    lam, vec = state_space_modes(m, spin * g, k)
    r = local_frame(axis)
    full = t @ vec
    node = len(model.nodes) // 3
    u = full[6 * node: 6 * node + 3]
    vl, wl = r[1] @ u, r[2] @ u
    lateral = np.abs(vl) ** 2 + np.abs(wl) ** 2
    sel = (lam.imag > 0) & (lateral > 1e-6 * lateral.max())
    sense = np.sign(np.imag(vl * np.conj(wl)))[sel]
    om = lam.imag[sel]
    for n in (1, 2):
        kk = n * np.pi / L
        a, b, c = kga * kk**2, E * inertia * kk**2 + kga, kga * kk
        ra, ri, gg = RHO * area, RHO * inertia, 2 * RHO * inertia * spin
        roots = np.roots([ra * ri, -ra * gg, -(a * ri + ra * b), a * gg, a * b - c * c]).real
        fwd, bwd = roots[roots > 0].min(), -roots[roots < 0].max()
        assert fwd > bwd
        for s_whirl, exact in ((1, fwd), (-1, bwd)):
            cand = om[sense == s_whirl]
            assert np.min(np.abs(cand - exact)) / exact < 5e-4


@pytest.mark.parametrize("phi", [0.0, 0.35, 2.0])
def test_mass_and_gyroscopic_equal_shape_function_integrals(phi):
    """Kind: second solver (Gauss quadrature). The closed-form consistent mass and gyroscopic
    blocks equal ρA∫NᵀN dx, ρI∫NθᵀNθ dx and 2ρI∫(Nθyᵀ Nθz − Nθzᵀ Nθy) dx of the shape
    functions of the shear-deformable element (Friswell et al. 2010 ch. 5; Nelson 1980),
    x–y plane N = [1 − 3ξ² + 2ξ³ + Φ(1 − ξ), L(ξ − 2ξ² + ξ³ + Φ(ξ − ξ²)/2), 3ξ² − 2ξ³ + Φξ,
    L(−ξ² + ξ³ − Φ(ξ − ξ²)/2)]/(1 + Φ), Nθ = [6(ξ² − ξ)/L, 1 − 4ξ + 3ξ² + Φ(1 − ξ),
    6(ξ − ξ²)/L, −2ξ + 3ξ² + Φξ]/(1 + Φ); 1e-14 relative."""
    from pipeline.fem.beam import PLANE_XY, PLANE_XZ, beam_gyroscopic, beam_mass

    L, rho, area, inertia = 0.17, 7800.0, 3e-3, 2e-6
    xi, wq = np.polynomial.legendre.leggauss(8)
    xi, wq = 0.5 * (xi + 1.0), 0.5 * wq

    def n_t(x):
        return np.array([1 - 3 * x**2 + 2 * x**3 + phi * (1 - x),
                         L * (x - 2 * x**2 + x**3 + phi * (x - x**2) / 2),
                         3 * x**2 - 2 * x**3 + phi * x,
                         L * (-(x**2) + x**3 - phi * (x - x**2) / 2)]) / (1 + phi)

    def n_r(x):
        return np.array([6 * (x**2 - x) / L, 1 - 4 * x + 3 * x**2 + phi * (1 - x),
                         6 * (x - x**2) / L, -2 * x + 3 * x**2 + phi * x]) / (1 + phi)

    mt = L * sum(w * np.outer(n_t(x), n_t(x)) for x, w in zip(xi, wq, strict=True))
    mr = L * sum(w * np.outer(n_r(x), n_r(x)) for x, w in zip(xi, wq, strict=True))
    m = beam_mass(L, rho, area, inertia, 2 * inertia, phi)
    expect = rho * area * mt + rho * inertia * mr
    np.testing.assert_allclose(m[np.ix_(PLANE_XY, PLANE_XY)], expect, rtol=1e-14, atol=1e-16)
    flip = np.diag([1.0, -1.0, 1.0, -1.0])
    np.testing.assert_allclose(m[np.ix_(PLANE_XZ, PLANE_XZ)], flip @ expect @ flip, rtol=1e-14,
                               atol=1e-16)
    # θz = Nθ·[v, θz]; θy = −Nθ·T·[w, θy]  (θy = −w')
    g = beam_gyroscopic(L, rho, inertia, phi)
    ref = np.zeros((12, 12))
    for x, w in zip(xi, wq, strict=True):
        a_y = np.zeros(12)
        a_z = np.zeros(12)
        a_z[PLANE_XY] = n_r(x)
        a_y[PLANE_XZ] = -(n_r(x) @ flip)
        ref += w * L * 2 * rho * inertia * (np.outer(a_y, a_z) - np.outer(a_z, a_y))
    np.testing.assert_allclose(g, ref, rtol=1e-13, atol=1e-16)
