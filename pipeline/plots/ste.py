"""Figures of the ste and stiffness stages for one mesh of one case, over the swept torques.

Four panels: loaded STE versus pinion angle at each torque; mesh stiffness versus pinion
angle; load sharing between tooth pairs at the highest torque (analytic method); and the
peak-to-peak STE versus torque (the Harris map), with the mean STE.

The ``ste_figure`` stage draws it (:mod:`pipeline.stages.ste_figure`).
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure


def ste_figure(stiffness_sets, ste_sets, title: str = ""):
    """Figure from stiffness-stage and ste-stage datasets of one mesh at several torques."""
    order = np.argsort([float(ds["input_torque"]) for ds in stiffness_sets])
    stiffness_sets = [stiffness_sets[i] for i in order]
    ste_sets = [ste_sets[i] for i in order]
    fig = Figure(figsize=(11, 7.5))
    axes = fig.subplots(2, 2)
    (a_ste, a_k), (a_share, a_map) = axes
    for ds in stiffness_sets:
        deg = np.degrees(ds["pinion_angle"].values)
        label = f"T_in = {float(ds['input_torque']):g} N·m"
        a_ste.plot(deg, ds["ste"].values * 1e6, label=label)
        a_k.plot(deg, ds["mesh_stiffness"].values / 1e6, label=label)
    a_ste.set(xlabel="pinion angle θ₁ [deg]", ylabel="loaded STE [µm]",
              title="Loaded static transmission error")
    a_k.set(xlabel="pinion angle θ₁ [deg]", ylabel="mesh stiffness [N/µm]",
            title="Mesh stiffness k = ∂T/(r ∂STE)")
    a_ste.legend(fontsize=8)
    last = ste_sets[-1]
    if "tooth_pair_load" in last:
        loads = last["tooth_pair_load"].values[1] / 1e3
        deg = np.degrees(last["pinion_angle"].values)
        for j in range(loads.shape[1]):
            a_share.plot(deg, loads[:, j], label=f"pair slot {j}")
        a_share.plot(deg, loads.sum(axis=1), "k--", lw=1, label="total")
        a_share.set(xlabel="pinion angle θ₁ [deg]", ylabel="tooth-pair load [kN]",
                    title=f"Load sharing at T_in = {float(last['input_torque']):g} N·m")
        a_share.legend(fontsize=8)
    else:
        method = last.attrs.get("excitation_method")
        a_share.text(0.5, 0.5, f"no tooth-pair data\n(method {method})",
                     ha="center", va="center", transform=a_share.transAxes)
        a_share.set_axis_off()
    torques = [float(ds["input_torque"]) for ds in stiffness_sets]
    a_map.plot(torques, [float(ds["ste_peak_to_peak"]) * 1e6 for ds in stiffness_sets], "o-",
               label="peak-to-peak")
    a_map.plot(torques, [float(ds["mean_ste"]) * 1e6 for ds in stiffness_sets], "s--",
               label="mean")
    a_map.set(xlabel="input torque [N·m]", ylabel="STE [µm]",
              title="STE versus torque (Harris map)")
    a_map.legend(fontsize=8)
    for ax in axes.ravel():
        ax.grid(alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    return fig
