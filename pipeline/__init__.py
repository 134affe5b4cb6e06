"""gearbox-noise: the mechanical source of gear-mesh whine, from gear geometry to bearing loads.

The package holds the physics as plain functions, one module per model, in five layers
(docs/architecture.md §4): infrastructure (:mod:`pipeline.config` loading, I/O, registry),
physics packages, the study layer (:mod:`pipeline.study`), the stages
(:mod:`pipeline.stages`, run by the Snakemake rules as ``python -m pipeline.stages.<stage>``)
and the workflow helpers. Everything inside the physics is SI (m, kg, s, N, rad); degrees and
rpm are converted once, in the study layer.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("gearbox-noise")
except PackageNotFoundError:  # running from a source tree that was not installed
    __version__ = "0.0.0+unknown"

__all__ = ["__version__"]
