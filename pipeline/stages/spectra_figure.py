"""Command ``spectra_figure``: spectrum, time-history, order-track and colour-map figures of one
bearing of a response or spectra file, for a look outside the report (no workflow rule; the
report draws the same figures, :mod:`pipeline.plots.spectra`).

Command line::

    python -m pipeline.stages.spectra_figure response.nc --speed 3000 --bearing B1 --output f
    python -m pipeline.stages.spectra_figure spectra.nc --response response.nc --speed 3000 ...

A spectra file leaves its merged lines to its response file
(:mod:`pipeline.signal.spectra_file`): pass that with ``--response``.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from pipeline.cli import run_main
from pipeline.plots.spectra import (
    campbell_map_figure,
    order_track_figure,
    spectrum_figure,
    time_history_figure,
)
from pipeline.signal.line_spectra import as_spectra
from pipeline.signal.spectra_file import read_line_dataset


def main(argv: Sequence[str] | None = None) -> int:
    """Spectrum, time-history and order-track figures of one response or spectra file."""
    p = argparse.ArgumentParser(description=main.__doc__)
    p.add_argument("dataset")
    p.add_argument("--response", default=None,
                   help="the response file of a spectra-file dataset (its merged lines)")
    p.add_argument("--speed", type=float, required=True)
    p.add_argument("--bearing", required=True)
    p.add_argument("--component", default="Fy")
    p.add_argument("--output", required=True, help="file stem; _spectrum.png etc. appended")
    a = p.parse_args(argv)
    try:
        ds = read_line_dataset(a.dataset, a.response)
    except ValueError as err:
        p.error(str(err))
    spectra = as_spectra(ds)
    figs = {"spectrum": spectrum_figure(spectra, a.speed, a.bearing),
            "time": time_history_figure(spectra, a.speed),
            "tracks": order_track_figure(spectra, a.bearing, a.component),
            "map": campbell_map_figure(spectra, a.bearing, a.component)}
    for key, fig in figs.items():
        fig.savefig(f"{a.output}_{key}.png", dpi=200)
    return 0


if __name__ == "__main__":
    sys.exit(run_main(main, "spectra_figure"))
