"""Shared gear data for the tests (SI units)."""

import numpy as np
import pytest

from pipeline.gears.spec import GearPairSpec, Material

STEEL_03 = Material(youngs_modulus=206.8e9, poisson_ratio=0.3)
STEEL_033 = Material(youngs_modulus=206.8e9, poisson_ratio=0.33)


def spur_case_b(**kw) -> GearPairSpec:
    """Case B of docs/validation.md §5: 16/48, m = 3.175 mm, b = 16 mm, bore radius 9.76 mm."""
    args = dict(teeth=(16, 48), normal_module=3.175e-3, face_width=16e-3,
                bore_diameter=(2 * 9.76e-3, 2 * 9.76e-3), materials=(STEEL_03, STEEL_03))
    args.update(kw)
    return GearPairSpec(**args)


@pytest.fixture
def case_b():
    return spur_case_b()


def helical_pair(face_width=30e-3, helix_deg=20.0, **kw) -> GearPairSpec:
    args = dict(kind="helical", teeth=(23, 61), normal_module=3e-3, face_width=face_width,
                helix_angle=float(np.radians(helix_deg)), bore_diameter=(0.03, 0.08))
    args.update(kw)
    return GearPairSpec(**args)
