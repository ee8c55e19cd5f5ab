"""The workflow on a cluster-like executor: every job in its own process, as on a cluster.

Snakemake's ``cluster-generic`` executor plugin submits each job through a command, like
``sbatch`` or ``qsub``; here ``tests/workflow/cluster/submit.sh`` runs the job script in the
background on this machine and ``tests/workflow/cluster/status.sh`` reports its state. Each job is a
fresh Python process that re-reads the workflow, so the run only succeeds (and only equals
the local run) if every job reads just its declared inputs and writes its declared outputs,
with no state shared in memory. See docs/cluster.md.

The same run is the workflow's determinism check: its jobs run in another order, in other
processes and on one thread each (``--max-threads 1``; the local run gives the two-thread
rule two), and every result file but the measurements equals the local run's.

It builds the small study's targets (``SMALL_TARGETS``), not the whole study: every job
under a cluster executor re-reads the workflow in its own process, and the stages they need
(the motion study's problems, planning, costs, learners and baselines, the adaptation
report's two-thread job) are the ones whose outputs could depend on order or threads.
"""

import copy
import json
import re
import shlex
import time

import pytest
import yaml

from workflow.utils import (
    REPO,
    SMALL_TARGETS,
    compare_outputs,
    make_workdir,
    motion_dir,
    planned_jobs,
    result_files,
    run_snakemake,
    small_config,
)

# the small reference run is built once, by the worker that runs both of its users
pytestmark = [pytest.mark.workflow, pytest.mark.xdist_group("small_build")]

TINY = yaml.safe_load((REPO / "tests" / "data" / "tiny_config.yaml").read_text())
CLUSTER = REPO / "tests" / "workflow" / "cluster"


def cluster_args(state) -> list[str]:
    """The executor options of a cluster-generic run whose job bookkeeping is in ``state``."""
    submit = f"bash {shlex.quote(str(CLUSTER / 'submit.sh'))} {shlex.quote(str(state))}"
    status = f"bash {shlex.quote(str(CLUSTER / 'status.sh'))} {shlex.quote(str(state))}"
    return [
        "--executor",
        "cluster-generic",
        "--cluster-generic-submit-cmd",
        submit,
        "--cluster-generic-status-cmd",
        status,
        "--jobs",
        "4",
        "--seconds-between-status-checks",
        "1",
        "--max-threads",
        "1",
    ]


def test_cluster_run_equals_the_local_run(small_reference, tmp_path):
    local, env = small_reference  # the local run of the same config
    cfg = small_config(TINY)
    # Both runs import the package named on PYTHONPATH; the cluster jobs get it through the
    # environment, as on SLURM.
    cluster = make_workdir(_mkdir(tmp_path / "cluster"), copy.deepcopy(cfg))
    (cluster / ".env.json").write_text(json.dumps(env))  # run_snakemake uses it every call
    n_jobs = len(planned_jobs(cluster, *SMALL_TARGETS))
    assert n_jobs > 12

    state = cluster / ".cluster"
    t0 = time.monotonic()
    proc = run_snakemake(cluster, *cluster_args(state), *SMALL_TARGETS)
    print(f"cluster-generic run: {time.monotonic() - t0:.0f} s, {n_jobs} jobs")

    # Every job but the local ones (the target rule `all`) went through the submit script,
    # each in its own process that exited 0.
    log = proc.stdout + proc.stderr
    submitted = re.findall(r"Submitted job \d+ with external jobid '(\d+)'", log)
    remote = re.findall(r"^rule (\w+):", log, re.MULTILINE)
    local_rules = re.findall(r"^localrule (\w+):", log, re.MULTILINE)
    assert len(remote) + len(local_rules) == n_jobs, log
    assert len(submitted) == len(remote) > 12, log
    assert len(set(submitted)) == len(submitted)
    for jobid in submitted:
        exit_file = state / f"{jobid}.exit"
        assert exit_file.read_text().strip() == "0", (state / f"{jobid}.log").read_text()
        job_log = (state / f"{jobid}.log").read_text()
        # the job ran the package named in its environment (its log names it)
        assert env["PYTHONPATH"] in job_log
        # on one thread, whatever its rule asks for
        assert "--max-threads 1" in job_log

    # the same targets as the local run: the same files, equal but for the measurements
    built = result_files(cluster)
    assert len(built) > 40 and built == result_files(local)
    assert compare_outputs(local, cluster) > 30
    # the planning shards, the pool and the library are compared too (none is a measurement):
    # the study plans in the default mode, a vertex budget, so planning is deterministic
    default = yaml.safe_load((REPO / "config.yaml").read_text())["motion"]["planning"]
    assert cfg["motion"]["planning"]["termination"] == default["termination"] == "vertices"
    motion = [
        motion_dir(local, stage="plan") / "shard0.npz",
        *(motion_dir(local, stage="library") / n for n in ("pool.npz", "library.npz")),
    ]
    assert compare_outputs(local, cluster, only=[p.relative_to(local) for p in motion]) == 3
    assert planned_jobs(cluster, *SMALL_TARGETS) == []


def _mkdir(path):
    path.mkdir()
    return path
