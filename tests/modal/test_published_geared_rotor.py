"""Geared trains of the literature: torsional natural frequencies of the FE core.

Kind: published values, **secondary transcription**. The examples are those of M. I.
Friswell, J. E. T. Penny, S. D. Garvey and A. W. Lees, *Dynamics of Rotating Machines*,
Cambridge University Press, 2010, chapter 9, as their data and frequencies are pinned in the
unit tests of the open-source package openTorsion (Aalto-Arotor/openTorsion,
``opentorsion/tests/tests.py``, ``test_friswell_pagex`` and the block ``friswell_9_6_3``; read
at commit 02b12b9020c2ad57336737428fff1445cb1d352b). The book itself could not be read with
the tools of this project: that these are its printed numbers is plausible (openTorsion pins
them as ``correct``, rounded as a book prints them) but unverified. For each example a
lumped-parameter reduction by hand reproduces the quoted values, which at least checks that
data and frequencies belong together.

No coupled lateral–torsional geared example (Lund 1978; Kahraman et al. 1992; Rao et al.
1998; Lee et al. 2003) with readable input data *and* frequency tables was found; these
examples are torsional (rigid teeth, rigid bearings).

1. Two shafts, one gear pair (``test_friswell_pagex``, page not given): motor
   I_m = 400e-6 kg·m² — shaft k_m = 10 kN·m/rad — gear 1, I_g = 25e-6 kg·m² — shaft
   k_R = 5 kN·m/rad — rotor I_R = 700e-6 kg·m²; gear 2, I_g = 25e-6 kg·m², meshing with gear 1
   at ratio 1 — shaft k_R = 5 kN·m/rad — rotor I_R = 700e-6 kg·m². Massless shafts, rigid
   teeth, free ends. Quoted: 0 (rigid), 425.4, 634.1, 3247.2 Hz.
2. Example 9.6.3: a branched train with an idler and ratio 1.6 (data below).
"""

from __future__ import annotations

import numpy as np
import pytest

from pipeline.fem.assembly import assemble
from pipeline.fem.bearing import bearing_matrix
from pipeline.fem.builder import DriveTrainBuilder
from pipeline.fem.model import Material
from pipeline.modal.eigen import mean_modes

from .modal_helpers import restrict

# Friswell et al. (2010) via openTorsion test_friswell_pagex [kg·m², N·m/rad, Hz]
I_MOTOR, I_ROTOR, I_GEAR = 400e-6, 700e-6, 25e-6
K_MOTOR, K_ROTOR = 10e3, 5e3
QUOTED_HZ = [425.4, 634.1, 3247.2]

G_SHAFT = 80e9  # [Pa] any value: each shaft's diameter is chosen to give the quoted k
LENGTH = 0.1  # [m] length of every shaft segment
RADIUS = 0.05  # [m] pitch radius of both gears (ratio 1)
ALPHA = np.radians(20.0)  # transverse pressure angle (irrelevant with rigid teeth)


def diameter(k_torsion: float) -> float:
    """Solid-shaft diameter [m] with G·(π d⁴/32)/L = k_torsion."""
    return (32.0 * k_torsion * LENGTH / (np.pi * G_SHAFT)) ** 0.25


