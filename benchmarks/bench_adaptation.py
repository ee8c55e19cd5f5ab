"""Benchmark of the trial loop: against a previous revision, the numpy reference, and the
rate distribution.

Run: .venv/bin/python benchmarks/bench_adaptation.py [--against REV] [--pairs 1000]
Plans a small library (PRM*, fixed vertex count, so the benchmark is repeatable), draws
problems, and reports, on the same pairs in one run:

* the working tree's loop against revision ``--against`` (a git revision, checked out in a
  temporary worktree; default the last revision before the one trial loop): both run the
  same colliding pairs in alternating subprocesses (``adaptation_harness.py``), on one
  thread, timed by the CPU time of that thread, best of ``--repeats`` each; printed: trials/s,
  ns per configuration check, their ratio, and whether every trial's outcome, rounds and
  checks are identical. The working tree runs with the 4-link arm's batch check and with the
  n-link one (the robot :class:`PlanarArmKernel`), the number that decides whether the 4-link
  check earns its place;
* the loop against the numpy reference (identical rates);
* the distribution of failure rates over colliding pairs and the calibration diagnostics.

``--links N`` (N != 4) runs the same on the n-link arm (``Arm.with_links(N)``, problems with
``--clutter``): instead of the comparison with a revision it reports the loop's trials/s and
ns per check on one thread.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numba
import numpy as np

from primsel.motion.adaptation import AdaptParams, adaptation_diagnostics, failure_rates, loop
from primsel.motion.adaptation.arm_robot import arm_robot
from primsel.motion.adaptation.driver import pack_pairs
from primsel.motion.adaptation.packing import TrialOutcomes, Trials, TrialSettings
from primsel.motion.adaptation.reference import failure_rates_reference
from primsel.motion.arm import DEFAULT_ARM, Arm
from primsel.motion.planar_arm import ProblemSampler
from primsel.motion.planning import plan
from primsel.motion.rng import seed_key

#: The last revision before the one trial loop (the 4-link and n-link kernels apart).
BEFORE_ONE_LOOP = "1f86f1d"

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
HARNESS = HERE / "adaptation_harness.py"
FIELDS = ("success", "rounds", "checks", "cap_hit", "max_length_ratio", "certified")


def library(n_primitives: int, seed: int = 0, arm: Arm = DEFAULT_ARM, clutter: float = 0.0):
    sampler = ProblemSampler(arm=arm, clutter=clutter)
    paths, pid = [], 0
    while len(paths) < n_primitives:
        r = plan(
            sampler.sample(seed, "bench-library", pid),
            arm,
            seed=pid,
            termination="vertices",
            n_vertices=1500,
        )
        pid += 1
        if r.solved:
            paths.append(r.path)
    return paths


def colliding_trials(paths, problems, prob, prim, n_trials, params, robot):
    """The trials of the pairs whose path collides at the first check."""
    scenes, packed, pairs = pack_pairs(paths, problems, prob, prim, robot, params.resolution)
    n = prob.size
    free, bad, checks = np.zeros(n, bool), np.zeros(n, bool), np.zeros(n, np.int64)
    loop.pairs_initially_free(
        robot.kernel, pairs, packed, scenes, params.resolution, free, bad, checks
    )
    cp = np.flatnonzero(~free & ~bad)
    return cp, Trials(np.repeat(cp, n_trials), np.tile(np.arange(n_trials), cp.size))


def _save_pairs(path, paths, problems, prob, prim, trials, params, repeats, four_link_batch):
    np.savez(
        path,
        path_points=np.concatenate(paths),
        path_offsets=np.concatenate([[0], np.cumsum([p.shape[0] for p in paths])]),
        centres=np.concatenate([p.centres for p in problems]),
        radii=np.concatenate([p.radii for p in problems]),
        disc_offsets=np.concatenate([[0], np.cumsum([p.n_obstacles for p in problems])]),
        prob=prob,
        prim=prim,
        trial_pair=trials.pair,
        trial_index=trials.trial,
        max_rounds=params.max_rounds,
        repeats=repeats,
        four_link_batch=four_link_batch,
    )


def _harness(src: Path, pairs_file: Path, out_file: Path) -> dict:
    subprocess.run(
        [sys.executable, str(HARNESS), str(pairs_file), str(out_file)],
        check=True,
        env={"PYTHONPATH": str(src), "PATH": "/usr/bin:/bin", "NUMBA_NUM_THREADS": "1"},
    )
    with np.load(out_file) as d:
        out = {k: d[k] for k in d.files}
    if not str(out["package"]).startswith(str(src)):  # the tree asked for, not the installed one
        raise RuntimeError(f"the harness imported {out['package']}, not the package in {src}")
    return out


def compare_with_revision(paths, problems, prob, prim, n_trials, params, repeats, against):
    """The working tree's loop against revision ``against`` on the same trials; print both."""
    cp, trials = colliding_trials(paths, problems, prob, prim, n_trials, params, arm_robot())
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        old_tree = tmp / "before"
        subprocess.run(
            ["git", "-C", str(REPO), "worktree", "add", "--detach", str(old_tree), against],
            check=True,
            capture_output=True,
        )
        try:
            runs = {"before": (old_tree / "src", True), "current": (REPO / "src", True)}
            runs["current, n-link batch"] = (REPO / "src", False)
            best, outcomes = {name: np.inf for name in runs}, {}
            for four in (True, False):
                _save_pairs(
                    tmp / f"pairs{int(four)}.npz",
                    paths,
                    problems,
                    prob,
                    prim,
                    trials,
                    params,
                    repeats,
                    four,
                )
            for _ in range(2):  # alternating, so every version sees the same machine load
                for name, (src, four) in runs.items():
                    r = _harness(src, tmp / f"pairs{int(four)}.npz", tmp / "out.npz")
                    best[name] = min(best[name], float(r["seconds"]))
                    outcomes[name] = r
        finally:
            subprocess.run(
                ["git", "-C", str(REPO), "worktree", "remove", "--force", str(old_tree)],
                check=True,
                capture_output=True,
            )
    n_checks = int(outcomes["current"]["checks"].sum())
    print(
        f"\n== trial loop against {against}, {cp.size} colliding pairs x {n_trials} trials, "
        f"max_rounds={params.max_rounds}, 1 thread, best of {2 * repeats} =="
    )
    for name in best:
        print(
            f"{name:22s} {trials.pair.size / best[name]:9.0f} trials/s  "
            f"{1e9 * best[name] / n_checks:6.1f} ns per configuration check  "
            f"time ratio to before {best[name] / best['before']:.3f}"
        )
    for name in runs:
        if name != "before":
            same = all(np.array_equal(outcomes["before"][f], outcomes[name][f]) for f in FIELDS)
            print(f"{name}: identical outcomes, rounds, checks and certificates: {same}")
    ok = outcomes["current"]["success"]
    print(
        f"successful trials {int(ok.sum())}, of which not certified over the whole motion "
        f"{int((ok & ~outcomes['current']['certified']).sum())}"
    )


