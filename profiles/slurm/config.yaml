# SLURM cluster, with Snakemake's SLURM executor plugin
# (pip install snakemake-executor-plugin-slurm), from a login node:
#   snakemake --profile profiles/slurm [--configfile study.yaml]
# Each job (or group of jobs) is an sbatch job that runs the rule's command under srun. The
# results folder must be on a file system the nodes share; HDF5 file locking, which fails on
# NFS and Lustre, is off in every job (the Snakefile sets HDF5_USE_FILE_LOCKING=FALSE unless
# it is set). Account and partition: add slurm_account and slurm_partition to
# default-resources, or give them on the command line
# (--default-resources slurm_account=ACCOUNT slurm_partition=PARTITION).
# tests/test_cluster.py checks that every key here is an option of the installed Snakemake.
executor: slurm
jobs: 100                     # jobs queued or running at a time
latency-wait: 60              # s to wait for a job's files to show on the shared file system
retries: 1                    # once more on a node failure or a pre-emption
# Resources per job. Measured peak memory: 100-190 MB for every stage on a one-torque study of
# the default gearbox (3 speeds per block); mem_mb leaves room for longer speed blocks and
# larger models. runtime in minutes. One core per job: the stages run single-threaded (the
# Snakefile sets one BLAS thread per job).
default-resources:
  mem_mb: 1000
  runtime: 15
  cpus_per_task: 1
  disk_mb: 1000                # scratch space: the stages write only to the results folder
set-resources:
  ste:
    mem_mb: 500
    runtime: 10
  stiffness:
    mem_mb: 500
    runtime: 10
  ste_figure:
    mem_mb: 500
    runtime: 10
  model_figure:
    mem_mb: 500
    runtime: 10
  modes:
    mem_mb: 2000
    runtime: 60
  response:
    mem_mb: 4000
    runtime: 120
  spectra:
    mem_mb: 2000
    runtime: 30
  findings:                    # one job: re-solves the speed of each finding (10 by default)
    mem_mb: 2000
    runtime: 30
  report:
    mem_mb: 2000
    runtime: 30
# The small jobs in fewer submissions (a batch job costs seconds to tens of seconds to start):
# the ste and stiffness jobs of up to four (case, mesh, torque) triples in one, and up to four
# figures in one. A group job asks for the sum of its parallel jobs' memory and cores.
groups:
  ste: mesh
  stiffness: mesh
  ste_figure: figures
  model_figure: figures
group-components:
  mesh: 4
  figures: 4
