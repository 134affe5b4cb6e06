"""Helical thin-slice model: slice convergence, contact-length harmonics, lead terms."""

import numpy as np
import pytest

from pipeline.gears.analytic import default_angles, loaded_ste
from pipeline.gears.mesh_geometry import cylindrical_pair_geometry
from pipeline.gears.spec import MicroGeometry, STEOptions

from .conftest import helical_pair, spur_case_b


def _harmonics(x, n_max=3):
    c = np.fft.rfft(x) / x.size
    return c[0].real, 2 * np.abs(c[1:n_max + 1])


def _closed_form(eps_a, eps_b, n):
    if eps_b == 0:
        return 2 * np.abs(np.sin(np.pi * n * eps_a)) / (np.pi * n * eps_a)
    return (2 * np.abs(np.sin(np.pi * n * eps_a) * np.sin(np.pi * n * eps_b))
            / (np.pi**2 * n**2 * eps_a * eps_b))


@pytest.mark.parametrize("eps_b", [1.0, 1.5, 0.7, 2.0])
def test_contact_length_harmonics_identity(eps_b):
    """Closed form (docs/validation.md §7, Velex & Maatar 1996): for constant stiffness per
    unit contact length the mesh stiffness follows the total contact length L(θ), whose n-th
    mesh harmonic is A_n/L̄ = 2|sin(πnε_α) sin(πnε_β)|/(π²n²ε_α ε_β), L̄ = ε_α b/cos β_b;
    all harmonics vanish at integer ε_β. L(θ) from the loaded contact widths of the slice
    model (unmodified pair: every slice on the path is loaded); 256 angles per mesh, 40 slices;
    tolerance 1.5e-3 on A_n/L̄ and 1e-4 on L̄."""
    beta = np.radians(20)
    b = eps_b * np.pi * 3e-3 / np.sin(beta)
    spec = helical_pair(face_width=b)
    g = cylindrical_pair_geometry(spec)
    assert g.overlap_ratio == pytest.approx(eps_b, rel=1e-12)
    res = loaded_ste(spec, [200.0], default_angles(spec, 256),
                     STEOptions(slices=40, coupling_length=0.0))
    length = res.contact_width[0].sum(axis=1) / np.cos(g.base_helix_angle)
    mean, amp = _harmonics(length)
    l_bar = g.transverse_contact_ratio * b / np.cos(g.base_helix_angle)
    assert mean == pytest.approx(l_bar, rel=1e-4)
    expect = [_closed_form(g.transverse_contact_ratio, eps_b, n) for n in (1, 2, 3)]
    np.testing.assert_allclose(amp / mean, expect, atol=1.5e-3)
    if float(eps_b).is_integer():
        assert np.all(amp / mean < 1.5e-3)
        # with constant stiffness per length the STE ripple would vanish; with the real,
        # position-dependent stiffness it is small but not zero
        assert np.ptp(res.ste[0]) < 0.1 * res.ste[0].mean()


def test_spur_harmonics_limit(case_b):
    """Closed form, spur limit ε_β → 0: A_n/L̄ = 2|sin(πnε_α)|/(πnε_α) (1e-3)."""
    res = loaded_ste(case_b, [10.0], default_angles(case_b, 512))
    g = cylindrical_pair_geometry(case_b)
    mean, amp = _harmonics(res.contact_width[0].sum(axis=1))
    expect = [_closed_form(g.transverse_contact_ratio, 0.0, n) for n in (1, 2, 3)]
    np.testing.assert_allclose(amp / mean, expect, atol=1e-3)
    np.testing.assert_allclose(expect, [0.363, 0.137, 0.052], atol=1.5e-3)  # docs/validation.md §7


def test_slice_count_convergence():
    """Second solver (self-convergence): with lead crowning and misalignment, where slice
    coupling and partial contact matter, mean and peak-to-peak STE at 20 and 40 slices agree
    with an 80-slice solution within 0.5 % and 1.5 % (measured: 0.02 % / 0.7 % at 20 slices)."""
    crown = MicroGeometry(lead_crowning=8e-6)
    spec = helical_pair(micro=(crown, MicroGeometry()), misalignment=10e-6)
    angles = default_angles(spec, 64)
    out = {n: loaded_ste(spec, [100.0, 400.0], angles, STEOptions(slices=n))
           for n in (20, 40, 80)}
    ref = out[80]
    for n in (20, 40):
        np.testing.assert_allclose(out[n].ste.mean(axis=1), ref.ste.mean(axis=1), rtol=5e-3)
        np.testing.assert_allclose(out[n].peak_to_peak, ref.peak_to_peak, rtol=1.5e-2)


