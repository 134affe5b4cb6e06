"""Noise floor of line spectra: which lines of a signal are data, which are round-off
(docs/report.md §1).

The steady-state solvers leave round-off at every lattice line a signal does not carry
(1e-10 … 1e-19 of its real lines: an axial force of a bearing that carries none, a sideband
of a mesh without runout). Drawn, labelled or ranked as data, those lines mislead. A line X_n
of a signal is *above the floor* when

    |X_n| ≥ r · max_{n' dynamic} |X_{n'}|,   r = ``report.noise_floor`` [1],

the maximum taken over the signal's *dynamic* lines (f > 0; the 0 Hz mean is the static load,
not part of the dynamic part, and is never "above the floor" here) at the same case, torque and
speed. The signal of a bearing-load component is its vector at the bearing — the force
(Fx, Fy, Fz) or the moment (Mx, My, Mz) — not the component alone: round-off scales with
the vector, so a component that carries no dynamic load (its lines all round-off, 1e-13 N beside
kN lines of the other components) is all below the floor, where a floor relative to its own
largest line would keep its largest round-off line (the rule of the export's round-off filter,
:data:`pipeline.exchange.load_lines.ROUNDOFF_RTOL`, which however includes the mean).
Exact zeros and non-finite lines (unstable speeds) are never above the floor.
"""

from __future__ import annotations

import numpy as np

__all__ = ["above_floor", "bearing_load_above_floor"]


def above_floor(lines: np.ndarray, dynamic: np.ndarray, rel: float,
                axis: tuple[int, ...] = ()) -> np.ndarray:
    """Lines above the noise floor (module docstring): bool of the shape of ``lines``.

    Parameters
    ----------
    lines : complex or real line amplitudes (..., n_line) [units of the signal]
    dynamic : (n_line,) bool, True for the dynamic lines (f > 0), False for the 0 Hz mean
    rel : the relative floor r ≥ 0 [1]
    axis : further axes of ``lines`` (not the last) that belong to one signal: the reference
        maximum is taken over them as well (e.g. the three force components of a bearing)

    Returns
    -------
    bool array: |X| ≥ r · max over the signal's dynamic lines, |X| > 0, finite, dynamic.
    """
    if rel < 0:
        raise ValueError(f"noise floor must be ≥ 0, got {rel}")
    mag = np.abs(np.asarray(lines))
    dynamic = np.asarray(dynamic, bool)
    if dynamic.shape != mag.shape[-1:]:
        raise ValueError(f"dynamic mask of shape {dynamic.shape} for lines {mag.shape}")
    finite = np.isfinite(mag)
    data = np.where(finite & dynamic, mag, 0.0)
    reference = data.max(axis=(*axis, mag.ndim - 1), keepdims=True, initial=0.0)
    return finite & dynamic & (mag > 0) & (mag >= rel * reference)


def bearing_load_above_floor(loads: np.ndarray, components: list[str], dynamic: np.ndarray,
                             rel: float) -> np.ndarray:
    """:func:`above_floor` of bearing loads (..., component, line) [N or N·m] whose
    ``components`` (names such as ``Fx``, ``My``) are split into the force signal (F…) and the
    moment signal (M…) of each bearing: each component's floor is relative to the largest
    dynamic line of its vector."""
    loads = np.asarray(loads)
    out = np.zeros(loads.shape, bool)
    for kind in ("F", "M"):
        idx = [i for i, c in enumerate(components) if str(c).startswith(kind)]
        if idx:
            out[..., idx, :] = above_floor(loads[..., idx, :], dynamic, rel,
                                           axis=(loads.ndim - 2,))
    return out
