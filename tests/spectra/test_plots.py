"""Smoke and labelling tests of pipeline.plots.spectra (Agg)."""

from __future__ import annotations

import matplotlib.pyplot as plt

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
