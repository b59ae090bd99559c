#!/usr/bin/env bash
# Stand-in for a cluster's cancel command (scancel, qdel) for jobs started by local_submit.sh:
# stops each job given as an argument (its whole session: the job script and its snakemake).
for jobid in "$@"; do
    kill -TERM -- "-$jobid" 2> /dev/null || true
done
