"""Benchmark of the adaptation kernel: against its previous version, the numpy reference,
and the rate distribution.

Run: .venv/bin/python benchmarks/bench_adaptation.py [--pairs 1000] [--ref-pairs 40]
Plans a small library (PRM*, fixed vertex count, so the benchmark is repeatable), draws
problems, and reports, on the same pairs in one run:

* the current kernel against the previous one (``kernel_before.py``): trials/s and ns per
  configuration check on one thread (CPU time of the calling thread, so other load on the
  machine matters less), the best of ``--repeats``, and whether every trial's outcome,
  rounds and checks are identical;
* the kernel against the numpy reference (identical rates);
* the distribution of failure rates over colliding pairs and the calibration diagnostics.

``--links N`` (N != 4) runs the same on the n-link arm (``Arm.with_links(N)``, problems with
``--clutter``): instead of the comparison with the previous 4-link kernel it reports the
n-link kernel's trials/s and ns per check on one thread (``kernel_n``).
"""

from __future__ import annotations

import argparse
import json
import time

import kernel_before
import numba
import numpy as np

from primsel.motion.adaptation import (
    AdaptParams,
    adaptation_diagnostics,
    failure_rates,
    kernel,
    kernel_n,
)
from primsel.motion.adaptation.driver import pack_pairs
from primsel.motion.adaptation.packing import TrialOutcomes, Trials, TrialSettings
from primsel.motion.adaptation.reference import failure_rates_reference
from primsel.motion.arm import DEFAULT_ARM, Arm
from primsel.motion.planning import plan
from primsel.motion.problems import ProblemSampler
from primsel.motion.rng import seed_key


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


def compare_kernels(paths, problems, prob, prim, n_trials, params, repeats):
    """Run the colliding pairs' trials with both kernels on one thread; print the ratio."""
    lengths = DEFAULT_ARM.lengths
    tables, packed, pairs = pack_pairs(paths, problems, prob, prim, lengths, params.resolution)
    n = prob.size
    free, bad, checks = np.zeros(n, bool), np.zeros(n, bool), np.zeros(n, np.int64)
    kernel.pairs_initially_free(
        pairs, packed, tables, lengths, params.resolution, free, bad, checks
    )
    cp = np.flatnonzero(~free & ~bad)
    trials = Trials(np.repeat(cp, n_trials), np.tile(np.arange(n_trials), cp.size))
    settings = TrialSettings.build(params, DEFAULT_ARM.joint_limit)
    key = seed_key(0, "bench")
    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    best, outcomes = {}, {}
    for name, mod in (("before", kernel_before), ("current", kernel)):
        warm = Trials(trials.pair[:4], trials.trial[:4])
        mod.run_trials(warm, pairs, packed, tables, lengths, key, settings, TrialOutcomes.empty(4))
        best[name] = np.inf
    for _ in range(repeats):  # interleaved, so both see the same machine load
        for name, mod in (("before", kernel_before), ("current", kernel)):
            out = TrialOutcomes.empty(trials.pair.size)
            t = time.thread_time()
            mod.run_trials(trials, pairs, packed, tables, lengths, key, settings, out)
            best[name] = min(best[name], time.thread_time() - t)
            outcomes[name] = out
    numba.set_num_threads(threads)
    n_checks = int(outcomes["current"].checks.sum())
    print(
        f"\n== kernels, {cp.size} colliding pairs x {n_trials} trials, "
        f"max_rounds={params.max_rounds}, 1 thread, best of {repeats} =="
    )
    for name in best:
        print(
            f"{name:8s} {trials.pair.size / best[name]:9.0f} trials/s  "
            f"{1e9 * best[name] / n_checks:6.1f} ns per configuration check"
        )
    fields = ("success", "rounds", "checks", "cap_hit", "max_length_ratio")
    same = all(
        np.array_equal(getattr(outcomes["before"], f), getattr(outcomes["current"], f))
        for f in fields
    )
    ok = outcomes["current"].success
    print(
        f"successful trials {int(ok.sum())}, of which not certified over the whole motion "
        f"{int((ok & ~outcomes['current'].certified).sum())}"
    )
    print(
        f"speedup {best['before'] / best['current']:.2f}x; identical outcomes, rounds and "
        f"checks: {same}"
    )


