"""A stage's command line never ends in a traceback for a problem the pipeline explains: one
``ERROR`` line naming the stage and the file, exit status 1, no output written
(:func:`pipeline.cli.run_main`); a fault of the pipeline itself keeps its traceback (status 2).

Kind of check: behaviour of the command line (subprocess) and of ``run_main`` in process.
"""

from __future__ import annotations

import logging
import subprocess
import sys

from pipeline.cli import run_main
from pipeline.config.errors import ConfigError


def test_a_damaged_input_file_is_one_error_line(tmp_path):
    """The stiffness stage given a file that is not NetCDF: status 1, one line naming it."""
    bad = tmp_path / "ste.nc"
    bad.write_bytes(b"not a netcdf file at all")
    out = tmp_path / "stiffness.nc"
    result = subprocess.run(
        [sys.executable, "-m", "pipeline.stages.stiffness", "--slice", "{}", "--ste", str(bad),
         "--output", str(out)], capture_output=True, text=True, check=False)
    assert result.returncode == 1, result.stderr
    assert "Traceback" not in result.stderr, result.stderr
    errors = [line for line in result.stderr.splitlines() if " ERROR " in line]
    assert len(errors) == 1 and str(bad) in errors[0], result.stderr
    assert not out.exists()


def test_run_main_statuses(caplog):
    """A pipeline exception: status 1, its message logged; any other: status 2, traceback."""
    def explained():
        raise ConfigError("solver.harmonics", 0, "must be >= 1")

    def fault():
        raise ZeroDivisionError("division by zero")

    with caplog.at_level(logging.ERROR):
        assert run_main(explained, "response") == 1
        assert run_main(fault, "response") == 2
        assert run_main(lambda: None, "response") == 0
    messages = [r.getMessage() for r in caplog.records]
    assert any("'solver.harmonics'" in m for m in messages)
    assert any(r.exc_info for r in caplog.records if "unexpected" in r.getMessage())
