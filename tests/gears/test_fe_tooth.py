"""Analytic tooth compliance (bending + shear + axial + Sainsot foundation) vs a 2-D FE model.

Second solver: :mod:`tests.gears.fe_tooth`, plane-strain P2 triangles (scikit-fem) of a full
annular gear body with one tooth, clamped at the bore (the setting of Sainsot, Velex &
Duverger 2004, whose fitted formula includes the body deflection), unit load along the line
of action on the flank; deflection measured at the point where the load line crosses the tooth
centre line (Weber's split between tooth and contact deflection). Budget (docs/validation.md
§5): 20 % on the mean compliance and 30 % on its variation along the profile.
Measured: mean +7 % to +14 %, variation +5 % to +9 % (analytic more compliant); the FE result
is mesh converged to 0.1 % near the root and 2 % at the tip.
"""

import numpy as np
import pytest

from pipeline.gears.compliance import tooth_compliance
from pipeline.gears.profile import tooth_profile
from pipeline.gears.spec import Material

from .fe_tooth import fe_tooth_compliance


@pytest.mark.parametrize("z, h_f", [(30, 2.0), (20, 3.0)])
def test_tooth_compliance_against_plane_strain_fe(z, h_f):
    """Second solver (2-D plane-strain FE, see module docstring): 5 load points from the form
    radius to the tip; mean within 20 %, peak-to-peak within 30 %."""
    p = tooth_profile(z, 1e-3, np.radians(20.0))
    bore = p.root_radius / h_f
    lo = np.sqrt(p.form_radius**2 - p.base_radius**2) + 0.1e-3
    hi = np.sqrt(p.tip_radius**2 - p.base_radius**2) - 0.05e-3
    rolls = np.linspace(lo, hi, 5)
    unit = Material(youngs_modulus=1.0, poisson_ratio=0.3)
    c = tooth_compliance(p, rolls, unit, bore)
    analytic = c.bending + c.shear + c.axial + c.foundation
    fe = fe_tooth_compliance(p, bore, rolls, poisson_ratio=0.3)
    assert np.all(np.diff(fe) > 0) and np.all(np.diff(analytic) > 0)
    assert analytic.mean() == pytest.approx(fe.mean(), rel=0.20)
    assert np.ptp(analytic) == pytest.approx(np.ptp(fe), rel=0.30)
