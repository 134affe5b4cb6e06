"""The bearing load lines of one speed block as the exports write them (CSV, NetCDF, Nastran).

Built from the merged spectra (:func:`pipeline.signal.line_spectra.compute_spectra`; a
response dataset is turned into its spectra first) at the speeds an analyst selects
(``export.speeds_rpm``, :func:`pipeline.signal.line_spectra.select_speeds`). Every format
writes the same :class:`LoadLines`:

- **Order labels** in ASCII (:func:`pipeline.signal.lines.ascii_label`: ``2*fe1``,
  ``fe2-fe1``, ``fe1-2*f_input``), the same text in every file.
- **Round-off lines left out.** An entry (speed, bearing, component, line) is exported only
  when |X| > :data:`ROUNDOFF_RTOL` · the largest line of the same signal, the bearing's force
  (Fx Fy Fz) or moment (Mx My Mz) at that speed (every line, the mean included, and the
  three components: round-off scales with the vector, so an axial force of 1e-13 N on a
  bearing carrying kN radially is round-off even where it is the component's only line),
  and |X| > 0: exact zeros (a component a bearing does not carry) and round-off
  (1e-11 N beside kN lines) are not rows. The NetCDF, a dense array, writes such
  entries as 0.0 and leaves out the lines that no signal exports at any stable speed.
- **Unstable speeds** (``stable`` = 0, parametric instability) have no line at all.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from pipeline.signal.line_spectra import as_spectra, bearing_positions, select_speeds
from pipeline.signal.lines import ascii_label

__all__ = ["ROUNDOFF_RTOL", "LoadLines", "load_lines"]

#: an entry at or below this fraction of the largest line of the same signal (the bearing's
#: force or moment at that speed) is round-off and is not exported (relative, 1)
ROUNDOFF_RTOL = 1e-9


@dataclass(frozen=True)
class LoadLines:
    """Bearing load lines of the exported speeds of one block (housing frame).

    Attributes
    ----------
    speeds : (n_speed,) [rpm] the exported speeds, increasing
    stable : (n_speed,) bool, False at a parametrically unstable speed (no lines)
    frequency : (n_speed, n_line) [Hz] line frequencies (lines by increasing frequency)
    labels : (n_line,) ASCII order labels (``mean`` for the 0 Hz line)
    loads : (n_speed, n_bearing, n_component, n_line) complex one-sided peak amplitudes
        [N for Fx Fy Fz, N*m for Mx My Mz], x(t) = Re Σ X exp(i 2π f t)
    exported : same shape, bool: the entry is a row (stable, above round-off, non-zero)
    bearings, components : names; positions : (n_bearing, 3) [m] bearing centres
    label_meshes : ASCII text of the fe/f_shaft names (``fe1 = spur; ...``)
    source_config_hash, source_pipeline_version : provenance of the response
    """

    speeds: np.ndarray
    stable: np.ndarray
    frequency: np.ndarray
    labels: tuple[str, ...]
    loads: np.ndarray
    exported: np.ndarray
    bearings: tuple[str, ...]
    components: tuple[str, ...]
    positions: np.ndarray
    label_meshes: str
    source_config_hash: str
    source_pipeline_version: str

    def line_is_mean(self) -> np.ndarray:
        """(n_line,) bool: the 0 Hz (mean) line."""
        return np.array([label == "mean" for label in self.labels])

    def lines_used(self) -> np.ndarray:
        """(n_line,) bool: lines exported for some signal at some speed."""
        return self.exported.any(axis=(0, 1, 2))


def load_lines(spectra: xr.Dataset, speeds="all", *, rtol: float = ROUNDOFF_RTOL) -> LoadLines:
    """:class:`LoadLines` of the speeds ``speeds`` (a list of rpm or ``"all"``,
    :func:`pipeline.signal.line_spectra.select_speeds`) of a spectra or response dataset;
    lines sorted by frequency, entries at or below ``rtol`` · the signal's largest line not
    exported (module docstring)."""
    spectra = as_spectra(spectra)
    picked = select_speeds(spectra["speed"].values, speeds)
    freq = np.asarray(spectra["frequency"].transpose("speed", "line").values, float)
    valid = np.all(np.isfinite(freq), axis=1)
    order = np.argsort(freq[valid][0] if valid.any() else np.arange(freq.shape[1]),
                       kind="stable")
    X = spectra["bearing_load"].transpose("speed", "bearing", "component", "line").values
    X = X[picked][..., order]
    stable = np.asarray(spectra["stable"].values).astype(bool)[picked]
    mag = np.abs(np.nan_to_num(X))
    comps = [str(v) for v in spectra["component"].values]
    largest = np.zeros(mag.shape[:-1] + (1,))
    for kind in ("F", "M"):            # forces and moments: one signal each per bearing
        of = [i for i, c in enumerate(comps) if c.startswith(kind)]
        if of:
            largest[:, :, of] = mag[:, :, of].max(axis=(2, 3), keepdims=True)
    exported = (mag > rtol * largest) & (mag > 0) & stable[:, None, None, None]
    return LoadLines(
        speeds=np.asarray(spectra["speed"].values, float)[picked],
        stable=stable,
        frequency=freq[picked][:, order],
        labels=tuple(ascii_label(str(spectra["order_label"].values[i])) for i in order),
        loads=X,
        exported=exported,
        bearings=tuple(str(v) for v in spectra["bearing"].values),
        components=tuple(str(v) for v in spectra["component"].values),
        positions=bearing_positions(spectra),
        label_meshes=ascii_label(str(spectra.attrs.get("order_label_meshes", ""))),
        source_config_hash=str(spectra.attrs.get("source_config_hash", "")),
        source_pipeline_version=str(spectra.attrs.get("source_pipeline_version", "")),
    )