def friswell_geared_pair(density_scale=1e-6, bearings=None, mesh_torsional=1e10):
    """FE DriveTrain of the example: shaft "A" (motor at 0, gear 1 at L, rotor at 2L) and
    shaft "B" (gear 2 at 0, rotor at L), parallel axes +Z, one spur mesh of ratio 1.

    Quasi-massless Timoshenko shafts (one element per segment, density × ``density_scale``),
    polar inertias as ``Inertia`` (spin only), mesh stiffness k̄ = ``mesh_torsional``/r_b² so
    that the teeth are rigid compared with the shafts; ``bearings``: optional 6×6 local
    stiffness of a ground bearing (torsion free) at every node.
    """
    mat = Material(youngs_modulus=2.6 * G_SHAFT, poisson_ratio=0.3,
                   density=7850.0 * density_scale, shear_modulus=G_SHAFT)
    axis = (0.0, 0.0, 1.0)
    b = DriveTrainBuilder()
    b.add_shaft("A", mat, axis, (0.0, 0.0, 0.0),
                [(LENGTH, diameter(K_MOTOR), 0.0), (LENGTH, diameter(K_ROTOR), 0.0)],
                stations=[0.0, LENGTH, 2 * LENGTH], elements_per_section=1)
    b.add_shaft("B", mat, axis, (2 * RADIUS, 0.0, 0.0), [(LENGTH, diameter(K_ROTOR), 0.0)],
                stations=[0.0, LENGTH], elements_per_section=1)
    b.add_inertia("A", 0.0, I_MOTOR, name="motor")
    b.add_inertia("A", LENGTH, I_GEAR, name="gear 1")
    b.add_inertia("A", 2 * LENGTH, I_ROTOR, name="rotor A")
    b.add_inertia("B", 0.0, I_GEAR, name="gear 2")
    b.add_inertia("B", LENGTH, I_ROTOR, name="rotor B")
    if bearings is not None:
        for shaft, station in (("A", 0.0), ("A", LENGTH), ("A", 2 * LENGTH), ("B", 0.0),
                               ("B", LENGTH)):
            b.add_bearing(shaft, station, bearings, name=f"{shaft}@{station}")
    rb = RADIUS * np.cos(ALPHA)
    b.add_cylindrical_mesh(("A", LENGTH), ("B", 0.0), mesh_torsional / rb**2, RADIUS, RADIUS,
                           ALPHA, name="mesh")
    model = b.build()
    return model, assemble(model)


def test_friswell_geared_pair_torsional_frequencies():
    """Kind: published values [published, secondary transcription — see module docstring]:
    Friswell et al. (2010) geared example as pinned by openTorsion (425.4, 634.1, 3247.2 Hz).
    Built with the FE core (shaft elements, polar inertias, spur mesh vector), lateral and
    axial DoFs locked (only the spin DoFs θZ kept: the reference is a torsional model with
    rigid bearings), solved by ``mean_modes``. Tolerance 2 % (reproduced to < 0.01 %; the
    residue is the rigid-teeth idealisation, k̄ r_b² = 1e10 N·m/rad, and the quasi-massless
    shafts). One kinematic (rigid) mode for the whole train; the first mode is the rotors
    swinging against each other about still gears, ω² = k_R/I_R exactly (ratio 1, identical
    branches), to 1e-5."""
    model, full = friswell_geared_pair()
    spin = [i for i in range(model.n_dof) if i % 6 == 5]
    basis = mean_modes(restrict(full, spin), expected_rigid=1)
    assert basis.rigid_shapes.shape[1] == 1
    np.testing.assert_allclose(basis.frequencies[:3], QUOTED_HZ, rtol=0.02)
    assert basis.frequencies[0] == pytest.approx(np.sqrt(K_ROTOR / I_ROTOR) / (2 * np.pi),
                                                 rel=1e-5)
    assert basis.frequencies[3] > 100 * QUOTED_HZ[-1]  # mesh (tooth) mode far above


def test_friswell_geared_pair_full_model_with_stiff_bearings():
    """Kind: published values [published, secondary transcription], full 6-DoF model: the
    same train with ground bearings 1e9 N/m radial and axial, 1e7 N·m/rad tilt at every node
    (torsion free), all DoFs kept, shaft density × 1e-3. The three lowest elastic modes stay
    within 2 % of the quoted values (bearing and shaft-bending compliance in the mesh line of
    action lower them by ≈ 0.1–0.2 %); the next mode lies above 10 kHz."""
    kb = bearing_matrix(radial=1e9, axial=1e9, tilt=1e7)
    model, full = friswell_geared_pair(density_scale=1e-3, bearings=kb, mesh_torsional=1e8)
    basis = mean_modes(full, model=model, count=6)
    np.testing.assert_allclose(basis.frequencies[:3], QUOTED_HZ, rtol=0.02)
    assert basis.frequencies[3] > 10e3


# Friswell et al. (2010) Example 9.6.3 via openTorsion (test_friswell_ex971, block
# "friswell_9_6_3"): a motor drives gear 1, which meshes gear 3 (load shaft 1) and an idler
# gear 2, which meshes gear 4 (load shaft 2). SI units (openTorsion gives lengths in mm).
EX963_MOTOR, EX963_PINION, EX963_WHEEL, EX963_LOAD = 3200.0, 200.0, 800.0, 450.0  # [kg·m²]
EX963_SHAFTS = {"motor": (2.5, 0.2), "load": (3.5, 0.25)}  # (length, diameter) [m]
EX963_RADII = (0.5, 0.8)  # pitch radii of gears 1 and 2 / gears 3 and 4 [m]
EX963_G = 68e9  # [Pa]
EX963_QUOTED_HZ = [10.304, 20.479, 24.423]


