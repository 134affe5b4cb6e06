"""The stages: the only modules with a command line (``python -m pipeline.stages.<name>``),
one per Snakemake rule. Each reads the files of earlier stages and its own config slice,
calls the physics through the study layer and writes one NetCDF file (or figure)
(docs/architecture.md §1)."""
