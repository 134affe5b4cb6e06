"""Smoke and labelling tests of pipeline.plots.spectra (Agg)."""

from __future__ import annotations

import io

import matplotlib.pyplot as plt
import numpy as np
import pytest
import xarray as xr

from pipeline.plots import dynamics as D
from pipeline.plots import spectra as P
from pipeline.signal.line_spectra import compute_spectra

from .helpers import make_response


def test_figures_draw_with_units_and_unstable_notice(tmp_path):
    """Reference: the report's figure rules — each figure saves as PNG, every data
    axis label carries a unit in brackets, and an unstable speed shows the UNSTABLE notice
    instead of a spectrum."""
    sp = [1000.0, 1500.0, 2000.0, 2500.0]
    a = compute_spectra(make_response(speeds=sp, stable=[1, 1, 0, 1]))
    b = compute_spectra(make_response(speeds=sp, seed=5))
    figs = [P.spectrum_figure(a, 1000.0, "B1"), P.time_history_figure(a, 1500.0),
            P.order_track_figure(a, "B2", "Fy", critical_speeds=[1800.0]),
            P.campbell_map_figure(a, "B1", "Mx"),
            P.overlay_figure({"a": a, "b": b}, "B1", "Fy", speed=1000.0),
            P.time_history_overlay_figure({"case 1": a, "case 2": b}, 1000.0, "B2", "Fy"),
            P.time_history_overlay_figure({"case 1": a, "case 2": b}, 2000.0, "B2", "Fy"),
            P.overlay_figure({"a": a, "b": b}, "B1", "Fy", label="fe1"),
            P.torque_speed_map_figure({100.0: a, 200.0: b}, "B1", "Fy"),
            P.torque_speed_map_figure({100.0: a, 200.0: b}, "B1", "Fy", label="2·fe1")]
    for k, fig in enumerate(figs):
        for ax in fig.axes:
            if ax.get_label() == "<colorbar>":
                continue
            for text in (ax.get_xlabel(), ax.get_ylabel()):
                if text:
                    assert "[" in text and "]" in text, text
        path = tmp_path / f"f{k}.png"
        fig.savefig(path, dpi=80)
        assert path.stat().st_size > 1000
        plt.close(fig)
    fig = P.spectrum_figure(a, 2000.0, "B1")
    texts = [t.get_text() for ax in fig.axes for t in ax.texts]
    assert any("UNSTABLE" in t for t in texts)
    plt.close(fig)


def _texts(fig) -> list[str]:
    return [t.get_text() for ax in fig.axes for t in ax.texts]


def test_gear_dynamics_figures_draw():
    """Reference: the figures of the gear-dynamics curves (order cuts, waterfall with a floor,
    mesh K_v / force / DTE, dB differences against a reference case) save as PNG with a unit
    in brackets on every data axis label."""
    sp = [1000.0, 1500.0, 2000.0, 2500.0]
    a = compute_spectra(make_response(speeds=sp, stable=[1, 1, 0, 1]))
    b = compute_spectra(make_response(speeds=sp, seed=5))
    figs = [P.order_cuts_figure(a, "B1", ["Fx", "Fy"], criticals=[(1800.0, "mode 3 x, 2·fe1")],
                                noise_floor=1e-6),
            P.campbell_map_figure(a, "B2", "Fy", noise_floor=1e-6, title="Waterfall"),
            D.mesh_dynamics_figure({"100": a, "200": b}, str(a["mesh"].values[0])),
            D.level_difference_figure({"a": a, "b": b}, "a", "B1", "Fy", 1500.0,
                                      noise_floor=1e-6)]
    for fig in figs:
        for ax in fig.axes:
            if ax.get_label() == "<colorbar>":
                continue
            for text in (ax.get_xlabel(), ax.get_ylabel()):
                if text:
                    assert "[" in text and "]" in text, text
        buffer = io.BytesIO()
        fig.savefig(buffer, format="png", dpi=60)
        assert len(buffer.getvalue()) > 1000
    with pytest.raises(KeyError):
        D.level_difference_figure({"a": a}, "z", "B1", "Fy", 1500.0)