def test_lead_terms_and_coupling_behaviour():
    """Qualitative physics (no published value; inequalities only): misalignment
    concentrates the load (larger elastic part STE − NLTE,
    partial contact width); lead crowning on a spur pair triggers the slice model; the slice
    coupling hardly acts on unmodified gears (uniform approach: only the slice-to-slice change
    of the contact deflection loads it, < 1e-3)."""
    angles = default_angles(helical_pair(), 32)
    base = loaded_ste(helical_pair(), [100.0], angles)
    mis = loaded_ste(helical_pair(misalignment=15e-6), [100.0], angles)
    elastic = (mis.ste - mis.unloaded_ste).mean()
    assert elastic > 1.3 * (base.ste - base.unloaded_ste).mean()
    assert mis.contact_width.sum(axis=-1).mean() < base.contact_width.sum(axis=-1).mean()
    unc = loaded_ste(helical_pair(), [100.0], angles, STEOptions(coupling_length=0.0))
    np.testing.assert_allclose(unc.ste, base.ste, rtol=1e-3)
    crowned = spur_case_b(micro=(MicroGeometry(lead_crowning=5e-6), MicroGeometry()))
    res = loaded_ste(crowned, [5.0], default_angles(crowned, 32), STEOptions(slices=16))
    plain = loaded_ste(spur_case_b(), [5.0], default_angles(crowned, 32))
    assert res.ste.mean() > plain.ste.mean()
    assert res.contact_width.max() < crowned.face_width


def test_spur_limit_and_iso_magnitude():
    """Second solver: as β → 0 the slice model reproduces the single-slice spur model
    (1e-6 on mean and p-p at β = 1e-4 rad). Order of magnitude: the mean mesh stiffness of a
    20° helical pair is within ±25 % of ISO 6336-1 c_γα·b (measured −2.4 %)."""
    from pipeline.gears.iso6336 import mesh_stiffness, single_stiffness
    from pipeline.gears.spec import GearPairSpec

    kw = dict(teeth=(23, 61), normal_module=3e-3, face_width=30e-3, bore_diameter=(0.03, 0.08))
    spur = GearPairSpec(**kw)
    angles = default_angles(spur, 128)
    ref = loaded_ste(spur, [200.0], angles)
    thin = loaded_ste(GearPairSpec(kind="helical", helix_angle=1e-4, **kw), [200.0], angles)
    assert thin.ste.mean() == pytest.approx(ref.ste.mean(), rel=1e-6)
    assert thin.peak_to_peak[0] == pytest.approx(ref.peak_to_peak[0], rel=1e-5)
    spec = helical_pair()
    g = cylindrical_pair_geometry(spec)
    res = loaded_ste(spec, [200.0], default_angles(spec, 128))
    k_mean = np.mean((200.0 / res.reference_radius) / res.ste[0])
    iso = mesh_stiffness(single_stiffness(23, 61, helix_angle=spec.helix_angle),
                         g.transverse_contact_ratio) * spec.face_width
    assert k_mean == pytest.approx(iso, rel=0.25)


def test_helix_sense_mirrors_the_face():
    """Kind: invariant (symmetry y → −y). Reversing the sweep of the contact lines
    (``helix_sense`` −1) is the mirror image of the face: with the misalignment reversed too
    the STE is the same and the thin-slice loads are mirrored, to 1e-9; the slice loads sum
    to the tooth-pair loads (1e-9 of T/r_b1); without lead terms the sweep sense changes
    nothing. 23/61 teeth, β = 20°, b = 30 mm, 8 slices, 100 N·m."""
    from dataclasses import replace

    spec = replace(helical_pair(), misalignment=12e-6)
    angles = default_angles(spec, 64)
    opts = STEOptions(slices=8)
    plus = loaded_ste(spec, [100.0], angles, opts)
    minus = loaded_ste(replace(spec, helix_sense=-1, misalignment=-12e-6), [100.0], angles,
                       opts)
    scale = 100.0 / plus.reference_radius
    np.testing.assert_allclose(minus.ste, plus.ste, rtol=1e-9)
    np.testing.assert_allclose(minus.face_load[..., ::-1], plus.face_load, atol=1e-9 * scale)
    np.testing.assert_allclose(plus.face_load.sum(-1), plus.pair_load.sum(-1),
                               atol=1e-9 * scale)
    aligned = replace(spec, misalignment=0.0)
    a, b = (loaded_ste(replace(aligned, helix_sense=s), [100.0], angles, opts)
            for s in (1, -1))
    np.testing.assert_allclose(a.ste, b.ste, rtol=1e-9)
    with pytest.raises(ValueError, match="helix_sense"):
        replace(spec, helix_sense=0)
