#!/usr/bin/env bash
# A stand-in for a cluster's submit command (sbatch, qsub) for snakemake-executor-plugin-cluster-generic: it
# starts the job script it is given as a separate local process, detached, and prints its process id as the
# job id. Without a status command the plugin learns that a job ended from the marker files the job script
# writes, as on a cluster.
set -euo pipefail
jobscript="$1"
nohup bash "$jobscript" > "$jobscript.log" 2>&1 < /dev/null &
echo "$!"
