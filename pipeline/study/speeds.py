"""Speed blocks of a study: the input-shaft speeds of one entry of ``operating.speeds_rpm``,
the unit of recomputation of the response stage (docs/architecture.md §3)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SpeedBlock:
    """One block of input-shaft speeds (the unit of recomputation of the response stage).

    Attributes
    ----------
    name : str
    speeds_rpm : tuple of float, rpm
    """

    name: str
    speeds_rpm: tuple[float, ...]



def speed_block(block: Mapping) -> SpeedBlock:
    """Speeds [rpm] of one entry of ``operating.speeds_rpm``."""
    if "values" in block:
        speeds = tuple(float(v) for v in block["values"])
    else:
        speeds = tuple(float(v) for v in np.linspace(block["start"], block["stop"], block["num"]))
    return SpeedBlock(name=block["name"], speeds_rpm=speeds)
