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
# Resources per job. Memory and cores come from the rules: every rule announces
# resources: mem_mb (sbatch --mem) and threads (sbatch --cpus-per-task, 1: the stages run
# single-threaded, the Snakefile sets one BLAS thread per job) from the job's size
# (pipeline/resources.py, fitted to measured peaks; docs/resources.md). Set neither mem_mb
# nor cpus_per_task per rule here: set-resources and a cpus_per_task resource would override
# the rules' figures. mem_mb under default-resources only serves a rule without figures.
# runtime in minutes (not measured per job size: a cluster's nodes differ too much).
default-resources:
  mem_mb: 1000
  runtime: 15
  disk_mb: 1000                # scratch space: the stages write only to the results folder
set-resources:
  ste:
    runtime: 10
  stiffness:
    runtime: 10
  ste_figure:
    runtime: 10
  model_figure:
    runtime: 10
  modes:
    runtime: 60
  response:
    runtime: 120
  spectra:
    runtime: 30
  findings:                    # one job: re-solves the speed of each finding (10 by default)
    runtime: 30
  report:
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
