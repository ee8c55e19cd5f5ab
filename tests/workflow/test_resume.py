"""Fault tolerance: kill the workflow mid-job, resume with --rerun-incomplete, same outputs.

Outputs are written atomically (``primsel.io``: a temporary ``.<name>.*`` beside the final
name, then a rename), so a killed job leaves no half-written file under a final name, and
Snakemake's incomplete markers (``.snakemake/incomplete``) name the outputs of the jobs that
were running; ``--rerun-incomplete`` regenerates exactly those.
"""

import base64
import copy
import json
import os
import signal
import subprocess
import time
from pathlib import Path

import pytest
import yaml

from workflow.utils import (
    ENGINE_ARGS,
    REPO,
    SMALL_TARGETS,
    SNAKEMAKE,
    compare_outputs,
    make_workdir,
    result_files,
    run_snakemake,
    small_config,
)

pytestmark = [pytest.mark.workflow, pytest.mark.xdist_group("small_build")]

TINY = yaml.safe_load((REPO / "tests" / "data" / "tiny_config.yaml").read_text())
# Outputs of the heavy motion jobs (PRM* planning and adaptation-cost shards).
HEAVY = ("results/motion/plan/", "results/motion/costs/")
START_TIMEOUT = 300  # s until a heavy job runs; the heavy jobs start within seconds


def incomplete_outputs(work: Path) -> set[str]:
    """Outputs Snakemake has marked incomplete: its file-persistence markers, decoded.

    Each marker is ``.snakemake/incomplete/<urlsafe base64 of the path>`` (long names are cut
    into folders whose names start with ``@``).
    """
    root = work / ".snakemake" / "incomplete"
    found = set()
    for folder, _, names in os.walk(root):  # os.walk skips what vanishes while it walks
        for name in names:
            if name == "migration_underway":
                continue
            parts = (Path(folder) / name).relative_to(root).parts
            encoded = "".join(p.removeprefix("@") for p in parts)
            found.add(base64.urlsafe_b64decode(encoded).decode())
    return found


def live_processes(pgid: int) -> list[str]:
    """Processes of the process group ``pgid`` that are not zombies."""
    alive = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            text = stat.read_text()
        except OSError:
            continue
        fields = text[text.rindex(")") + 2 :].split()
        if int(fields[2]) == pgid and fields[0] != "Z":
            alive.append(text[: text.rindex(")") + 1])
    return alive


def snapshot(work: Path) -> dict[str, tuple[int, int]]:
    """(inode, mtime) of every result file: an atomic rewrite changes both."""
    out = {}
    for rel in result_files(work):
        st = (work / rel).stat()
        out[str(rel)] = (st.st_ino, st.st_mtime_ns)
    return out


def test_killed_run_resumes_to_the_uninterrupted_outputs(small_reference, tmp_path):
    ref, env = small_reference  # the uninterrupted run of the same config
    cfg = small_config(TINY)
    # The runs build the reference's targets, with its environment.
    work = make_workdir(_mkdir(tmp_path / "killed"), copy.deepcopy(cfg))
    (work / ".env.json").write_text(json.dumps(env))

    # 1. Start the run in its own process group and kill the whole group while a heavy job
    #    runs (its outputs are marked incomplete from the job's start to its end).
    with open(tmp_path / "killed.log", "w") as log:
        proc = subprocess.Popen(
            [SNAKEMAKE, "--cores", "2", *ENGINE_ARGS, *SMALL_TARGETS],
            cwd=work,
            env=env,
            stdout=log,
            stderr=subprocess.STDOUT,
            start_new_session=True,
        )
    try:
        deadline = time.monotonic() + START_TIMEOUT
        while not any(f.startswith(HEAVY) for f in incomplete_outputs(work)):
            if proc.poll() is not None:
                pytest.fail(
                    f"the run ended ({proc.returncode}) before a heavy job was seen running:\n"
                    + (tmp_path / "killed.log").read_text()
                )
            if time.monotonic() > deadline:
                pytest.fail(f"no heavy job started within {START_TIMEOUT} s")
            time.sleep(0.05)
        # Best case: kill when a running job has renamed one output into place and not yet
        # the others (the plan and cost shards write two). If that window is missed, the
        # kill still lands mid-run, and every check below holds either way.
        deadline = time.monotonic() + 10
        while proc.poll() is None and time.monotonic() < deadline:
            if any((work / f).exists() for f in incomplete_outputs(work)):
                break
            time.sleep(0.01)
        if proc.poll() is not None:
            pytest.fail(f"the run ended ({proc.returncode}) before it could be killed")
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
    deadline = time.monotonic() + 30
    while live_processes(proc.pid):
        assert time.monotonic() < deadline, f"still alive after SIGKILL: {live_processes(proc.pid)}"
        time.sleep(0.1)
    assert proc.returncode == -signal.SIGKILL

    # 2. The state the kill left.
    incomplete = incomplete_outputs(work)
    after_kill = snapshot(work)
    assert set(snapshot(ref)) - set(after_kill), "the killed run had finished"
    # No half-written file under a final name: every result file the kill left behind is
    # already the final one, byte for byte (timings aside), even the outputs of a killed job
    # that Snakemake marks incomplete.
    complete = [rel for rel in after_kill if rel not in incomplete]
    assert complete, "the kill came before any job finished"
    compare_outputs(ref, work, only=list(after_kill))
    # Snakemake does not take incomplete outputs for finished ones: without
    # --rerun-incomplete it refuses to go on and names them.
    left = sorted(f for f in incomplete if (work / f).exists())
    proc_dry = run_snakemake(work, "--dry-run", *SMALL_TARGETS, check=False)
    if left:
        assert proc_dry.returncode != 0
        out = proc_dry.stdout + proc_dry.stderr
        assert "incomplete" in out and all(f in out for f in left), out
    else:
        assert proc_dry.returncode == 0, proc_dry.stdout + proc_dry.stderr
    temporaries = [p for p in (work / "results").rglob(".*") if p.is_file()]
    for tmp in temporaries:  # a job killed mid-write leaves only its temporary name behind
        assert any(tmp.name.startswith(f".{Path(f).name}.") for f in incomplete), tmp

    # 3. Resume to the end. A killed Snakemake leaves its lock behind: a plain rerun refuses
    #    to start until `--unlock` removes it.
    locked = run_snakemake(work, "--rerun-incomplete", *SMALL_TARGETS, check=False)
    assert locked.returncode != 0 and "LockException" in locked.stdout + locked.stderr
    run_snakemake(work, "--unlock")
    run_snakemake(work, "--rerun-incomplete", *SMALL_TARGETS)
    after_resume = snapshot(work)
    assert incomplete_outputs(work) == set()
    for f in incomplete:
        assert f in after_resume, f"{f} was not regenerated"
        if f in after_kill:
            assert after_resume[f] != after_kill[f], f"{f} was marked incomplete but kept"
    # What had finished before the kill is reused, not redone.
    redone = [rel for rel in complete if after_resume[rel] != after_kill[rel]]
    assert not redone, redone
    assert compare_outputs(ref, work) > 50
    print(
        f"killed with {len(incomplete)} outputs marked incomplete ({sorted(incomplete)}), "
        f"{len(left)} of them on disk ({left}), {len(complete)} complete outputs, "
        f"{len(temporaries)} temporaries left"
    )


def _mkdir(path: Path) -> Path:
    path.mkdir()
    return path
