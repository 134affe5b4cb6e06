"""Synthetic mesh stiffness and loaded STE of a perfect linear mesh (paper, section 5).

The paper's section 5 signals describe the mesh stiffness directly:

    k(θ₁) = k̄ (1 + Σ_h a_h f(h z₁ θ₁ + φ_h)),   f = sin (paper) or cos,

with h the harmonic order in mesh orders, a_h relative amplitudes and z₁ the driver's tooth
count, so that at constant speed z₁θ₁ = 2π fe t. A linear mesh (perfect gears, no
modification) with that stiffness carries the normal load W with the loaded STE

    δ_s(θ₁) = W / k(θ₁)                                          (docs/excitation.md §3.1)

and, since dW/dδ_s = k(θ₁) at fixed θ₁, eq. 4–6 give back k(θ₁) exactly.
"""

from __future__ import annotations

import numpy as np


def synthetic_stiffness(mesh_phase, mean_stiffness, orders, amplitudes, phases, waveform="sine"):
    """Mesh stiffness k [N/m] of the paper's synthetic signals.

    Parameters
    ----------
    mesh_phase : array, rad
        z₁ θ₁, the phase of the mesh cycle (2π per mesh period).
    mean_stiffness : float, N/m
        k̄.
    orders : sequence of int
        Harmonic orders h (mesh orders).
    amplitudes : sequence of float, 1
        Relative amplitudes a_h.
    phases : sequence of float, rad
        Phases φ_h.
    waveform : {"sine", "cosine"}
    """
    if waveform not in ("sine", "cosine"):
        raise ValueError(f"waveform must be 'sine' or 'cosine', got {waveform!r}")
    func = np.sin if waveform == "sine" else np.cos
    phase = np.asarray(mesh_phase, dtype=float)
    relative = np.ones_like(phase)
    for order, amplitude, phi in zip(orders, amplitudes, phases, strict=True):
        relative = relative + amplitude * func(order * phase + phi)
    return mean_stiffness * relative


def linear_mesh_ste(normal_load, stiffness):
    """Loaded STE δ_s = W / k [m] of a linear mesh without geometric deviations.

    Parameters
    ----------
    normal_load : float or array, N
        Transmitted load W along the STE measuring direction; broadcast against ``stiffness``.
    stiffness : array, N/m
        Mesh stiffness k(θ₁) (must be positive).
    """
    stiffness = np.asarray(stiffness, dtype=float)
    if np.any(stiffness <= 0):
        raise ValueError("the mesh stiffness must be positive at every pinion angle")
    return np.asarray(normal_load, dtype=float) / stiffness