def time_kernel_n(paths, problems, prob, prim, n_trials, params, repeats, arm):
    """Run the colliding pairs' trials with the n-link kernel on one thread; print its speed."""
    lengths = arm.lengths
    tables, packed, pairs = pack_pairs(paths, problems, prob, prim, lengths, params.resolution)
    n = prob.size
    free, bad, checks = np.zeros(n, bool), np.zeros(n, bool), np.zeros(n, np.int64)
    kernel_n.pairs_initially_free_n(
        pairs, packed, tables, lengths, params.resolution, free, bad, checks
    )
    cp = np.flatnonzero(~free & ~bad)
    trials = Trials(np.repeat(cp, n_trials), np.tile(np.arange(n_trials), cp.size))
    settings = TrialSettings.build(params, arm.joint_limit)
    key = seed_key(0, "bench")
    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    warm = Trials(trials.pair[:4], trials.trial[:4])
    kernel_n.run_trials_n(
        warm, pairs, packed, tables, lengths, key, settings, TrialOutcomes.empty(4)
    )
    best = np.inf
    for _ in range(repeats):
        out = TrialOutcomes.empty(trials.pair.size)
        t = time.thread_time()
        kernel_n.run_trials_n(trials, pairs, packed, tables, lengths, key, settings, out)
        best = min(best, time.thread_time() - t)
    numba.set_num_threads(threads)
    n_checks = int(out.checks.sum())
    print(
        f"\n== {arm.n_links}-link kernel, {n} pairs ({cp.size} colliding) x {n_trials} trials, "
        f"max_rounds={params.max_rounds}, 1 thread, best of {repeats} =="
    )
    print(
        f"kernel_n {trials.pair.size / best:9.0f} trials/s  "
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
    args = ap.parse_args()
    params = AdaptParams(max_rounds=args.max_rounds)
    arm = DEFAULT_ARM if args.links == 4 else Arm.with_links(args.links)

    t = time.perf_counter()
    paths = library(args.primitives, arm=arm, clutter=args.clutter)
    sampler = ProblemSampler(arm=arm, clutter=args.clutter)
    problems = sampler.sample_many(0, "bench-problems", range(args.problems))
    print(f"library of {len(paths)} primitives planned in {time.perf_counter() - t:.1f} s")
    g = np.random.default_rng(0)
    prob = g.integers(0, len(problems), args.pairs)
    prim = g.integers(0, len(paths), args.pairs)

    failure_rates(
        paths, problems, prob[:4], prim[:4], n_trials=2, params=params, arm=arm
    )  # compile
    kp = slice(0, args.kernel_pairs)
    for rounds in sorted({25, params.max_rounds}):
        if arm.n_links != 4:
            time_kernel_n(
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
        compare_kernels(
            paths,
            problems,
            prob[kp],
            prim[kp],
            args.trials,
            AdaptParams(max_rounds=rounds),
            args.repeats,
        )
    ref = slice(0, args.ref_pairs)
    r_k, s_k = failure_rates(
        paths, problems, prob[ref], prim[ref], n_trials=args.trials, params=params, arm=arm
    )
    r_r, s_r = failure_rates_reference(
        paths, problems, prob[ref], prim[ref], n_trials=args.trials, params=params, arm=arm
    )
    col = s_k["colliding"]
    print(
        f"\n== same {args.ref_pairs} pairs ({col.sum()} colliding) x {args.trials} trials, "
        f"max_rounds={params.max_rounds} =="
    )
    print(
        f"numba kernel ({s_k['n_threads']} threads): {s_k['trials_per_s']:9.0f} trials/s, "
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

    r, s = failure_rates(paths, problems, prob, prim, n_trials=args.trials, params=params, arm=arm)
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
        arm=arm,
    )
    d["histogram"].pop("rates")
    print("\n== diagnostics (500 pairs) ==")
    print(json.dumps({k: d[k] for k in ("cap", "budget", "histogram")}, indent=1))
    print(f"\nnumba threads: {numba.get_num_threads()}")


if __name__ == "__main__":
    main()
