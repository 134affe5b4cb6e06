# Local stand-in for a cluster, with Snakemake's cluster-generic executor plugin
# (pip install snakemake-executor-plugin-cluster-generic; it is in the test extra):
#   snakemake --profile profiles/local-cluster [--configfile study.yaml]
# Every job (or group of jobs) is submitted with submit.sh and runs as its own process, a
# Snakemake of its own that works only from the files of the jobs before it, as on a cluster
# node; status.sh reports it from the files submit.sh writes. tests/test_cluster.py runs a small
# study this way and compares every result with a local run.
# Scripts named here are found in this folder (Snakemake resolves names of files in a profile's
# folder); the job states go to .snakemake/local-cluster/ of the working folder.
executor: cluster-generic
cluster-generic-submit-cmd: submit.sh
cluster-generic-status-cmd: status.sh
cluster-generic-cancel-cmd: cancel.sh
jobs: 2                              # jobs at a time: the cores of this machine
seconds-between-status-checks: 1     # local jobs take seconds (a batch system: tens of seconds)
latency-wait: 10
# The same grouping as profiles/slurm: one submission for the ste and stiffness jobs of up to
# four (case, mesh, torque) triples, one for up to four figures.
groups:
  ste: mesh
  stiffness: mesh
  ste_figure: figures
  model_figure: figures
group-components:
  mesh: 4
  figures: 4
