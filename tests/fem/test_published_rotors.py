"""Rotors with disks and bearings against published (and independently computed) whirl data.

References used here (every number below was read in the place named, not recalled):

* NM76: H. D. Nelson and J. M. McVaugh, "The dynamics of rotor-bearing systems using finite
  elements", ASME Journal of Engineering for Industry 98(2), 593–600, May 1976. Its rotor
  (18 stepped Rayleigh-beam elements, one disk, two bearings) and its published critical and
  whirl speeds are the targets of the Ansys Mechanical APDL Verification Manual, VM247
  ("Campbell diagrams and critical speeds using symmetric bearings") and VM254 ("... using
  symmetric orthotropic bearings", reference pages 598–600). Geometry, data and target values
  were read in the VM input decks ``vm247.dat`` and ``vm254.dat`` (public repository
  ansys/pymapdl, ``src/ansys/mapdl/core/examples/verif/``), lines
  ``*VFILL,VALUE(i,1),DATA,<target>  ! ... OBTAINED FROM REFERENCE``.
* ROSS: the Friswell, Penny, Garvey & Lees, *Dynamics of Rotating Machines* (CUP 2010)
  Examples 5.9.1 and 5.9.2 as modelled by the open-source ROSS package (petrobras/ross,
  ``ross/tests/test_examples.py``, ``rotor_example1``/``rotor_example3``, and
  ``docs/examples/example_05_09_01.rst``). These are ROSS's computed values, an independent
  code, NOT the book's own tables, which could not be read and are not claimed here.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla

from pipeline.fem.assembly import assemble
from pipeline.fem.bearing import bearing_matrix
from pipeline.fem.builder import DriveTrainBuilder
from pipeline.fem.model import Material

RPM = np.pi / 30.0  # rad/s per rev/min

# ----------------------------------------------------------------------------- NM76 rotor
# vm247.dat / vm254.dat: node stations N,1..N,19 [m], section diameters DIAM(1..18) [m],
# hollow sections 7, 8, 18 with bores 3.04e-2, 3.56e-2, 3.04e-2 m; steel E = 2.078e11 Pa,
# rho = 7806 kg/m3, shear switched off (GXY = 1e12 / 1e14, "NO SHEAR"): NM76 is a
# Rayleigh beam (rotary inertia and gyroscopics, no shear). Disk (MASS21 at node 5):
# m = 1.401 kg, Ip = 0.002 kg m2, Id = 0.00136 kg m2. Bearings at nodes 11 and 15.
NM_STATIONS = 1e-2 * np.array([0.0, 1.27, 5.08, 7.62, 8.89, 10.16, 10.67, 11.43, 12.70, 13.46,
                               16.51, 19.05, 22.86, 26.67, 28.70, 30.48, 31.50, 34.54, 35.5])
NM_OUTER = 1e-2 * np.array([1.02, 2.04, 1.52, 4.06, 4.06, 6.6, 6.6, 5.08, 5.08, 2.54, 2.54,
                            3.04, 3.04, 2.54, 2.54, 7.62, 4.06, 4.06])
NM_INNER = np.zeros(18)
NM_INNER[[6, 7, 17]] = [3.04e-2, 3.56e-2, 3.04e-2]
NM_STEEL = Material(youngs_modulus=2.078e11, poisson_ratio=0.3, density=7806.0)

# VM247 (isotropic bearings k = 4.378e7 N/m, i.e. 250,000 lb/in): critical spin speeds [rpm]
# where a whirl branch crosses the line omega = Omega (slope 1) and omega = 4 Omega (slope 4,
# "REFERENCE/4": spin speed at the crossing).
NM_CRITICAL_SLOPE_1 = [15470.0, 17159.0, 46612.0, 49983.0, 64752.0, 96457.0]
NM_CRITICAL_SLOPE_4 = [4015.0, 4120.25, 11989.25, 12200.0, 18184.25, 20162.25]
# VM254 (bearings K_yy = K_zz = 3.503e7 N/m, K_yz = K_zy = -8.756e6 N/m): the four lowest whirl
# frequencies [rpm] at a spin speed of 100,000 rpm, labelled BW, FW, BW, FW.
NM_WHIRL_100K = [10747.0, 19665.0, 39077.0, 47549.0]
NM_WHIRL_100K_DIRECTION = [-1, 1, -1, 1]  # -1 backward, +1 forward


def lateral(model, sysm, shaft):
    """Dense M, K, G on the lateral DoFs (v, w, θy, θz) of a shaft along the housing X axis.

    Axial and torsional DoFs of a straight shaft are uncoupled from bending and unrestrained
    here (the references suppress them: VM ``D,ALL,UX`` and ``D,ALL,ROTX``).
    """
    keep = np.array([i for i in range(model.n_dof) if i % 6 not in (0, 3)])

    def pick(a):
        return a.toarray()[np.ix_(keep, keep)]

    return pick(sysm.mass), pick(sysm.stiffness), pick(sysm.gyroscopic[shaft])


def whirl_direction(vectors):
    """+1 forward / −1 backward (about +X, the spin direction) per complex mode (columns of
    lateral vectors ordered v, w, θy, θz per node), from Σ Im(v w̄) over the nodes."""
    v, w = vectors[0::4], vectors[1::4]
    return np.sign(np.sum(np.imag(v * np.conj(w)), axis=0)).astype(int)


def state_space_whirl(m, k, g, spin):
    """Damped-free whirl of M q̈ + Ω G q̇ + K q = 0 in state-space form: positive whirl
    frequencies [rad/s] ascending, the displacement parts of their eigenvectors, and the
    largest |Re λ| (zero for an undamped conservative rotor)."""
    n = m.shape[0]
    a = np.block([[np.zeros((n, n)), np.eye(n)],
                  [-np.linalg.solve(m, k), -np.linalg.solve(m, spin * g)]])
    lam, vec = np.linalg.eig(a)
    sel = lam.imag > 1e-6 * np.abs(lam).max()
    lam, vec = lam[sel], vec[:n, sel]
    order = np.argsort(lam.imag)
    return lam.imag[order], vec[:, order], np.abs(lam.real).max()


def critical_speeds(m, k, g, slope):
    """Spin speeds Ω [rad/s] at which a whirl frequency equals slope × Ω, ascending, with
    their mode vectors: q = x e^{i s Ω t} gives (s² M − i s G) x = Ω⁻² K x, a Hermitian
    problem with K positive definite (gyroscopic rotor, no damping)."""
    mu, vec = sla.eigh(slope**2 * m - 1j * slope * g, k)
    sel = mu > 0
    speed = 1.0 / np.sqrt(mu[sel])
    order = np.argsort(speed)
    return speed[order], vec[:, sel][:, order]


def nelson_mcvaugh(bearing, elements_per_section=2):
    """NM76 rotor on two identical bearings (6×6 local matrix); returns lateral M, K, G.

    Mesh: each of the 18 reference elements split in ``elements_per_section`` (1 → 8 changes
    the critical speeds below by < 0.02 %).
    """
    b = DriveTrainBuilder()
    sections = [(NM_STATIONS[i + 1] - NM_STATIONS[i], NM_OUTER[i], NM_INNER[i])
                for i in range(18)]
    b.add_shaft("rotor", NM_STEEL, (1, 0, 0), (0, 0, 0), sections,
                elements_per_section=elements_per_section, shear=False, rotary_inertia=True)
    b.add_disk("rotor", NM_STATIONS[4], 1.401, 0.002, 0.00136, name="disk")
    b.add_bearing("rotor", NM_STATIONS[10], bearing, name="bearing 1")
    b.add_bearing("rotor", NM_STATIONS[14], bearing, name="bearing 2")
    model = b.build()
    return lateral(model, assemble(model), "rotor")


@pytest.mark.parametrize(("slope", "target"), [(1, NM_CRITICAL_SLOPE_1),
                                               (4, NM_CRITICAL_SLOPE_4)])
def test_nelson_mcvaugh_critical_speeds_isotropic_bearings(slope, target):
    """Kind: published values. Nelson & McVaugh (1976), rotor of their Table 1 on isotropic
    bearings 4.378e7 N/m, critical speeds as reproduced by the Ansys Verification Manual VM247
    targets (vm247.dat): crossings of the whirl branches with ω = Ω (15470, 17159, 46612,
    49983, 64752, 96457 rev/min) and with ω = 4Ω (spin 4015 … 20162.25 rev/min). Model as in
    the reference: Rayleigh beam (rotary inertia + gyroscopics, no shear), rigid disk, 36
    elements. Tolerance 1 % (reproduced to ≤ 0.61 %, the largest at the 6th slope-1 speed;
    the rest is the reference's own discretisation and rounding of the data). The branches
    alternate backward/forward, each pair backward first, and at every slope-1 critical speed
    the state-space eigenvalues of the spinning rotor contain iΩ (1e-6)."""
    m, k, g = nelson_mcvaugh(bearing_matrix(radial=4.378e7))
    speed, vec = critical_speeds(m, k, g, slope)
    np.testing.assert_allclose(speed[:6] / RPM, target, rtol=0.01)
    assert whirl_direction(vec[:, :6]).tolist() == [-1, 1, -1, 1, -1, 1]
    if slope == 1:
        for spin in speed[:6]:
            freq, _, _ = state_space_whirl(m, k, g, spin)
            assert np.min(np.abs(freq / spin - 1.0)) < 1e-6


def test_nelson_mcvaugh_whirl_with_cross_coupled_bearings():
    """Kind: published values (Campbell diagram point, whirl direction). Nelson & McVaugh
    (1976) pp. 598–600, the same rotor on bearings K_yy = K_zz = 3.503e7 N/m,
    K_yz = K_zy = −8.756e6 N/m (principal stiffnesses 4.378e7 and 2.627e7 N/m at 45°), as
    reproduced by the Ansys Verification Manual VM254 targets (vm254.dat): at 100,000 rev/min
    the four lowest whirl speeds are 10747 (BW), 19665 (FW), 39077 (BW), 47549 (FW) rev/min.
    State-space eigenvalues of M q̈ + Ω G q̇ + K q = 0; whirl direction from the complex
    eigenvectors (sense of v → w rotation against the spin). Tolerance 1 % (reproduced to
    ≤ 0.58 %). Campbell consistency over VM254's spin speeds 1,000 … 100,000 rev/min: the four
    lowest branches keep the order BW, FW, BW, FW, the first backward branch falls and the
    first forward one rises (the second pair both fall slightly: not asserted); the rotor is
    undamped, so Re λ = 0 (1e-6 relative)."""
    kb = np.zeros((6, 6))
    kb[1:3, 1:3] = [[3.503e7, -8.756e6], [-8.756e6, 3.503e7]]
    m, k, g = nelson_mcvaugh(bearing_matrix(matrix=kb))
    freq, vec, re_max = state_space_whirl(m, k, g, 100000.0 * RPM)
    np.testing.assert_allclose(freq[:4] / RPM, NM_WHIRL_100K, rtol=0.01)
    assert whirl_direction(vec[:, :4]).tolist() == NM_WHIRL_100K_DIRECTION
    assert re_max < 1e-6 * freq[3]
    first_pair = []
    for rpm in (1000.0, 20000.0, 40000.0, 60000.0, 80000.0):  # VM254's other spin speeds
        f, v, _ = state_space_whirl(m, k, g, rpm * RPM)
        assert whirl_direction(v[:, :4]).tolist() == NM_WHIRL_100K_DIRECTION
        first_pair.append(f[:2])
    first_pair = np.array([*first_pair, freq[:2]])
    assert np.all(np.diff(first_pair[:, 0]) < 0) and np.all(np.diff(first_pair[:, 1]) > 0)


# ----------------------------------------------------------------------------- ROSS cross-check
# Friswell et al. (2010) Examples 5.9.1/5.9.2 data as given in ROSS docs/examples
# example_05_09_01.rst and example_05_09_02.rst: shaft 1.5 m, d = 0.05 m; disks 0.07 m thick,
# outer diameters 0.28 m (at 0.5 m) and 0.35 m (at 1.0 m), bore 0.05 m; E = 211 GPa,
# G = 81.2 GPa, rho = 7810 kg/m3; bearings at both ends, 1 MN/m (5.9.1) or
# k_x = 1 MN/m, k_y = 0.8 MN/m (5.9.2), no rotational stiffness, no damping.
FR_E, FR_G, FR_RHO = 211e9, 81.2e9, 7810.0
# ROSS ross/tests/test_examples.py [rad/s]: rotor_example1 with 6 elements, rotor_example3
# with 48 elements, six lowest natural frequencies at 0 and 4000 rev/min.
ROSS_591 = {0.0: [86.66, 86.66, 274.31, 274.31, 716.78, 716.78],
            4000.0: [85.39, 87.80, 251.78, 294.71, 600.18, 827.08]}
ROSS_592 = {0.0: [82.65, 86.66, 254.52, 274.31, 679.49, 716.79],
            4000.0: [82.33, 86.86, 239.64, 287.25, 583.49, 806.89]}


def solid_disk(outer, bore, width):
    """Rigid disk from geometry (ROSS DiskElement.from_geometry): m, Ip, Id [kg, kg m2]."""
    mass = FR_RHO * np.pi / 4.0 * (outer**2 - bore**2) * width
    polar = mass / 8.0 * (outer**2 + bore**2)
    return mass, polar, polar / 2.0 + mass * width**2 / 12.0


def friswell_two_disk_rotor(elements, radial):
    """Timoshenko shaft (Cowper κ with ν = E/2G − 1), two rigid disks, end bearings."""
    material = Material(youngs_modulus=FR_E, poisson_ratio=FR_E / (2.0 * FR_G) - 1.0,
                        density=FR_RHO, shear_modulus=FR_G)
    b = DriveTrainBuilder()
    b.add_shaft("s", material, (1, 0, 0), (0, 0, 0), [(1.5, 0.05, 0.0)], stations=[0.5, 1.0],
                max_element_length=1.5 / elements)
    b.add_disk("s", 0.5, *solid_disk(0.28, 0.05, 0.07))
    b.add_disk("s", 1.0, *solid_disk(0.35, 0.05, 0.07))
    for station in (0.0, 1.5):
        b.add_bearing("s", station, bearing_matrix(radial=radial))
    model = b.build()
    return lateral(model, assemble(model), "s")


@pytest.mark.parametrize(("elements", "radial", "reference"),
                         [(6, 1e6, ROSS_591), (48, (1e6, 0.8e6), ROSS_592)],
                         ids=["5.9.1-isotropic", "5.9.2-anisotropic"])
def test_friswell_two_disk_rotor_against_ross(elements, radial, reference):
    """Kind: independent code (ROSS, petrobras/ross ross/tests/test_examples.py
    test_example1_w_equals_0rpm/_4000rpm and test_example3_*), NOT a published table: the
    rotor of Friswell et al. (2010) Examples 5.9.1 (isotropic bearings, 6 Timoshenko
    elements) and 5.9.2 (anisotropic bearings, 48 elements), six lowest whirl frequencies at
    0 and 4000 rev/min from the state-space form. Same element type and mesh as ROSS, so the
    tolerance is 5e-4 (ROSS values are given to 0.01 rad/s); with isotropic bearings the
    0 rev/min pairs split at 4000 rev/min into a lower backward and a higher forward whirl."""
    m, k, g = friswell_two_disk_rotor(elements, radial)
    for rpm, expected in reference.items():
        freq, vec, _ = state_space_whirl(m, k, g, rpm * RPM)
        np.testing.assert_allclose(freq[:6], expected, rtol=5e-4)
        if rpm > 0 and np.ndim(radial) == 0:
            assert whirl_direction(vec[:, :6]).tolist() == [-1, 1, -1, 1, -1, 1]
