"""Time one source tree's trial loop on saved pairs: the worker of ``bench_adaptation.py``.

Run by ``bench_adaptation.py --against REV`` as a subprocess whose ``PYTHONPATH`` is a source
tree's ``src`` (the working tree's, or a git revision's checked out in a temporary
worktree), so the two versions run the same pairs in one benchmark run:

    python adaptation_harness.py pairs.npz out.npz

``pairs.npz`` holds the paths, the problems' discs, the pairs, the trials and the
parameters. The worker compiles the loop (untimed), runs it ``repeats`` times on one thread
and writes every trial's outcome, rounds and checks and its best CPU time (the calling
thread's, so other load on the machine matters less). It calls whichever entry point the
tree has: the one trial loop (``primsel.motion.adaptation.loop``, a robot as its first
argument) or, in revisions before it, the 4-link kernel (``primsel.motion.adaptation.kernel``).
"""

from __future__ import annotations

import importlib.util
import sys
import time

import numba
import numpy as np

import primsel
from primsel.motion.adaptation.driver import pack_pairs
from primsel.motion.adaptation.packing import TrialOutcomes, Trials, TrialSettings
from primsel.motion.adaptation.params import AdaptParams
from primsel.motion.arm import DEFAULT_ARM
from primsel.motion.problems import Problem
from primsel.motion.rng import seed_key


def _runner(d, paths, problems, params):
    """``run(out)``: the tree's trial loop on the saved trials."""
    prob, prim = d["prob"], d["prim"]
    trials = Trials(d["trial_pair"], d["trial_index"])
    key = seed_key(0, "bench")
    if importlib.util.find_spec("primsel.motion.adaptation.loop") is not None:
        from primsel.motion.adaptation import loop
        from primsel.motion.adaptation.arm_robot import arm_robot

        robot = arm_robot(DEFAULT_ARM, four_link_batch=bool(d["four_link_batch"]))
        scenes, packed, pairs = pack_pairs(paths, problems, prob, prim, robot, params.resolution)
        settings = TrialSettings.build(params, robot.lower, robot.upper)

        def run(out):
            loop.run_trials(robot.kernel, trials, pairs, packed, scenes, key, settings, out)

        return run
    from primsel.motion.adaptation import kernel

    lengths = DEFAULT_ARM.lengths
    tables, packed, pairs = pack_pairs(paths, problems, prob, prim, lengths, params.resolution)
    settings = TrialSettings.build(params, DEFAULT_ARM.joint_limit)

    def run(out):
        kernel.run_trials(trials, pairs, packed, tables, lengths, key, settings, out)

    return run


def main(pairs_file: str, out_file: str) -> None:
    d = np.load(pairs_file)
    offsets = d["path_offsets"]
    paths = [d["path_points"][offsets[i] : offsets[i + 1]] for i in range(offsets.size - 1)]
    c_off = d["disc_offsets"]
    problems = [
        Problem(d["centres"][c_off[i] : c_off[i + 1]], d["radii"][c_off[i] : c_off[i + 1]])
        for i in range(c_off.size - 1)
    ]
    params = AdaptParams(max_rounds=int(d["max_rounds"]))
    run = _runner(d, paths, problems, params)
    n_items = d["trial_pair"].size
    numba.set_num_threads(1)
    run(TrialOutcomes.empty(n_items))  # compile (or load the cache), untimed
    best = np.inf
    for _ in range(int(d["repeats"])):
        out = TrialOutcomes.empty(n_items)
        t = time.thread_time()
        run(out)
        best = min(best, time.thread_time() - t)
    np.savez(out_file, seconds=best, package=primsel.__file__, **out._asdict())


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
