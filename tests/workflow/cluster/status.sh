#!/usr/bin/env bash
# Job status for the cluster-generic executor plugin:
# `--cluster-generic-status-cmd "bash tests/workflow/cluster/status.sh STATE_DIR"`; Snakemake
# appends the job id printed by submit.sh and expects one line: running, success or failed.
set -uo pipefail
state=$1
id=$2
result() {
    if [[ "$(cat "$state/$id.exit")" == 0 ]]; then echo success; else echo failed; fi
}
if [[ -f "$state/$id.exit" ]]; then
    result
elif kill -0 "$id" 2> /dev/null; then
    echo running
elif [[ -f "$state/$id.exit" ]]; then # it ended between the two checks
    result
else # gone without an exit code: killed (or lost, as a node can be)
    echo failed
fi
