#!/usr/bin/env bash
# Status command of the local-cluster profile: prints success, failed or running for the job id
# that submit.sh printed, from the files submit.sh writes (.snakemake/local-cluster/<id>/).
#
#   status.sh JOBID
#
# exit present: success if it holds 0, else failed. No exit yet: running while the job's
# process lives (a zombie, ended but not yet reaped, does not count), failed when it is gone
# without writing one (killed).
set -uo pipefail
dir=".snakemake/local-cluster/$1"
finished() {
  if [ -f "$dir/exit" ]; then
    if [ "$(cat "$dir/exit")" = "0" ]; then echo success; else echo failed; fi
    exit 0
  fi
}
finished
state="$(ps -o stat= -p "$(cat "$dir/pid" 2>/dev/null)" 2>/dev/null)"
case "$state" in
  "" | Z*) ;;
  *) echo running; exit 0 ;;
esac
finished  # it may have ended between the two checks
echo failed
