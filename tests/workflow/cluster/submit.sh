#!/usr/bin/env bash
# A local stand-in for a cluster's submit command (sbatch, qsub), for the cluster-generic
# executor plugin: `--cluster-generic-submit-cmd "bash tests/workflow/cluster/submit.sh STATE_DIR"`.
# Snakemake appends the job script. It runs in the background, detached from this shell;
# the job id printed on stdout is its process id. When the job ends its exit code is
# written atomically to STATE_DIR/<id>.exit, which status.sh reads; its output goes to
# STATE_DIR/<id>.log.
set -euo pipefail
state=$1
jobscript=$2
mkdir -p "$state"
# In `bash -c`, $$ is the pid of that shell, which is the $! printed below.
nohup bash -c '
    bash "$2" > "$1/$$.log" 2>&1
    code=$?
    echo "$code" > "$1/$$.exit.tmp" && mv "$1/$$.exit.tmp" "$1/$$.exit"
' submitted-job "$state" "$jobscript" < /dev/null > /dev/null 2>&1 &
echo $!
