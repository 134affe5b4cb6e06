# Conda environment of the pipeline; mirrors pyproject.toml (tests/test_packaging.py checks it).
# Every rule names it (`conda:`): `snakemake --software-deployment-method conda` builds it once
# and runs each job's bare `python` in it, with the workflow folder on PYTHONPATH for the
# pipeline's own code (pipeline/workflow.py: interpreter). By hand, as a development setup:
#   conda env create -f envs/pipeline.yaml && conda activate gearbox-noise && pip install -e .
name: gearbox-noise
channels:
  - conda-forge
  - bioconda
dependencies:
  - python>=3.11
  - numpy>=1.26
  - scipy>=1.11
  - snakemake>=8.0
  - xarray>=2024.10
  - netcdf4>=1.7
  - matplotlib>=3.8
  - pyyaml>=6.0
  - jsonschema>=4.18
  - pygments>=2.15
  - pip
