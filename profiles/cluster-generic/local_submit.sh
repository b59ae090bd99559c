#!/usr/bin/env bash
# Stand-in for a cluster's submit command (sbatch, qsub) on one machine: starts the job script
# snakemake hands over (the last argument) as a separate background process, detached from
# snakemake, and prints its job id (the process id). The job's output goes to
# <jobdir>/<id>.log and its exit status to <jobdir>/<id>.rc, which local_status.sh reads.
# <jobdir> is $LOCAL_CLUSTER_DIR, or .snakemake/local-cluster in the working directory.
set -euo pipefail
jobscript="${!#}"
jobdir="${LOCAL_CLUSTER_DIR:-.snakemake/local-cluster}"
mkdir -p "$jobdir"
jobdir="$(cd "$jobdir" && pwd)"
# The job is this bash process, in a session of its own (local_cancel.sh stops the whole job): its
# $$ is the $! printed below (setsid does not fork here: a background child leads no group).
# shellcheck disable=SC2016
setsid bash -c '
    bash "$1" > "$2/$$.log" 2>&1
    echo $? > "$2/$$.rc.tmp" && mv "$2/$$.rc.tmp" "$2/$$.rc"
' job "$jobscript" "$jobdir" < /dev/null > /dev/null 2>&1 &
echo $!
