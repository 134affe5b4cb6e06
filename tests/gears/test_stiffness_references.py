"""Single-pair stiffness of the analytic model against potential-energy results.

Reference values: docs/validation.md §5, two independent potential-energy (PE)
implementations run on the spur pairs B–E — a throwaway PE script (Yang–Lin beam, plane stress,
Sainsot foundation, k_h = πEb/(4(1 − ν²))) and ROSS 2.3.0 (GearElementTVMS, Ma et al. 2014
trochoidal fillet + Sainsot 2004). These are code-to-code values [C] on pairs taken from Luo et al.
2019 (case B), Chaari et al. 2012 (C), Tian 2004 / Wu et al. 2008 (D) and the NASA Glenn test gear
(E); the published curves themselves could not be consulted. The band is the spread of the two
implementations widened by ±15 % (the modelling choices listed there — plane stress/strain,
fillet shape, foundation — move results by 5–20 %).
"""

import numpy as np
import pytest

from pipeline.gears.analytic import default_angles, loaded_ste
from pipeline.gears.iso6336 import single_stiffness
from pipeline.gears.mesh_geometry import cylindrical_pair_geometry
from pipeline.gears.spec import GearPairSpec, Material, STEOptions

# case: z1, z2, m [m], b [m], nu, bore radius [m] (None: r_f/2), PE single-pair [N/m] refs
CASES = {
    "B": (16, 48, 3.175e-3, 16e-3, 0.30, 9.76e-3, (1.16e8, 1.18e8, 1.24e8)),
    "C": (20, 40, 3.0e-3, 23e-3, 0.33, None, (2.74e8, 2.81e8, 3.23e8)),
    "D": (19, 48, 3.2e-3, 16e-3, 0.30, None, (1.91e8, 1.96e8, 2.23e8)),
    "E": (28, 28, 3.175e-3, 6.35e-3, 0.30, None, (0.77e8, 0.78e8, 0.92e8)),
}


def _spec(case):
    z1, z2, m, b, nu, r_int, _ = CASES[case]
    mat = Material(youngs_modulus=206.8e9, poisson_ratio=nu)
    spec = GearPairSpec(teeth=(z1, z2), normal_module=m, face_width=b, materials=(mat, mat))
    if r_int is None:
        g = cylindrical_pair_geometry(spec)
        bores = (g.pinion.root_radius, g.wheel.root_radius)
    else:
        bores = (2 * r_int, 2 * r_int)
    return GearPairSpec(teeth=(z1, z2), normal_module=m, face_width=b, materials=(mat, mat),
                        bore_diameter=bores)


@pytest.mark.parametrize("case", sorted(CASES))
@pytest.mark.parametrize("model", ["linear", "weber"])
def test_single_pair_stiffness_within_pe_spread(case, model):
    """Code-to-code [C] (docs/validation.md §5, see module docstring): the single-contact mesh
    stiffness F/STE of an unmodified pair lies in [0.85 min, 1.15 max] of the PE references,
    with the references' contact law (linear) and with the default Weber law. Also the
    order-of-magnitude check against ISO c′·b (within a factor 0.5–1.3)."""
    spec = _spec(case)
    refs = CASES[case][-1]
    res = loaded_ste(spec, [10.0], default_angles(spec, 256), STEOptions(contact_model=model))
    k = (10.0 / res.reference_radius) / res.ste[0]
    single = res.in_contact[0].sum(axis=1) == 1
    k_single = k[single]
    assert 0.85 * min(refs) <= k_single.min() <= k_single.max() <= 1.15 * max(refs)
    iso = single_stiffness(*spec.teeth, youngs_moduli=(206.8e9, 206.8e9)) * spec.face_width
    assert 0.5 * iso < np.median(k_single) < 1.3 * iso
