"""The dynamic factor, the RMS of the dynamic part and level differences
(pipeline.signal.dynamics_curves)."""

from __future__ import annotations

import numpy as np

from pipeline.signal.dynamics_curves import dynamic_factor, dynamic_rms, level_difference_db


def test_dynamic_factor_of_one_line_closed_form():
    """Closed form (rtol 1e-12): F(t) = W + A cos(2π fe t + φ) has K_v = 1 + A/W at every
    speed and phase; the maximum is W + A and the static force W."""
    fe = np.array([100.0, 150.0, 200.0])
    freq = np.outer(fe / fe[0], [0.0, fe[0]])                      # (speed, line): 0, fe
    w, a = 2.0e4, 3.1e3
    lines = np.array([[[w, a * np.exp(1j * phi)]] for phi in (0.0, 0.7, -2.9)])
    got = dynamic_factor(freq, fe, lines)
    np.testing.assert_allclose(got.factor, 1.0 + a / w, rtol=1e-12)
    np.testing.assert_allclose(got.maximum, w + a, rtol=1e-12)
    np.testing.assert_allclose(got.static, w, rtol=0)
    assert got.exact_period


def test_dynamic_factor_of_two_harmonics_second_method():
    """Second method (rtol 1e-9): with lines at fe and 2·fe the maximum over the period equals
    the maximum of a densely sampled history (1e5 samples refined by the same closed form);
    an unstable speed (NaN lines) gives NaN."""
    fe = np.array([120.0, 240.0])
    freq = np.outer(fe / fe[0], [0.0, 120.0, 240.0])
    lines = np.array([[[1e4, 900.0 * np.exp(0.3j), 700.0 * np.exp(-1.2j)]],
                      [[np.nan, np.nan, np.nan]]])
    got = dynamic_factor(freq, fe, lines)
    t = np.linspace(0.0, 1.0 / fe[0], 100001)
    hist = (lines[0, 0, None, :] * np.exp(2j * np.pi * np.outer(t, freq[0]))).real.sum(axis=1)
    np.testing.assert_allclose(got.maximum[0, 0], hist.max(), rtol=1e-9)
    np.testing.assert_allclose(got.factor[0, 0], hist.max() / 1e4, rtol=1e-9)
    assert np.isnan(got.factor[1, 0]) and np.isnan(got.static[1, 0])


def test_dynamic_rms_excludes_the_mean_closed_form():
    """Closed form (rtol 1e-15): lines (mean 90, 3, 4j) give √((9 + 16)/2) = 3.5355…, not the
    RMS with the mean; a mask drops the 4j line (√(9/2)); NaN lines give NaN."""
    lines = np.array([[90.0, 3.0, 4.0j], [np.nan, np.nan, np.nan]])
    freq = np.array([0.0, 50.0, 100.0])
    np.testing.assert_allclose(dynamic_rms(lines, freq)[0], np.sqrt(12.5), rtol=1e-15)
    assert np.isnan(dynamic_rms(lines, freq)[1])
    mask = np.array([[True, True, False], [True, True, True]])
    np.testing.assert_allclose(dynamic_rms(lines, freq, mask)[0], np.sqrt(4.5), rtol=1e-15)


def test_level_difference_closed_form():
    """Closed form (abs 1e-12 dB): 10 against 1 is +20 dB, 1 against 10j is −20 dB, √2 against 1
    is 3.0103 dB; an absent line (zero, NaN, masked) on either side gives NaN."""
    got = level_difference_db(np.array([10.0, 1.0, np.sqrt(2.0), 0.0, np.nan, 5.0]),
                              np.array([1.0, 10.0j, 1.0, 1.0, 1.0, 5.0]),
                              reference_present=np.array([1, 1, 1, 1, 1, 0], bool))
    np.testing.assert_allclose(got[:3], [20.0, -20.0, 10 * np.log10(2.0)], atol=1e-12)
    assert np.all(np.isnan(got[3:]))
