"""The noise floor of line spectra (pipeline.signal.floor)."""

from __future__ import annotations

import numpy as np
import pytest

from pipeline.signal.floor import above_floor, bearing_load_above_floor


def test_floor_of_one_signal_closed_form():
    """Closed form (exact): with r = 1e-6 and dynamic lines 1, 1e-5, 1e-7, the reference is 1
    (the 1e9 mean is excluded from it and is never above the floor); 1e-7 < 1e-6 is below,
    an exact zero and a NaN line are never above."""
    lines = np.array([1e9, 1.0, 1e-5j, 1e-7, 0.0, np.nan])
    dynamic = np.array([False, True, True, True, True, True])
    got = above_floor(lines, dynamic, 1e-6)
    np.testing.assert_array_equal(got, [False, True, True, False, False, False])
    # the threshold itself is kept (≥), just below it is not
    edge = above_floor(np.array([2.0, 2e-6, 1.999e-6]), np.ones(3, bool), 1e-6)
    np.testing.assert_array_equal(edge, [True, True, False])


def test_floor_is_per_speed_and_rejects_a_negative_floor():
    """Closed form: every leading index is its own signal (one speed, one bearing)."""
    lines = np.array([[0.0, 1.0, 1e-9], [0.0, 1e-9, 1e-18]])
    got = above_floor(lines, np.array([False, True, True]), 1e-6)
    np.testing.assert_array_equal(got, [[False, True, False], [False, True, False]])
    with pytest.raises(ValueError):
        above_floor(lines, np.array([False, True, True]), -1.0)


def test_bearing_floor_is_relative_to_the_force_vector():
    """Closed form: a component whose lines are all round-off (1e-13 N beside a 2 kN Fx line)
    is all below the floor of the bearing's force vector, though its largest line would pass
    a floor of its own; the moments are a signal of their own."""
    components = ["Fx", "Fy", "Fz", "Mx"]
    dynamic = np.array([False, True, True])
    loads = np.array([[[5e3, 2e3, 1.0], [0.0, 1e-13, 1e-14], [0.0, 5e-3, 3e-3],
                       [10.0, 1e-12, 1e-13]]])                     # (bearing, comp, line)
    got = bearing_load_above_floor(loads, components, dynamic, 1e-6)
    np.testing.assert_array_equal(got[0], [[False, True, True], [False, False, False],
                                           [False, True, True], [False, True, True]])
    alone = above_floor(loads[0, 1], dynamic, 1e-6)
    assert alone[1]                                   # what a per-component floor would keep
