"""The NumPy cubic interpolants of :mod:`pipeline.excitation.cubic` against SciPy's.

Kind: second method (SciPy's ``CubicSpline`` and ``PchipInterpolator``, the implementations the
module reproduces operation for operation) plus closed forms (a line, a parabola, a cubic
reproduced exactly by the not-a-knot spline). Tolerance: 1e-12 relative to the data's scale
(the only difference is the tridiagonal solve: Thomas elimination against LAPACK's banded LU,
round-off); the closed forms to 1e-12 as well.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import CubicSpline, PchipInterpolator

from pipeline.excitation.cubic import cubic_spline, pchip

RTOL = 1e-12


def _grid(rng, n, uniform):
    if uniform:
        return np.linspace(0.3, 2.1, n)
    return np.cumsum(rng.uniform(0.2, 3.0, n))


def _probe(x):
    """Points inside, at every breakpoint, and beyond both ends."""
    span = x[-1] - x[0]
    return np.concatenate([np.linspace(x[0] - 0.3 * span, x[-1] + 0.3 * span, 301), x])


@pytest.mark.parametrize("n", [2, 3, 4, 5, 17, 128])
@pytest.mark.parametrize("uniform", [True, False])
def test_not_a_knot_spline_matches_scipy(n, uniform):
    rng = np.random.default_rng(n + 100 * uniform)
    x = _grid(rng, n, uniform)
    y = rng.normal(size=n) * 1e-6
    probe = _probe(x)
    ours = cubic_spline(x, y)(probe)
    theirs = CubicSpline(x, y)(probe)
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=RTOL * np.abs(theirs).max())


@pytest.mark.parametrize("n", [3, 4, 5, 24, 129])
@pytest.mark.parametrize("uniform", [True, False])
def test_periodic_spline_matches_scipy(n, uniform):
    rng = np.random.default_rng(7 * n + uniform)
    x = _grid(rng, n, uniform)
    y = rng.normal(size=n) * 1e-6
    y[-1] = y[0]
    probe = _probe(x)  # beyond the ends: reduced modulo the span by both
    ours = cubic_spline(x, y, periodic=True)(probe)
    theirs = CubicSpline(x, y, bc_type="periodic")(probe)
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=RTOL * np.abs(theirs).max())


@pytest.mark.parametrize("n", [2, 3, 4, 9])
@pytest.mark.parametrize("shape", ["monotone", "rough", "flat"])
def test_pchip_matches_scipy(n, shape):
    """Torque levels × angles, as the STE table calls it (axis 0), at and between levels."""
    rng = np.random.default_rng(n)
    x = np.cumsum(rng.uniform(100.0, 900.0, n))
    y = rng.normal(size=(n, 40))
    if shape == "monotone":
        y = np.cumsum(np.abs(y), axis=0)
    elif shape == "flat":  # repeated values: the zero-slope branch of eq. (4)
        y[1] = y[0]
    probe = np.concatenate([np.linspace(x[0], x[-1], 57), x])
    ours = pchip(x, y)(probe)
    theirs = PchipInterpolator(x, y, axis=0)(probe)
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=RTOL * np.abs(theirs).max())
    one = pchip(x, y[:, 3])(probe)  # 1-D values
    np.testing.assert_allclose(one, theirs[:, 3], rtol=0, atol=RTOL * np.abs(theirs).max())


def test_closed_forms():
    """Two points: the line; three with not-a-knot: the parabola; any n: a cubic exactly."""
    x = np.array([0.0, 0.7, 1.9, 2.4, 3.6])
    probe = np.linspace(-1.0, 4.5, 41)
    line = cubic_spline(x[:2], 2.0 + 3.0 * x[:2])(probe)
    np.testing.assert_allclose(line, 2.0 + 3.0 * probe, rtol=RTOL)
    parabola = cubic_spline(x[:3], 1.0 - x[:3] + 0.5 * x[:3] ** 2)(probe)
    np.testing.assert_allclose(parabola, 1.0 - probe + 0.5 * probe ** 2, rtol=RTOL)
    cubic = cubic_spline(x, x ** 3 - 2 * x)(probe)
    np.testing.assert_allclose(cubic, probe ** 3 - 2 * probe, rtol=RTOL, atol=RTOL * 100)
    np.testing.assert_allclose(pchip(x[:2], 2.0 + 3.0 * x[:2])(probe), 2.0 + 3.0 * probe,
                               rtol=RTOL)


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match="increasing"):
        cubic_spline([0.0, 0.0, 1.0], [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=r"y\[0\] == y\[-1\]"):
        cubic_spline([0.0, 1.0, 2.0, 3.0], [1.0, 2.0, 3.0, 4.0], periodic=True)
    with pytest.raises(ValueError, match="increasing"):
        pchip([1.0], [[1.0]])
