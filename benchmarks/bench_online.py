"""Measured online pipeline (docs/online.md): select -> adapt once -> PRM* fallback, per problem.

Default (self-contained, ~1-2 min): a library of ``--library`` primitives planned here with
PRM* to a fixed roadmap size (``termination="vertices"``), ``--problems`` new problems from
the study's sampler, and the selectors that need no training data: random, Euclidean on the
problem features, Lightning (10 random candidates, fewest invalid states), the full scan,
and the oracle (argmin of the failure rates measured here over 100 trials, a bound no
selector beats in expectation).  With ``--data results/motion/data/KEY/data.npz`` (KEY: the
main study's data folder, named in results/motion/settings.md) the study's
library and test problems are used instead, with every learner saved beside it
(``<dir>/<learner>/model.npz``).

Compared with planning from scratch on the same problems: PRM* for ``--plan-time`` s (the
paper's baseline, 1 s) and RRTConnect to the first solution (capped at ``--rrt-cap`` s).
``--rrt-fallback`` adds every selector with RRTConnect as the fallback (``name+rrtc``).

Usage::

    .venv/bin/python benchmarks/bench_online.py [--library 20] [--problems 20] [--plan-time 1]
    .venv/bin/python benchmarks/bench_online.py --data results/motion/data/KEY/data.npz

Prints, per method: success, fallback rate, median / mean seconds per problem of selection,
adaptation and fallback, total time (median, mean, p10-p90), speedup (ratio of mean times)
over PRM* and over RRTConnect, median path-length ratio against PRM* (problems both solved),
and the paper's formula with nominal and with measured times beside the measurement.
"""

from __future__ import annotations

import argparse
import logging
import time
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

from primsel.motion.adaptation import DEFAULT_PARAMS, failure_rates
from primsel.motion.arm import DEFAULT_ARM
from primsel.motion.features import features
from primsel.motion.planar_arm import PlanarArmDomain, ProblemSampler
from primsel.motion.planning import plan
from primsel.motion.problem_files import unpack_paths, unpack_problems
from primsel.online.pipeline import run_online, run_planner_baseline
from primsel.online.stats import summarize
from primsel.seeding import rng
from primsel.selection import EuclideanSelector, load_learner
from primsel.selection.collision_count import FullScanSelector, LightningSelector


def planned_library(n: int, n_vertices: int, seed: int):
    """The first ``n`` solved problems of a library pool, planned to ``n_vertices``."""
    sampler = ProblemSampler()
    paths, probs, pid = [], [], 0
    while len(paths) < n:
        p = sampler.sample(seed, "bench-online-library", pid)
        r = plan(p, DEFAULT_ARM, seed=pid, termination="vertices", n_vertices=n_vertices)
        pid += 1
        if r.solved:
            paths.append(r.path)
            probs.append(p)
    return paths, probs


def synthetic_case(args):
    t0 = time.perf_counter()
    paths, lib_problems = planned_library(args.library, args.vertices, args.seed)
    print(f"library: {len(paths)} paths planned in {time.perf_counter() - t0:.1f} s")
    problems = ProblemSampler().sample_many(args.seed, "bench-online-test", range(args.problems))
    X = features(problems)
    P = features(lib_problems)
    t0 = time.perf_counter()
    n, k = len(problems), len(paths)
    ii, jj = np.divmod(np.arange(n * k), k)
    rates, _ = failure_rates(paths, problems, ii, jj, n_trials=100, seed=args.seed, stream="bench")
    cost = rates.reshape(n, k)
    print(f"failure rates of {n} x {k} pairs (100 trials) in {time.perf_counter() - t0:.1f} s")
    eucl = EuclideanSelector().fit(P, X, cost)  # the Euclidean metric ignores the costs
    g = rng(args.seed, "bench-online-random")
    random_pick = g.integers(0, k, size=n)
    oracle = np.argmin(cost, axis=1)
    selectors = {
        "random": lambda i: int(random_pick[i]),
        "euclidean": eucl,
        "lightning": LightningSelector(n_candidates=min(10, k), random_state=args.seed),
        "fullscan": FullScanSelector(),
        "oracle": lambda i: int(oracle[i]),
    }
    return paths, problems, np.arange(n), X, cost, selectors


def data_case(args):
    path = Path(args.data)
    with np.load(path) as z:
        d = {key: z[key] for key in z.files}
    pk = "primitive_path_points" if "primitive_path_points" in d else "path_points"
    ok = "primitive_path_offsets" if "primitive_path_offsets" in d else "path_offsets"
    paths = unpack_paths(d[pk], d[ok])
    n = min(args.problems, d["test_X"].shape[0])
    problems = unpack_problems(d["test_centres"][:n], d["test_radii"][:n], d["test_counts"][:n])
    X, cost = d["test_X"][:n], d["test_cost"][:n]
    selectors = {}
    for model in sorted(path.parent.glob("*/model.npz")):
        selectors[model.parent.name] = load_learner(model)
    selectors["lightning"] = LightningSelector(n_candidates=10, random_state=args.seed)
    selectors["fullscan"] = FullScanSelector()
    oracle = np.argmin(cost, axis=1)
    selectors["oracle"] = lambda i: int(oracle[i])
    print(f"data: {len(paths)} primitives, {n} test problems, {len(selectors)} selectors")
    return paths, problems, np.arange(n), X, cost, selectors


