#!/usr/bin/env bash
# Stand-in for a cluster's status command (sacct, qstat) for jobs started by local_submit.sh:
# prints running, success or failed for the job id given as the only argument.
set -euo pipefail
jobid="$1"
rc="${LOCAL_CLUSTER_DIR:-.snakemake/local-cluster}/$jobid.rc"
# the exit status first (a finished job's id may be reused), then whether it still runs, then the
# exit status again (it is written just before the job's process ends); a zombie has ended
state="$(ps -o stat= -p "$jobid" 2> /dev/null || true)"
if [[ ! -f "$rc" && -n "$state" && "$state" != Z* ]]; then
    echo running
elif [[ -f "$rc" ]]; then
    if [[ "$(cat "$rc")" == 0 ]]; then echo success; else echo failed; fi
else
    echo failed # the job died without writing its exit status
fi
