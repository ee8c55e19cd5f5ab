"""The Snakemake process's own CPU share during a run (its jobs excluded).

    python benchmarks/engine_cpu.py OUT.json -- snakemake --cores 2

Runs the command and samples the process's own user and system time from
``/proc/<pid>/stat`` five times a second until it exits (Linux only); children are not counted,
so what is left is the scheduler's work, taken from the jobs on a machine with as many
cores as jobs. Writes the command, its exit code, wall seconds, own CPU seconds and their
ratio (the share of one core) to OUT.json.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import time
from pathlib import Path


def own_cpu_seconds(pid: int) -> float | None:
    """User plus system time of process ``pid`` alone, or None once it has gone."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except (FileNotFoundError, ProcessLookupError):
        return None
    # fields after the command name (which may hold spaces) start at field 3
    fields = stat[stat.rindex(")") + 2 :].split()
    utime, stime = int(fields[11]), int(fields[12])
    return (utime + stime) / os.sysconf("SC_CLK_TCK")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path, help="where to write the JSON record")
    parser.add_argument("command", nargs=argparse.REMAINDER, help="-- then the command")
    args = parser.parse_args()
    command = args.command[1:] if args.command[:1] == ["--"] else args.command
    if not command:
        parser.error("give the command after --")
    start = time.monotonic()
    proc = subprocess.Popen(command)
    last = 0.0
    while proc.poll() is None:
        seen = own_cpu_seconds(proc.pid)
        if seen is not None:
            last = seen
        time.sleep(0.2)
    wall = time.monotonic() - start
    record = {
        "command": command,
        "returncode": proc.returncode,
        "wall_s": wall,
        "own_cpu_s": last,
        "share_of_core": last / wall,
    }
    args.out.write_text(json.dumps(record, indent=1) + "\n")
    print(json.dumps(record))


if __name__ == "__main__":
    main()
