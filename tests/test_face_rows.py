"""Rows of a distributed mesh element from the tooth contact's face distribution
(:mod:`pipeline.excitation.face`, issue #11 item 8): helix phase (moving load centroid), lead
terms and misalignment in each slice's own stiffness and STE."""

from __future__ import annotations

import numpy as np
import pytest

from pipeline.excitation.face import face_rows, interval_shares
from pipeline.fem.distributed_mesh import face_slices

B = 0.04            # face width [m]
P_BT = 0.0103       # transverse base pitch [m]
PATH = (0.0, 1.55 * P_BT)    # path of contact [ξ_A, ξ_E]: ε_α = 1.55
TAN_BB = 0.26       # tan β_b: overlap ratio ε_β = b tan β_b / p_bt ≈ 1.01
K_PRIME = 1.4e10    # stiffness per unit contact length (both teeth, in series) [N/m²]


def contact_lines(y, phase):
    """Number of tooth pairs in contact in the transverse section at face position y [m]
    and roll phase ``phase`` [m] (helical pair, contact lines at the base helix angle)."""
    xi = phase[:, None, None] + y[None, :, None] * TAN_BB - np.arange(-4, 5)[None, None] * P_BT
    return ((xi >= PATH[0]) & (xi <= PATH[1])).sum(axis=-1)


def thin_slices(count, phase, load):
    """Thin-slice data of a linear helical mesh with a constant stiffness per unit contact
    length: k_j = k′ Δy n(y_j), every section at the same approach δ = W / Σ k_j."""
    y = -0.5 * B + (np.arange(count) + 0.5) * B / count
    k = K_PRIME * (B / count) * contact_lines(y, phase)
    delta = load / k.sum(axis=1)
    return y, k, k * delta[:, None], delta


def centroid_closed_form(phase):
    """Exact load centroid [m] from mid face: with one approach and one stiffness per unit
    length the load per unit face width is k′ δ n(y), so the centroid is that of the contact
    lines, ∫ y n dy / ∫ n dy, integrated exactly between the breakpoints of n(y) (where a
    contact line leaves the path: y = (ξ_A,E + k p_bt − phase) / tan β_b)."""
    out = []
    for u in np.atleast_1d(phase):
        k = np.arange(-4, 5)
        cuts = np.concatenate([(PATH[0] + k * P_BT - u) / TAN_BB,
                               (PATH[1] + k * P_BT - u) / TAN_BB])
        edges = np.unique(np.clip(np.concatenate([cuts, [-B / 2, B / 2]]), -B / 2, B / 2))
        mid = 0.5 * (edges[1:] + edges[:-1])
        n = contact_lines(mid, np.array([u]))[0]
        width = np.diff(edges)
        out.append(float((n * width * mid).sum() / (n * width).sum()))
    return np.array(out)


def test_interval_shares_tile_the_face():
    """Kind: invariant. Every thin slice is shared out completely (Σ_s a_sj = 1) and each row
    takes its Gauss weight of the face (Σ_j a_sj = J w_s), to 1e-12."""
    _, w = face_slices(B, 5)
    y = -0.5 * B + (np.arange(40) + 0.5) * B / 40
    a = interval_shares(B, y, w)
    np.testing.assert_allclose(a.sum(axis=0), 1.0, atol=1e-12)
    np.testing.assert_allclose(a.sum(axis=1), 40 * w, rtol=1e-12)
    with pytest.raises(ValueError, match="uniform slices"):
        interval_shares(B, y[::2] ** 2, w)


def test_uniform_face_gives_the_uniform_shares():
    """Kind: invariant (the single-point element's limit). A face loaded uniformly (a spur
    pair without lead terms: every thin slice carries W/J and k/J) gives the rows the uniform
    shares w_s k(θ) and the mesh STE itself, to 1e-12: no separation is invented."""
    theta = np.linspace(0, 1, 64, endpoint=False)
    k = 8e8 * (1 + 0.2 * np.sin(2 * np.pi * theta))
    delta = 2e-5 + 1e-6 * np.cos(2 * np.pi * theta)
    y = -0.5 * B + (np.arange(10) + 0.5) * B / 10
    _, w = face_slices(B, 4)
    rows = face_rows(B, y, w, np.repeat(k[:, None] / 10, 10, 1),
                     np.full((64, 10), 1.6e4 / 10), delta)
    np.testing.assert_allclose(rows.stiffness, w[:, None] * k[None], rtol=1e-12)
    np.testing.assert_allclose(rows.ste, np.broadcast_to(delta, (4, 64)), rtol=1e-12)
    np.testing.assert_allclose(rows.gaps, 0.0, atol=1e-20)


def test_rows_keep_the_mesh_totals():
    """Kind: invariant. Σ_s k_s = k and Σ_s k_s δ_s,s = k δ at every angle (the rows excite
    the train with the mesh's own k δ_s), Σ_s W_s = W, Σ_s k̄_s e_s = 0; to 1e-12."""
    phase = np.linspace(0, P_BT, 200, endpoint=False)
    y, k, load, delta = thin_slices(80, phase, 2.0e4)
    k_eps = k * (1 + 0.1 * np.sin(7 * y / B)[None])      # a non-uniform tangent stiffness
    _, w = face_slices(B, 5)
    rows = face_rows(B, y, w, k_eps, load, delta)
    total = k_eps.sum(axis=1)
    np.testing.assert_allclose(rows.stiffness.sum(axis=0), total, rtol=1e-12)
    np.testing.assert_allclose((rows.stiffness * rows.ste).sum(axis=0), total * delta,
                               rtol=1e-12)
    np.testing.assert_allclose(rows.load.sum(axis=0), 2.0e4, rtol=1e-12)
    assert abs(rows.mean_stiffness @ rows.gaps) < 1e-12 * rows.mean_stiffness.sum() * 1e-6


@pytest.mark.parametrize("count, tol", [(3, 0.015), (5, 0.008), (20, 0.0015)])
def test_moving_load_centroid_follows_the_contact_lines(count, tol):
    """Kind: closed form. A linear helical mesh with a constant stiffness per unit contact
    length (the lumped contact-line model of Eritenel & Parker 2009, JSV 326:1, for an
    unmodified pair): its load centroid is the centroid of the contact lines in the plane of
    action, which moves across the face over a mesh period (ε_α = 1.55, ε_β ≈ 1.01 here,
    integrated exactly between the breakpoints). The rows' moment Σ_s ξ_s W_s / W on 400
    thin slices converges to it as the Gauss rows S grow: worst error over the period below
    1.5 %, 0.8 %, 0.15 % of the face width for S = 3, 5, 20 (observed 0.99 %, 0.48 %,
    0.064 %), while the centroid itself swings by 15 % of b peak to peak."""
    phase = np.linspace(0, P_BT, 97, endpoint=False)
    y, k, load, delta = thin_slices(400, phase, 2.0e4)
    xi, w = face_slices(B, count)
    rows = face_rows(B, y, w, k, load, delta)
    got = xi @ rows.load / rows.load.sum(axis=0)
    want = centroid_closed_form(phase)
    assert np.ptp(want) > 0.1 * B
    assert np.max(np.abs(got - want)) < tol * B
