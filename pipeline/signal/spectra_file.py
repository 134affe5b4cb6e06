"""The spectra stage's file: what it stores, and what a reader restores from it and the response.

A spectra dataset (:func:`pipeline.signal.line_spectra.compute_spectra`) holds the merged
complex lines of every signal S of :data:`~pipeline.signal.line_spectra.SIGNALS`: the
response file's lines summed over each group of coincident lines (``merge_groups``), the 0 Hz
line made real, NaN at unstable speeds. Those are the bulk of the dataset (8 bearings × 6
components × 85 lines of complex doubles per speed on the default model, about 44 kB per speed
compressed) and a copy of what the response file holds, so the file leaves them out
(:func:`spectra_file`) and keeps the map ``merged_line`` (response line → merged line) that
rebuilds them; :func:`with_lines` sums the response file's lines again by that map, the same
operation in the same order, so the restored lines equal the computed ones bit for bit
(:func:`spectra_file` checks it before it drops them). The magnitudes and frequencies of the
dominant lines (``S_dominant_magnitude``, ``S_dominant_frequency``) are the merged lines'
magnitude and frequency at ``S_dominant_line`` (NaN at rank −1) and are restored the same
way. :func:`read_spectra` reads a spectra file and its response file and restores the lines
and the magnitudes, phases and levels (:func:`~pipeline.signal.line_spectra.with_derived`):
the dataset ``compute_spectra`` gave.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from pipeline import registry
from pipeline.io import read_dataset
from pipeline.signal.line_spectra import SIGNALS, stored_spectra, with_derived
from pipeline.signal.lines import group_coincident_lines, magnitude, merge_groups

__all__ = ["DOMINANT", "LINES_ATTR", "merged_line_map", "read_line_dataset", "read_spectra",
           "spectra_file", "with_lines"]

#: dataset attribute of a spectra file listing the signals whose merged lines it leaves to
#: its response file (space-separated names)
LINES_ATTR = "lines_from_response"

#: per-signal variables of the dominant lines that the file leaves out with the lines
#: (``S_dominant_line`` stays: it is what they are taken at)
DOMINANT = ("dominant_magnitude", "dominant_frequency")


def merged_line_map(response: xr.Dataset, rtol: float) -> np.ndarray:
    """Merged line (int, response ``line`` order) of every line of ``response``: the groups of
    :func:`pipeline.signal.lines.group_coincident_lines` of its frequencies at the speeds
    with finite frequencies, as :func:`~pipeline.signal.line_spectra.compute_spectra` forms
    them with the same ``rtol``."""
    freq = np.asarray(response["frequency"].transpose("speed", "line").values, float)
    valid = np.all(np.isfinite(freq), axis=1)
    out = np.full(freq.shape[1], -1, dtype=np.int32)
    for i, members in enumerate(group_coincident_lines(freq[valid], rtol=rtol)):
        out[members] = i
    if np.any(out < 0):
        raise ValueError("a response line belongs to no merged line")
    return out


def with_lines(spectra: xr.Dataset, response: xr.Dataset) -> xr.Dataset:
    """``spectra`` (as read from a spectra file) with the merged complex lines of the signals
    its attribute :data:`LINES_ATTR` names, rebuilt from ``response``, the response file it
    was computed from: lines summed by ``merged_line``, the 0 Hz (``mean``) line real, NaN
    where ``stable`` = 0; and their dominant lines' magnitudes and frequencies at
    ``S_dominant_line`` (NaN at index −1, as :func:`pipeline.signal.lines.dominant_lines`
    gives them). A dataset that has no such attribute is returned as it is."""
    names = str(spectra.attrs.get(LINES_ATTR, "")).split()
    if not names:
        return spectra
    source = response.attrs.get("config_hash")
    if source is not None and spectra.attrs.get("source_config_hash", source) != source:
        raise ValueError("the response file is not the one the spectra file was computed "
                         f"from (config hash {source} ≠ {spectra.attrs['source_config_hash']})")
    if not np.array_equal(np.asarray(response["speed"].values, float),
                          np.asarray(spectra["speed"].values, float)):
        raise ValueError("the response file has other speeds than the spectra file")
    mapping = np.asarray(spectra["merged_line"].values, int)
    groups = [np.flatnonzero(mapping == i) for i in range(spectra.sizes["line"])]
    stable = np.asarray(spectra["stable"].values).astype(bool).reshape(-1)
    is_mean = np.array([str(v) == "mean" for v in spectra["order_label"].values])
    out = spectra.copy()
    for name in names:
        var = response[name]
        dims = [d for d in var.dims if d != "line"]
        if dims[0] != "speed":
            dims = ["speed"] + [d for d in dims if d != "speed"]
        merged = merge_groups(np.asarray(var.transpose(*dims, "line").values).astype(complex),
                              groups, axis=-1)
        merged[..., is_mean] = merged[..., is_mean].real
        merged[~stable] = np.nan + 0j
        extra = ({"component_units": "Fx Fy Fz: N; Mx My Mz: N*m"} if name == "bearing_load"
                 else {})
        out[name] = (tuple(dims) + ("line",), merged, {**registry.attrs(name), **extra})
        idx = np.asarray(spectra[f"{name}_dominant_line"].values)
        freq = np.asarray(spectra["frequency"].transpose("speed", "line").values, float)
        fb = np.broadcast_to(freq.reshape((freq.shape[0],) + (1,) * (merged.ndim - 2)
                                          + (freq.shape[1],)), merged.shape)
        for kind, values in (("dominant_magnitude", magnitude(merged)),
                             ("dominant_frequency", fb)):
            taken = np.take_along_axis(values, np.maximum(idx, 0), axis=-1)
            out[f"{name}_{kind}"] = (spectra[f"{name}_dominant_line"].dims,
                                     np.where(idx >= 0, taken, np.nan),
                                     registry.attrs(f"{name}_{kind}"))
    out.attrs.pop(LINES_ATTR)
    return out


def spectra_file(spectra: xr.Dataset, response: xr.Dataset) -> xr.Dataset:
    """What the spectra stage writes of ``spectra`` (:func:`compute_spectra` of
    ``response``): :func:`~pipeline.signal.line_spectra.stored_spectra` of it less the merged
    complex lines and their dominant magnitudes and frequencies (:data:`DOMINANT`), with
    ``merged_line`` (response_line) and the attribute :data:`LINES_ATTR`.

    Raises
    ------
    RuntimeError
        :func:`with_lines` would not give the lines of ``spectra`` back bit for bit.
    """
    names = [name for name in SIGNALS if name in spectra and name in response]
    out = stored_spectra(spectra).drop_vars(
        names + [f"{name}_{kind}" for name in names for kind in DOMINANT])
    out["merged_line"] = (("response_line",),
                          merged_line_map(response, float(spectra.attrs["merge_rtol"])),
                          registry.attrs("merged_line"))
    out.attrs[LINES_ATTR] = " ".join(names)
    back = with_lines(out, response)
    for name in names + [f"{name}_{kind}" for name in names for kind in DOMINANT]:
        if not (np.array_equal(back[name].values, spectra[name].values, equal_nan=True)
                and back[name].dims == spectra[name].dims
                and back[name].attrs == spectra[name].attrs):
            raise RuntimeError(f"{name} is not rebuilt exactly from the response file; "
                               "refusing to leave it out")
    return out


def read_spectra(path: str | Path, response: str | Path | xr.Dataset) -> xr.Dataset:
    """A spectra file with everything the stage left out restored: the merged lines from its
    response file ``response`` (path or dataset; :func:`with_lines`) and the magnitudes,
    phases and levels (:func:`~pipeline.signal.line_spectra.with_derived`)."""
    resp = response if isinstance(response, xr.Dataset) else read_dataset(response)
    return with_derived(with_lines(read_dataset(path), resp))


def read_line_dataset(path: str | Path, response: str | Path | None) -> xr.Dataset:
    """The dataset at ``path`` with its lines: a response (or any file holding its lines) as
    it is, a spectra file with the merged lines restored from ``response`` (:func:`with_lines`).
    Raises ValueError naming the file when a spectra file comes without its response file."""
    ds = read_dataset(path)
    if LINES_ATTR not in ds.attrs:
        return ds
    if response is None:
        raise ValueError(f"{path} is a spectra file whose lines are in its response file: "
                         "pass it with --response")
    return with_lines(ds, read_dataset(response))