def test_lines_below_the_floor_are_neither_drawn_nor_labelled():
    """Invariant (exact): with the Fz lines of B1 made round-off (1e-13 of the force vector),
    the Fz panel of the spectrum at the noise floor 1e-6 draws no stem and carries no order
    label (it says "no load"), the tracks of Fz hold no point, and the order labels of the
    other panels are lines above the floor; without a floor the round-off is drawn."""
    resp = make_response(speeds=[1000.0, 1500.0])
    load = resp["bearing_load"].values.copy()
    dyn = ~np.all(resp["mesh_order"].values == 0, axis=1)
    load[:, 0, 2, dyn] *= 1e-13 / np.abs(load[:, 0, 2, dyn]).max()
    resp["bearing_load"].values[:] = load
    a = compute_spectra(resp)
    fig = P.spectrum_figure(a, 1000.0, "B1", components=["Fx", "Fz"], noise_floor=1e-6)
    fz = fig.axes[2]
    assert [t.get_text() for t in fz.texts] == ["no load: this bearing carries no such component"]
    labels = {str(v) for v in a["order_label"].values}
    assert {t.get_text() for t in fig.axes[0].texts} <= labels
    fig = P.spectrum_figure(a, 1000.0, "B1", components=["Fx", "Fz"])
    assert len(fig.axes[2].texts) > 0 and "no load" not in fig.axes[2].texts[0].get_text()
    fig = P.order_track_figure(a, "B1", "Fz", noise_floor=1e-6)
    assert all(np.all(np.isnan(line.get_ydata())) for line in fig.axes[0].lines
               if line.get_marker() == "o")
    assert "no line above the noise floor" in _texts(fig)


def test_critical_marks_label_mode_and_order():
    """Closed form: the critical-speed table rows within the speed range become
    (speed, "mode j label, h·fe_m"), fe_m numbered in the order of the meshes, sorted by
    speed, and each is written on the order cuts."""
    modes = xr.Dataset({
        "critical_speed": ("critical", [3000.0, 1200.0, 9000.0]),
        "critical_mode": ("critical", [7, 4, 2]),
        "critical_label": ("critical", ["wheel bending", "torsion", "axial"]),
        "critical_mesh": ("critical", ["bevel", "spur", "spur"]),
        "critical_harmonic": ("critical", [2, 1, 3]),
    })
    marks = P.critical_marks(modes, ["spur", "bevel"], (1000.0, 5000.0))
    assert marks == [(1200.0, "mode 4 torsion, fe1"), (3000.0, "mode 7 wheel bending, 2·fe2")]
    a = compute_spectra(make_response(speeds=[1000.0, 2000.0, 3000.0]))
    fig = P.order_cuts_figure(a, "B1", ["Fx"], criticals=marks)
    assert {m[1] for m in marks} <= set(_texts(fig))


def test_rms_map_excludes_the_static_mean():
    """Invariant (rtol 1e-12): the torque × speed RMS map shows the RMS of the dynamic part,
    20 log10 √(Σ_{f>0} |X|²/2): scaling the 0 Hz mean by 1e3 leaves it unchanged."""
    resp = make_response(speeds=[1000.0, 1500.0])
    a = compute_spectra(resp)
    big = resp.copy(deep=True)
    mean = np.asarray(a["order_label"].values == "mean")
    assert mean.sum() == 1
    origin = np.all(resp["mesh_order"].values == 0, axis=1)
    big["bearing_load"].values[..., origin] *= 1e3
    b = compute_spectra(big)
    za, zb = (P.torque_speed_map_figure({1.0: d, 2.0: d}, "B1", "Fy").axes[0].collections[0]
              .get_array() for d in (a, b))
    lines = a["bearing_load"].sel(bearing="B1", component="Fy").values
    f = a["frequency"].values
    expect = 20 * np.log10(np.sqrt(np.sum(np.where(f > 0, np.abs(lines), 0.0) ** 2, axis=-1)
                                   / 2))
    np.testing.assert_allclose(np.asarray(za).reshape(2, -1)[0], expect, rtol=1e-12)
    np.testing.assert_allclose(np.asarray(za), np.asarray(zb), rtol=1e-12)