def friswell_branched_train():
    """FE DriveTrain of Example 9.6.3: four shaft lines on parallel axes +Z, three spur
    meshes of rigid teeth (k̄ r_b² = 1e11 N·m/rad), quasi-massless shafts (density × 1e-9) of
    the example's length and diameter, the idler a short stiff stub carrying its inertia
    (half on each of its two nodes)."""
    mat = Material(youngs_modulus=2.6 * EX963_G, poisson_ratio=0.3, density=7850.0 * 1e-9,
                   shear_modulus=EX963_G)
    axis = (0.0, 0.0, 1.0)
    r1, r2 = EX963_RADII
    b = DriveTrainBuilder()
    l_m, d_m = EX963_SHAFTS["motor"]
    l_l, d_l = EX963_SHAFTS["load"]
    b.add_shaft("motor", mat, axis, (0.0, 0.0, 0.0), [(l_m, d_m, 0.0)],
                stations=[0.0, l_m], elements_per_section=1)
    b.add_shaft("idler", mat, axis, (r1 + r1, 0.0, l_m), [(0.05, 0.5, 0.0)],
                stations=[0.0, 0.05], elements_per_section=1)
    b.add_shaft("load 1", mat, axis, (0.0, r1 + r2, l_m), [(l_l, d_l, 0.0)],
                stations=[0.0, l_l], elements_per_section=1)
    b.add_shaft("load 2", mat, axis, (r1 + r1, -(r1 + r2), l_m), [(l_l, d_l, 0.0)],
                stations=[0.0, l_l], elements_per_section=1)
    b.add_inertia("motor", 0.0, EX963_MOTOR, name="motor")
    b.add_inertia("motor", l_m, EX963_PINION, name="gear 1")
    for station in (0.0, 0.05):  # the stiff stub and its two nodes move as one body
        b.add_inertia("idler", station, EX963_PINION / 2, name=f"gear 2 (idler) @{station}")
    b.add_inertia("load 1", 0.0, EX963_WHEEL, name="gear 3")
    b.add_inertia("load 2", 0.0, EX963_WHEEL, name="gear 4")
    b.add_inertia("load 1", l_l, EX963_LOAD, name="load 1")
    b.add_inertia("load 2", l_l, EX963_LOAD, name="load 2")
    alpha = ALPHA
    for driver, driven, ra, rb_, name in ((("motor", l_m), ("load 1", 0.0), r1, r2, "1-3"),
                                          (("motor", l_m), ("idler", 0.0), r1, r1, "1-2"),
                                          (("idler", 0.0), ("load 2", 0.0), r1, r2, "2-4")):
        base = ra * np.cos(alpha)
        b.add_cylindrical_mesh(driver, driven, 1e11 / base**2, ra, rb_, alpha, name=name)
    model = b.build()
    return model, assemble(model)


def test_friswell_example_9_6_3_branched_geared_train():
    """Kind: published values [published, secondary transcription]: Friswell et al. (2010),
    Example 9.6.3 (a branched train with an idler, gear ratio 1.6 to both loads), as pinned by
    openTorsion (``opentorsion/tests/tests.py``, block ``friswell_9_6_3``, same commit as
    above): 10.304, 20.479 and 24.423 Hz. Only the spin DoFs θZ are kept (the example is
    torsional, rigid bearings), the FE model carries the ratios through three mesh vectors D.
    Tolerance 2 % (the issue's); reproduced to < 0.1 %. The 4-DoF reduction by hand (gears
    kinematically tied: I_eq = 200 + 200 + 2 · 800 · (0.5/0.8)², load shafts seen through the
    ratio) gives the same three values, which checks the transcription."""
    model, full = friswell_branched_train()
    spin = [i for i in range(model.n_dof) if i % 6 == 5]
    basis = mean_modes(restrict(full, spin), expected_rigid=1)
    assert basis.rigid_shapes.shape[1] == 1
    np.testing.assert_allclose(basis.frequencies[:3], EX963_QUOTED_HZ, rtol=0.02)
    np.testing.assert_allclose(basis.frequencies[:3], EX963_QUOTED_HZ, rtol=1e-3)
    assert basis.frequencies[3] > 50 * EX963_QUOTED_HZ[-1]  # tooth modes far above