def q(a, p):
    return float(np.quantile(a, p))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--library", type=int, default=20)
    ap.add_argument("--vertices", type=int, default=300)
    ap.add_argument("--problems", type=int, default=20)
    ap.add_argument("--plan-time", type=float, default=1.0)
    ap.add_argument("--rrt-cap", type=float, default=10.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument(
        "--rrt-fallback",
        action="store_true",
        help="also run every selector with RRTConnect (cap --plan-time) as the fallback",
    )
    ap.add_argument("--data", default=None, help="a motion data.npz (learners beside it)")
    args = ap.parse_args()
    logging.basicConfig(level=logging.WARNING)

    with threadpool_limits(1):
        paths, problems, ids, X, cost, selectors = (
            data_case(args) if args.data else synthetic_case(args)
        )
        domain = PlanarArmDomain.for_arm(DEFAULT_ARM)
        runs = {}
        t0 = time.perf_counter()
        runs["prmstar"] = run_planner_baseline(
            problems, domain, "prmstar", args.plan_time, args.seed, problem_ids=ids
        )
        runs["rrtconnect"] = run_planner_baseline(
            problems, domain, "rrtconnect", args.rrt_cap, args.seed, problem_ids=ids
        )
        print(f"baselines planned in {time.perf_counter() - t0:.1f} s")
        fallbacks = [("", "prmstar")] + ([("+rrtc", "rrtconnect")] if args.rrt_fallback else [])
        for suffix, fallback in fallbacks:
            for name, sel in selectors.items():
                runs[name + suffix] = run_online(
                    sel,
                    problems,
                    ids,
                    X,
                    paths,
                    domain,
                    adapt_params=DEFAULT_PARAMS,
                    plan_time_s=args.plan_time,
                    seed=args.seed,
                    fallback=fallback,
                )

    rows = {r["method"]: r for r in summarize(runs, "prmstar")}
    t_prm = runs["prmstar"]["total_s"].mean()
    t_rrt = runs["rrtconnect"]["total_s"].mean()
    print(
        f"\n{len(problems)} problems, {len(paths)} primitives; PRM* {args.plan_time} s: "
        f"success {runs['prmstar']['success'].mean():.2f}, mean {t_prm:.3f} s; RRTConnect: "
        f"success {runs['rrtconnect']['success'].mean():.2f}, mean {t_rrt * 1e3:.2f} ms "
        f"(median {np.median(runs['rrtconnect']['total_s']) * 1e3:.2f} ms, "
        f"max {runs['rrtconnect']['total_s'].max() * 1e3:.1f} ms)"
    )
    hdr = (
        f"{'method':<16}{'succ':>5}{'fb':>6}{'loss':>6}{'sel us':>15}{'adapt ms':>15}"
        f"{'fallback s':>12}{'total s med/mean [p10,p90]':>30}{'x PRM*':>8}{'x RRTC':>8}"
        f"{'len/PRM*':>9}{'formula nom/meas':>18}"
    )
    print(hdr)
    for name, r in runs.items():
        row = rows[name]
        t = r["total_s"]
        line = f"{name:<16}{row['success_rate']:>5.2f}"
        if "select_s" in r:
            f = r["fallback_ran"].mean()
            loss = cost[np.arange(len(problems)), r["selected"]].mean()
            sel = f"{np.median(r['select_s']) * 1e6:.0f}/{r['select_s'].mean() * 1e6:.0f}"
            ada = f"{np.median(r['adapt_s']) * 1e3:.2f}/{r['adapt_s'].mean() * 1e3:.2f}"
            fb = r["fallback_s"][r["fallback_ran"]]
            fbs = f"{fb.mean():.3f}" if fb.size else "-"
            nominal = (1 - f) * 0.1 + f * 1.0
            t_fb = t_prm if not name.endswith("+rrtc") else t_rrt
            measured = r["adapt_s"].mean() + f * t_fb
            form = f"{nominal:.3f}/{measured:.3f}"
            line += f"{f:>6.2f}{loss:>6.2f}{sel:>15}{ada:>15}{fbs:>12}"
        else:
            form = ""
            line += f"{'':>6}{'':>6}{'':>15}{'':>15}{'':>12}"
        tot = f"{np.median(t):.3f}/{t.mean():.3f} [{q(t, 0.1):.3f},{q(t, 0.9):.3f}]"
        line += (
            f"{tot:>30}{t_prm / t.mean():>8.2f}{t_rrt / t.mean():>8.3f}"
            f"{row['path_ratio_median']:>9.2f}{form:>18}"
        )
        print(line)
    print(
        "\nsel us: selection median/mean (us); adapt ms: one adaptation attempt median/mean; "
        "fallback s: mean PRM* wall time when it ran;\nx PRM* / x RRTC: ratio of mean times "
        "(speedup); len/PRM*: median path-length ratio on problems both solved; formula: "
        "paper's (1-f) 0.1 + f 1 with the measured\nfallback rate f (nom) and t_adapt + f "
        "t_PRM* with measured times (meas), to set beside 'total mean'; loss: mean failure "
        "rate of the selected primitives."
    )
    solved = runs["prmstar"]["success"]
    if not solved.all():
        t_rrt_s = runs["rrtconnect"]["total_s"][solved].mean()
        print(
            f"\non the {int(solved.sum())} problems PRM* solved (each method pays its own "
            f"give-up time on the others): PRM* mean {t_prm_s(runs, solved):.3f} s, "
            f"RRTConnect mean {t_rrt_s * 1e3:.2f} ms"
        )
        for row in summarize(runs, "prmstar", subset=solved):
            t = row["mean_s"]
            print(
                f"{row['method']:<16} mean {t:.3f} s  median {row['median_s']:.4f} s  "
                f"x PRM* {row['speedup_vs_prmstar']:.2f}  x RRTC {t_rrt_s / t:.3f}"
            )


def t_prm_s(runs, mask) -> float:
    return float(runs["prmstar"]["total_s"][mask].mean())


if __name__ == "__main__":
    main()
