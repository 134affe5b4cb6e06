#!/usr/bin/env bash
# Submit command of the local-cluster profile (cluster-generic executor plugin).
#
#   submit.sh JOBSCRIPT      prints the job id
#
# Starts the job script that Snakemake wrote (the last argument) in the background, as its own
# process in its own session (setsid), with nothing inherited on stdin/stdout, and returns at
# once, as a batch system's submit command does. The job's state lives in files under
# .snakemake/local-cluster/<id>/ of the working folder, read by status.sh and cancel.sh:
#   pid    process id of the job (its session and process group id as well)
#   out    stdout and stderr of the job
#   exit   exit status of the job script, written (atomically) when it ends
set -euo pipefail
jobscript="${!#}"
state=".snakemake/local-cluster"
mkdir -p "$state"
dir="$(mktemp -d "$state/job.XXXXXXXX")"
setsid bash -c 'bash "$1" > "$2/out" 2>&1; echo $? > "$2/exit.tmp"; mv "$2/exit.tmp" "$2/exit"' \
  local-job "$jobscript" "$dir" < /dev/null > /dev/null 2>&1 &
echo "$!" > "$dir/pid"
basename "$dir"
