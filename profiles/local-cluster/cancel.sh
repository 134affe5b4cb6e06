#!/usr/bin/env bash
# Cancel command of the local-cluster profile: ends the jobs (ids from submit.sh) with all their
# processes (each job is its own process group, started by setsid).
#
#   cancel.sh JOBID...
for id in "$@"; do
  pid="$(cat ".snakemake/local-cluster/$id/pid" 2>/dev/null)" || continue
  kill -TERM -- "-$pid" 2>/dev/null || true
done
