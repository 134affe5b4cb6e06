"""Canonical forms: JSON of configuration slices and its hash, number labels in file names.

The workflow passes each stage the canonical JSON of the slice it reads (Snakemake ``params``
then trigger reruns), and every result file stores it with its SHA-256 (:mod:`pipeline.io`).
Kept apart from the configuration modules so that the stages' code fingerprints
(:mod:`pipeline.provenance`) depend on this small module only.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Mapping
from typing import Any

import numpy as np


def canonical_json(obj: Any) -> str:
    """Canonical JSON of a config slice: sorted keys, no whitespace, floats as Python prints."""
    return json.dumps(_plain(obj), sort_keys=True, separators=(",", ":"), ensure_ascii=False)


def config_hash(obj: Any) -> str:
    """SHA-256 (hex) of the canonical JSON of ``obj``."""
    return hashlib.sha256(canonical_json(obj).encode("utf-8")).hexdigest()


def _plain(obj: Any) -> Any:
    """Turn numpy scalars and tuples into plain JSON types."""
    if isinstance(obj, Mapping):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_plain(v) for v in obj]
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        raise ValueError(f"non-finite number {obj} in a config slice")
    return obj


def number_label(value: float) -> str:
    """Shortest positional label of a number that reads back to the same float, for result
    paths and file names: ``955.0 → '955'``, ``512.5 → '512.5'``, ``1234567.0 → '1234567'``
    (distinct floats never share a label)."""
    return np.format_float_positional(float(value), trim="-")


#: speed labels (file names, comments) are rounded to this step [rpm]
SPEED_LABEL_STEP_RPM = 0.01


def speed_label(rpm: float) -> str:
    """Rounded, stable label of a speed [rpm] for file names and comments: the speed rounded
    to :data:`SPEED_LABEL_STEP_RPM` (0.01 rpm), shortest positional form
    (``2081.6326530612246 → '2081.63'``, ``6000.0 → '6000'``); a speed list that
    ``spectra.time_histories_rpm`` or ``export.speeds_rpm`` takes from these labels selects
    the same speeds (:data:`pipeline.signal.line_spectra.SPEED_MATCH_RPM`)."""
    return np.format_float_positional(round(float(rpm) / SPEED_LABEL_STEP_RPM)
                                      * SPEED_LABEL_STEP_RPM, precision=2, trim="-")
