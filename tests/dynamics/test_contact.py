"""The contact-loss check (issue #11, item 7): smallest mesh force over the period.

References: closed forms (W − A for one cosine; W − A − B for two harmonics in phase at their
common trough) and an independent brute-force sampling of the same line sum (10⁶ samples
over the common period); tolerance 1e-6 of the line amplitudes.
"""

from __future__ import annotations

import numpy as np

from pipeline.dynamics.contact import common_period_in_mesh_periods, minimum_over_period


def _brute(freq_ratios, lines, period, n=1_000_000):
    tau = np.linspace(0.0, period, n, endpoint=False)
    sig = np.zeros_like(tau)
    for r, x in zip(freq_ratios, lines, strict=True):
        sig += (x * np.exp(2j * np.pi * r * tau)).real
    return sig.min()


def test_one_mesh_closed_forms():
    """W + A cos: min W − A; W + A cos(τ) + B cos(2τ + π): the troughs coincide, W − A − B."""
    fe = np.array([100.0, 250.0])
    f = fe[:, None] * np.array([0.0, 1.0, 2.0])[None]
    w, a, b = 1000.0, 600.0, 150.0
    lines = np.array([[[w, a, 0.0]], [[w, a, -b]]], dtype=complex)   # (speed, mesh, line)
    check = minimum_over_period(f, fe, lines)
    np.testing.assert_allclose(check.minimum[:, 0], [w - a, w - a - b], rtol=1e-9)
    np.testing.assert_allclose(check.margin[:, 0], [(w - a) / w, (w - a - b) / w], rtol=1e-9)
    assert check.exact_period and not check.loss.any()


def test_two_commensurate_meshes_against_brute_force():
    """Lines p·fe1 + q·fe2 with fe2/fe1 = 23/65 (the default train's ratio): common period
    65 mesh periods; random phases; the sampled and refined minimum equals a 10⁶-sample brute
    force to 1e-6 of the amplitude sum, and a loss is flagged when the mean is lowered."""
    rng = np.random.default_rng(3)
    ratios = [0.0, 1.0, 23 / 65, 2.0, 1.0 - 23 / 65, 46 / 65]
    amps = np.array([1.0, 0.3, 0.25, 0.1, 0.05, 0.08]) * 1e4
    lines = amps * np.exp(2j * np.pi * rng.random(len(ratios)))
    lines[0] = amps[0]
    assert common_period_in_mesh_periods(ratios) == 65
    fe1 = 300.0
    check = minimum_over_period(np.array([ratios]) * fe1, np.array([fe1]),
                                lines[None, None, :])
    want = _brute(ratios, lines, 65.0)
    assert abs(check.minimum[0, 0] - want) < 1e-6 * amps[1:].sum()
    low = lines.copy()
    low[0] = 0.5 * amps[1:].sum()
    assert minimum_over_period(np.array([ratios]) * fe1, np.array([fe1]),
                               low[None, None, :]).loss[0, 0]


def test_incommensurate_ratio_is_sampled_not_exact():
    """An irrational ratio has no common period: sampled over the cap, marked not exact,
    and the sampled minimum is an upper bound of the true infimum W − A − B."""
    r = [0.0, 1.0, np.sqrt(2.0) / 3.0]
    lines = np.array([10.0, 3.0, 2.0], complex)
    check = minimum_over_period(np.array([r]), np.array([1.0]), lines[None, None, :],
                                max_samples=4096)
    assert not check.exact_period
    assert 10.0 - 5.0 - 1e-9 <= check.minimum[0, 0] < 10.0 - 5.0 + 0.5