def time_loop(paths, problems, prob, prim, n_trials, params, repeats, arm):
    """Run the colliding pairs' trials of an n-link arm on one thread; print the loop's speed."""
    robot = arm_robot(arm)
    cp, trials = colliding_trials(paths, problems, prob, prim, n_trials, params, robot)
    scenes, packed, pairs = pack_pairs(paths, problems, prob, prim, robot, params.resolution)
    settings = TrialSettings.build(params, robot.lower, robot.upper)
    key = seed_key(0, "bench")
    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    warm = Trials(trials.pair[:4], trials.trial[:4])
    loop.run_trials(
        robot.kernel, warm, pairs, packed, scenes, key, settings, TrialOutcomes.empty(4)
    )
    best = np.inf
    for _ in range(repeats):
        out = TrialOutcomes.empty(trials.pair.size)
        t = time.thread_time()
        loop.run_trials(robot.kernel, trials, pairs, packed, scenes, key, settings, out)
        best = min(best, time.thread_time() - t)
    numba.set_num_threads(threads)
    n_checks = int(out.checks.sum())
    print(
        f"\n== {arm.n_links}-link arm, {prob.size} pairs ({cp.size} colliding) x {n_trials} "
        f"trials, max_rounds={params.max_rounds}, 1 thread, best of {repeats} =="
    )
    print(
        f"loop {trials.pair.size / best:9.0f} trials/s  "
        f"{1e9 * best / n_checks:6.1f} ns per configuration check, "
        f"{n_checks / max(trials.pair.size, 1):.0f} checks/trial, "
        f"success {out.success.mean():.1%}"
    )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--primitives", type=int, default=20)
    ap.add_argument("--problems", type=int, default=100)
    ap.add_argument("--pairs", type=int, default=1000)
    ap.add_argument("--ref-pairs", type=int, default=40)
    ap.add_argument("--trials", type=int, default=100)
    ap.add_argument("--max-rounds", type=int, default=AdaptParams().max_rounds)
    ap.add_argument("--kernel-pairs", type=int, default=300)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--links", type=int, default=4, help="the arm's links (Arm.with_links)")
    ap.add_argument("--clutter", type=float, default=0.0, help="problems' clutter")
    ap.add_argument(
        "--against", default=BEFORE_ONE_LOOP, help="the git revision to compare the loop with"
    )
    args = ap.parse_args()
    params = AdaptParams(max_rounds=args.max_rounds)
    arm = DEFAULT_ARM if args.links == 4 else Arm.with_links(args.links)
    robot = arm_robot(arm)

    t = time.perf_counter()
    paths = library(args.primitives, arm=arm, clutter=args.clutter)
    sampler = ProblemSampler(arm=arm, clutter=args.clutter)
    problems = sampler.sample_many(0, "bench-problems", range(args.problems))
    print(f"library of {len(paths)} primitives planned in {time.perf_counter() - t:.1f} s")
    g = np.random.default_rng(0)
    prob = g.integers(0, len(problems), args.pairs)
    prim = g.integers(0, len(paths), args.pairs)

    failure_rates(
        paths, problems, prob[:4], prim[:4], n_trials=2, params=params, robot=robot
    )  # compile
    kp = slice(0, args.kernel_pairs)
    for rounds in sorted({25, params.max_rounds}):
        if arm.n_links != 4:
            time_loop(
                paths,
                problems,
                prob[kp],
                prim[kp],
                args.trials,
                AdaptParams(max_rounds=rounds),
                args.repeats,
                arm,
            )
            continue
        compare_with_revision(
            paths,
            problems,
            prob[kp],
            prim[kp],
            args.trials,
            AdaptParams(max_rounds=rounds),
            args.repeats,
            args.against,
        )
    ref = slice(0, args.ref_pairs)
    r_k, s_k = failure_rates(
        paths, problems, prob[ref], prim[ref], n_trials=args.trials, params=params, robot=robot
    )
    r_r, s_r = failure_rates_reference(
        paths, problems, prob[ref], prim[ref], n_trials=args.trials, params=params, robot=robot
    )
    col = s_k["colliding"]
    print(
        f"\n== same {args.ref_pairs} pairs ({col.sum()} colliding) x {args.trials} trials, "
        f"max_rounds={params.max_rounds} =="
    )
    print(
        f"numba loop ({s_k['n_threads']} threads): {s_k['trials_per_s']:9.0f} trials/s, "
        f"{s_k['mean_checks'][col].mean():.0f} checks/trial"
    )
    print(
        f"numpy reference (1 thread):  {s_r['trials_per_s']:9.1f} trials/s, "
        f"{s_r['mean_checks'][col].mean():.0f} checks/trial"
    )
    print(
        f"speedup {s_k['trials_per_s'] / s_r['trials_per_s']:.0f}x; identical rates: "
        f"{np.array_equal(r_k, r_r)}"
    )

    r, s = failure_rates(
        paths, problems, prob, prim, n_trials=args.trials, params=params, robot=robot
    )
    c = s["colliding"]
    rc = r[c]
    print(f"\n== {args.pairs} pairs x {args.trials} trials ==")
    print(
        f"colliding {c.mean():.1%}; {s['trials']} trials in {s['trial_seconds']:.1f} s = "
        f"{s['trials_per_s']:.0f} trials/s, {s['checks'] / s['trial_seconds'] / 1e6:.1f} "
        f"M checks/s, {s['mean_checks'][c].mean():.0f} checks/trial, "
        f"{s['mean_rounds'][c].mean():.1f} rounds/trial"
    )
    hist, edges = np.histogram(rc, bins=np.linspace(0, 1, 11))
    print("failure rate histogram over colliding pairs:")
    for h, a, b in zip(hist, edges[:-1], edges[1:], strict=True):
        print(f"  [{a:.1f}, {b:.1f}{']' if b == 1 else ')'} {h:5d} {'#' * int(60 * h / len(rc))}")
    print(
        f"rate 0: {np.mean(rc == 0):.1%}, strictly between: {np.mean((rc > 0) & (rc < 1)):.1%}"
        f", 1: {np.mean(rc == 1):.1%}; mean over colliding {rc.mean():.3f}, over all "
        f"{r.mean():.3f}; cap hits {s['cap_hits'].sum()}"
    )

    d = adaptation_diagnostics(
        paths,
        problems,
        prob[:500],
        prim[:500],
        n_trials=args.trials,
        params=params,
        budgets=(10, 25, 50, 100, 200),
        robot=robot,
    )
    d["histogram"].pop("rates")
    print("\n== diagnostics (500 pairs) ==")
    print(json.dumps({k: d[k] for k in ("cap", "budget", "histogram")}, indent=1))
    print(f"\nnumba threads: {numba.get_num_threads()}")


if __name__ == "__main__":
    main()
