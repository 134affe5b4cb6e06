"""ISO 6336-1 method B mesh stiffness c′ and c_γα."""

import numpy as np
import pytest

from pipeline.gears.iso6336 import (
    mesh_stiffness,
    single_stiffness,
    theoretical_single_stiffness,
    virtual_teeth,
)

E = 206.8e9


@pytest.mark.parametrize("z1, z2, eps, c_ref, cg_ref", [
    (16, 48, 1.6231, 12.56, 18.44),
    (20, 40, 1.6352, 12.74, 18.81),
    (19, 48, 1.6456, 12.88, 19.12),
    (28, 28, 1.6380, 12.63, 18.67),
])
def test_iso_values_of_reference_cases(z1, z2, eps, c_ref, cg_ref):
    """Code-to-code reference: docs/validation.md §5 table [C] (independent script, ISO 6336-1
    method B with C_M = 0.8, C_R = 1, C_B = 0.975, E ratio 206.8/206); values given to 4
    digits, tolerance 5e-4 relative (N/(mm·µm))."""
    c = single_stiffness(z1, z2, youngs_moduli=(E, E)) / 1e9
    assert c == pytest.approx(c_ref, rel=5e-4)
    assert mesh_stiffness(c, eps) == pytest.approx(cg_ref, rel=5e-4)


def test_iso_formula_terms():
    """Standard's formula (ISO 6336-1 §9), written out by hand for a shifted helical pair:
    q′ with C1…C9, z_n = z/(cos²β_b cos β), c′ = C_M C_R C_B cos β /q′, C_R for a rim,
    c_γα = c′(0.75ε_α + 0.25), −10 % below ε_α = 1.2; tolerance 1e-12 relative."""
    z1, z2, x1, x2, beta, an = 21, 67, 0.3, 0.1, np.radians(15), np.radians(20)
    bb = np.arcsin(np.sin(beta) * np.cos(an))
    zn1, zn2 = z1 / (np.cos(bb) ** 2 * np.cos(beta)), z2 / (np.cos(bb) ** 2 * np.cos(beta))
    assert virtual_teeth(z1, beta, an) == pytest.approx(zn1, rel=1e-14)
    q = (0.04723 + 0.15551 / zn1 + 0.25791 / zn2 - 0.00635 * x1 - 0.11654 * x1 / zn1
         - 0.00193 * x2 - 0.24188 * x2 / zn2 + 0.00529 * x1**2 + 0.00182 * x2**2)
    assert theoretical_single_stiffness(z1, z2, x1, x2, beta, an) == pytest.approx(1e9 / q,
                                                                                   rel=1e-12)
    c_r = 1 + np.log(0.5) / (5 * np.exp(3.0 / 5))
    expect = 1e9 / q * 0.8 * c_r * 0.975 * np.cos(beta)
    got = single_stiffness(z1, z2, x1, x2, beta, an, rim_width_ratio=0.5,
                           rim_thickness_ratio=3.0)
    assert got == pytest.approx(expect, rel=1e-12)
    assert mesh_stiffness(got, 1.5) == pytest.approx(got * 1.375, rel=1e-12)
    assert mesh_stiffness(got, 1.1) == pytest.approx(got * 1.075 * 0.9, rel=1e-12)
    assert mesh_stiffness(got, 1.1, reduce_low_contact_ratio=False) == pytest.approx(
        got * 1.075, rel=1e-12)


def test_iso_validity_range():
    """Bad input: the q′ regression is only valid for x1 >= x2 and −0.5 <= x1 + x2 <= 2."""
    with pytest.raises(ValueError, match="x1 >= x2"):
        single_stiffness(20, 40, 0.0, 0.3)
    with pytest.raises(ValueError):
        single_stiffness(20, 40, 1.5, 1.0)
