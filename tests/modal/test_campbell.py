"""Campbell diagram: gyroscopic split, projected vs full state space, tracking, crossings."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from pipeline.fem.assembly import assemble
from pipeline.fem.beam import cowper_shear_factor
from pipeline.fem.bearing import bearing_matrix
from pipeline.fem.builder import DriveTrainBuilder
from pipeline.fem.examples import two_shaft_helical
from pipeline.fem.model import Bearing, Material
from pipeline.fem.static import mesh_frequency_per_rpm
from pipeline.modal.campbell import (
    RPM,
    campbell,
    critical_speeds,
    full_modes,
    project,
    projected_modes,
    shaft_speeds,
    speed_ratios,
)
from pipeline.modal.eigen import mean_modes
from pipeline.modal.indicators import mode_indicators

from .modal_helpers import STEEL, overhung_rotor, spur_pair_nodes


def _overhung_exact(spin, mass=5.0, ip=0.05, idiam=0.026, length=0.3, d=0.03):
    """Forward (ω > 0) and backward roots of (k11 − mω²)(k22 − Id ω² + Ip Ω ω) − k12² = 0
    (Lalanne & Ferraris 1998 ch. 2; Friswell et al. 2010 §3.5), [k] the inverse tip
    flexibility of a shear-deformable cantilever."""
    e, g = STEEL.youngs_modulus, STEEL.G
    area, inertia = np.pi * d**2 / 4, np.pi * d**4 / 64
    kga = float(cowper_shear_factor(STEEL.poisson_ratio, 0.0)) * g * area
    flex = np.array([[length**3 / (3 * e * inertia) + length / kga, length**2 / (2 * e * inertia)],
                     [length**2 / (2 * e * inertia), length / (e * inertia)]])
    k11, k12, k22 = np.linalg.inv(flex)[[0, 0, 1], [0, 1, 1]]
    poly = [mass * idiam, -mass * ip * spin, -(mass * k22 + idiam * k11), k11 * ip * spin,
            k11 * k22 - k12**2]
    roots = np.roots(poly).real
    return np.sort(roots[roots > 0]) / (2 * np.pi), np.sort(-roots[roots < 0]) / (2 * np.pi)


@pytest.mark.parametrize("method, ratio", [("projected", 1.0), ("full", 1.0),
                                           ("projected", -1.0)])
def test_gyroscopic_split_overhung_disk(method, ratio):
    """Kind: closed form (overhung disk on a cantilever, Lalanne & Ferraris 1998 ch. 2,
    Friswell et al. 2010 §3.5; the shaft is quasi-massless, ρ × 1e-4): the forward- and
    backward-whirl tracks of the Campbell diagram equal the closed-form roots at every speed
    (1e-4, stricter than the 1 % budget; observed 6e-6 from the residual shaft mass), and at
    Ω = 0 each lateral frequency appears twice (1e-4). A shaft turning against its axis
    vector (ratio −1) has the same forward/backward tracks (whirl relative to the spin)."""
    model, sysm = overhung_rotor()
    basis = mean_modes(sysm, model=model, frequency_limit=5000.0)
    speeds = np.linspace(0.0, 15000.0, 16)
    cp = campbell(sysm, model, basis, speeds, {"s": ratio}, method=method,
                  frequency_limit=400.0)
    whirl = cp.whirl
    for i, n in enumerate(speeds):
        fwd, bwd = _overhung_exact(n * RPM)
        lateral = cp.lateral_share[i] > 0.5
        got = np.sort(cp.frequencies[i, lateral])
        if n == 0.0:
            np.testing.assert_allclose(got, np.sort(np.r_[fwd, fwd])[: got.size], rtol=1e-4)
            continue
        f_got = np.sort(cp.frequencies[i, whirl[i] == "forward"])
        b_got = np.sort(cp.frequencies[i, whirl[i] == "backward"])
        np.testing.assert_allclose(f_got, fwd[fwd <= f_got.max() * 1.001], rtol=1e-4)
        np.testing.assert_allclose(b_got, bwd[: b_got.size], rtol=1e-4)
        assert f_got.size >= 1 and b_got.size >= 1
    assert np.max(np.abs(cp.damping_ratios)) < 1e-8  # undamped model


def test_projected_basis_matches_full_state_space():
    """Kind: second solver (full dense state space of the 108-DoF two-shaft model with
    Rayleigh, no mode truncation) against the projected mean-system basis (modes ≤ 20 kHz):
    at 0, 15,000 and 30,000 rpm the damped frequencies below 2 kHz agree to 1e-4 and the
    damping ratios to 1e-3 (relative); the tracked diagrams agree (frequencies 1e-4, complex
    ρ 1e-4, same whirl classes and mean-mode identities)."""
    model, info = two_shaft_helical(elements=8)
    sysm = assemble(model, rayleigh_mass=5.0, rayleigh_stiffness=2e-6)
    basis = mean_modes(sysm, model=model, frequency_limit=20e3)
    ratios = speed_ratios(model, basis, info["input"])
    assert ratios["wheel"] == pytest.approx(-45.0 / 120.0, rel=1e-9)
    reduced = project(basis, sysm)
    for rpm in (0.0, 15000.0, 30000.0):
        om = shaft_speeds(ratios, rpm)
        lp, _, _ = projected_modes(reduced, om)
        lf, _, _ = full_modes(sysm, om)
        fp, ff = lp.imag / (2 * np.pi), lf.imag / (2 * np.pi)
        n = int(np.sum(ff < 2000.0))
        assert n > 10
        np.testing.assert_allclose(fp[:n], ff[:n], rtol=1e-4)
        zp, zf = -lp.real / np.abs(lp), -lf.real / np.abs(lf)
        np.testing.assert_allclose(zp[:n], zf[:n], rtol=1e-3)
    # whole diagrams (tracking, whirl, ρ of the complex modes) over 4 speeds
    speeds = np.linspace(0.0, 30000.0, 4)
    cp = campbell(sysm, model, basis, speeds, ratios, frequency_limit=2000.0)
    cf = campbell(sysm, model, basis, speeds, ratios, method="full", frequency_limit=2000.0)
    np.testing.assert_allclose(cp.frequencies, cf.frequencies, rtol=1e-4)
    np.testing.assert_allclose(cp.mesh_ratio, cf.mesh_ratio, atol=1e-4)
    assert np.array_equal(cp.whirl, cf.whirl) and np.array_equal(cp.mean_mode, cf.mean_mode)
    assert np.all(cf.n_dropped == 2)  # the kinematic mode (λ = 0 and its Rayleigh decay)


def test_projected_basis_with_cross_coupled_bearing():
    """Kind: second solver (full state space with the non-symmetric K̄ of a cross-coupled
    bearing, k_xy = −k_yx = 3e7 N/m on one pinion bearing): the mean modes use the symmetric
    part (with a warning), the projected model adds ΦᵀK_skewΦ back; frequencies below 2 kHz
    agree to 1e-4 and ζ to 1e-5 absolute at 20,000 rpm; the skew part shifts ζ by > 1e-4."""
    model, info = two_shaft_helical(elements=8)
    node = model.bearings[0].node
    kc = np.zeros((6, 6))
    kc[0, 1], kc[1, 0] = 3e7, -3e7
    model = replace(model, bearings=model.bearings + (Bearing(node, kc, name="cross"),))
    sysm = assemble(model, rayleigh_mass=5.0, rayleigh_stiffness=2e-6)
    with pytest.warns(RuntimeWarning, match="not symmetric"):
        basis = mean_modes(sysm, model=model, frequency_limit=20e3)
    om = shaft_speeds(speed_ratios(model, basis, info["input"]), 20000.0)
    lp, _, _ = projected_modes(project(basis, sysm), om)
    lf, _, _ = full_modes(sysm, om)
    n = int(np.sum(lf.imag / (2 * np.pi) < 2000.0))
    np.testing.assert_allclose(lp[:n].imag, lf[:n].imag, rtol=1e-4)
    zp, zf = -lp.real / np.abs(lp), -lf.real / np.abs(lf)
    np.testing.assert_allclose(zp[:n], zf[:n], atol=1e-5)
    sym = replace(sysm, stiffness=0.5 * (sysm.stiffness + sysm.stiffness.T))
    ls, _, _ = full_modes(sym, om)
    assert np.max(np.abs(-ls[:n].real / np.abs(ls[:n]) - zf[:n])) > 1e-4


def test_mac_tracking_keeps_identity_through_crossing():
    """Kind: constructed crossing: an overhung rotor whose torsional mode (speed independent,
    placed at 1.3 × the first bending frequency) is crossed by the rising forward-whirl mode.
    Sorting by frequency would swap them; MAC tracking keeps the forward track lateral and
    forward at every speed > 0 and the torsional track at a constant frequency (1e-9)."""
    model, sysm = overhung_rotor()
    f_bend = _overhung_exact(0.0)[0][0]
    model, sysm = overhung_rotor(torsion_frequency=1.3 * f_bend)
    basis = mean_modes(sysm, model=model, frequency_limit=5000.0)
    speeds = np.linspace(0.0, 12000.0, 41)
    cp = campbell(sysm, model, basis, speeds, {"s": 1.0}, frequency_limit=2.0 * f_bend)
    tors = [j for j in range(cp.frequencies.shape[1]) if cp.lateral_share[0, j] < 0.01]
    assert len(tors) == 1
    t = tors[0]
    np.testing.assert_allclose(cp.frequencies[:, t], cp.frequencies[0, t], rtol=1e-9)
    fwd = [j for j in range(cp.frequencies.shape[1]) if cp.whirl[-1, j] == "forward"
           and cp.frequencies[0, j] < 1.1 * f_bend]
    assert len(fwd) == 1
    f = cp.frequencies[:, fwd[0]]
    assert f[0] < cp.frequencies[0, t] < f[-1]  # the tracks cross inside the range
    assert np.all(cp.whirl[1:, fwd[0]] == "forward")
    assert np.all(cp.lateral_share[:, fwd[0]] > 0.9)
    assert np.all(np.diff(f) > 0)
    # from Ω = 0 (degenerate planes, any real combination) to the first circular whirl the
    # MAC is 1/2 by construction; afterwards the tracks stay coherent
    assert cp.mac[1, fwd[0]] == pytest.approx(0.5, abs=0.01)
    assert np.nanmin(cp.mac[2:, [t, fwd[0]]]) > 0.99


def test_critical_speed_table_finds_constructed_crossing():
    """Kind: constructed crossing: a spur pair (stiff bearings) has a speed-independent
    torsional mode f_t with ρ ≈ 1; with z_driver = 25 the table holds h·fe = f_t at
    N_h = 60 f_t / (25 h) for h = 1, 2, 3 (1e-9 relative), ranked first by ρ; every row
    satisfies f_j(N) = h fe_m(N) (1e-9)."""
    kb = bearing_matrix(radial=1e12, axial=1e12, tilt=1e6)
    model, _, _ = spur_pair_nodes(bearing=kb)
    sysm = assemble(model)
    basis = mean_modes(sysm, model=model)
    ind = mode_indicators(basis, sysm, model)
    jt = int(np.argmax(ind.mesh_ratio[:, 0]))
    f_t = basis.frequencies[jt]
    assert ind.mesh_ratio[jt, 0] > 0.99 and ind.labels[jt].startswith("torsional")
    ratios = speed_ratios(model, basis, 0)
    speeds = np.linspace(0.0, 1.2 * 60 * f_t / 25, 25)
    cp = campbell(sysm, model, basis, speeds, ratios)
    table = critical_speeds(cp, model, {"mesh": 25}, harmonics=(1, 2, 3), indicators=ind)
    top = table[:3]
    assert sorted(c.harmonic for c in top) == [1, 2, 3]
    for c in top:
        assert c.input_speed_rpm == pytest.approx(60 * f_t / (25 * c.harmonic), rel=1e-9)
        assert c.rho > 0.99 and c.mean_mode == jt and c.label == ind.labels[jt]
        assert c.rho_mean == pytest.approx(ind.mesh_ratio[jt, 0], rel=1e-6)
        assert c.whirl == "none"
    assert all(c.rho < 1e-6 for c in table[3:])
    for c in table:
        fe = mesh_frequency_per_rpm(model, ratios, [25])[0] * c.input_speed_rpm
        assert c.frequency_hz == pytest.approx(c.harmonic * fe, rel=1e-9)


# Nelson & McVaugh (1976) rotor, data and targets as read in the Ansys Verification Manual
# input deck vm254.dat (public repository ansys/pymapdl, src/ansys/mapdl/core/examples/verif/):
# node stations [m], section diameters and bores [m], E = 2.078e11 Pa, ρ = 7806 kg/m³, no
# shear, disk (node 5) m = 1.401 kg, Ip = 0.002, Id = 0.00136 kg·m², bearings at nodes 11 and
# 15 with K_yy = K_zz = 3.503e7 N/m, K_yz = K_zy = −8.756e6 N/m, axial and torsion suppressed.
NM_STATIONS = 1e-2 * np.array([0.0, 1.27, 5.08, 7.62, 8.89, 10.16, 10.67, 11.43, 12.70, 13.46,
                               16.51, 19.05, 22.86, 26.67, 28.70, 30.48, 31.50, 34.54, 35.5])
NM_OUTER = 1e-2 * np.array([1.02, 2.04, 1.52, 4.06, 4.06, 6.6, 6.6, 5.08, 5.08, 2.54, 2.54,
                            3.04, 3.04, 2.54, 2.54, 7.62, 4.06, 4.06])
NM_BORE = {6: 3.04e-2, 7: 3.56e-2, 17: 3.04e-2}
NM_TARGET_100K = [10747.0, 19665.0, 39077.0, 47549.0]  # rev/min, BW, FW, BW, FW


def _nelson_mcvaugh():
    b = DriveTrainBuilder()
    mat = Material(youngs_modulus=2.078e11, poisson_ratio=0.3, density=7806.0)
    sections = [(NM_STATIONS[i + 1] - NM_STATIONS[i], NM_OUTER[i], NM_BORE.get(i, 0.0))
                for i in range(18)]
    b.add_shaft("rotor", mat, (1, 0, 0), (0, 0, 0), sections, elements_per_section=1,
                shear=False, rotary_inertia=True)
    b.add_disk("rotor", NM_STATIONS[4], 1.401, 0.002, 0.00136)
    kb = np.zeros((6, 6))
    kb[1:3, 1:3] = [[3.503e7, -8.756e6], [-8.756e6, 3.503e7]]
    locked = kb.copy()
    locked[0, 0] = locked[3, 3] = 1e12  # axial and torsion suppressed (uncoupled from bending)
    b.add_bearing("rotor", NM_STATIONS[10], bearing_matrix(matrix=locked), name="bearing 1")
    b.add_bearing("rotor", NM_STATIONS[14], bearing_matrix(matrix=kb), name="bearing 2")
    model = b.build()
    return model, assemble(model)


@pytest.mark.parametrize("method", ["projected", "full"])
def test_published_campbell_nelson_mcvaugh(method):
    """Kind: published values. Nelson & McVaugh (1976), J. Eng. Ind. 98(2), pp. 598–600, rotor
    on symmetric orthotropic bearings, targets of the Ansys Verification Manual VM254 (read in
    vm254.dat, ansys/pymapdl): at 100,000 rev/min the four lowest whirl speeds are 10747 (BW),
    19665 (FW), 39077 (BW), 47549 (FW) rev/min. Campbell over VM254's spin speeds (1,000 …
    100,000 rev/min): the lateral tracks at 100,000 rev/min match within 1 % (observed
    ≤ 0.58 %, the reference's own discretisation) with those whirl classes, which every track
    keeps at every spin speed (the orbits are elliptical: ellipticity index down to 0.04 at
    1,000 rev/min, yet of one sense along the rotor)."""
    model, sysm = _nelson_mcvaugh()
    basis = mean_modes(sysm, model=model, frequency_limit=20e3)
    speeds = [1000.0, 20000.0, 40000.0, 60000.0, 80000.0, 100000.0]
    cp = campbell(sysm, model, basis, speeds, {"rotor": 1.0}, method=method,
                  frequency_limit=1500.0)
    f = cp.frequencies[-1] * 60.0
    order = [j for j in np.argsort(f) if cp.lateral_share[-1, j] > 0.5][:4]
    np.testing.assert_allclose(f[order], NM_TARGET_100K, rtol=0.01)
    assert cp.whirl[-1, order].tolist() == ["backward", "forward", "backward", "forward"]
    for j, cls in zip(order, ["backward", "forward", "backward", "forward"], strict=True):
        assert np.all(cp.whirl[:, j] == cls)
