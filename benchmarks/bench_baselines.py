"""Fit and per-query selection time of the baselines beside Table III (NCA, full scan, Lightning).

Shapes (generated here, independent of the workflow):

* NCA: the motion-study shape, k = 100 primitives, n = 500 training points, d = 100 features
  (10 informative + 90 noise dimensions), 20 random edges per point, as in
  ``bench_learners.py``; selection on 500 test points, as a batch and one query at a time;
* collision counting: a library of 100 start-goal paths (hand-built: 3 random waypoints
  around the straight sweep, clipped to the joint limits; ``--plan N`` replaces the first N
  by PRM* paths planned with 300 roadmap vertices) and 100 problems from the study's
  sampler; full scan (100 path checks per query) and Lightning (10 per query) at e = 0.05.

Usage::

    .venv/bin/python benchmarks/bench_baselines.py [--repeats 3] [--plan 0] [--queries 100]

Prints seconds per NCA fit (minimum over the repeats) and median / mean / max seconds per
query, plus the mean number of densified states per library path.  BLAS is limited to one
thread with threadpoolctl.
"""

from __future__ import annotations

import argparse
import logging
import math
import time

import numpy as np
from threadpoolctl import threadpool_limits

from primsel.motion.arm import DEFAULT_ARM
from primsel.motion.collision import densify
from primsel.motion.planar_arm import ProblemSampler
from primsel.selection import EuclideanSelector
from primsel.selection.collision_count import FullScanSelector, LightningSelector
from primsel.selection.evaluation import adaptation_loss
from primsel.selection.nca import NCASelector


def motion_shape(seed, k=100, n=500, n_test=500, raw_dim=10, n_noise=90, edges=20):
    """(P, X, cost, T, test_cost): squared raw coordinates + noise, cost = raw distance."""
    r = np.random.default_rng(seed)
    p_raw, x_raw, t_raw = (
        r.random((k, raw_dim)),
        r.random((n, raw_dim)),
        r.random((n_test, raw_dim)),
    )

    def feat(a):
        return np.hstack([a**2, r.random((a.shape[0], n_noise))])

    cost = np.linalg.norm(x_raw[:, None] - p_raw[None], axis=2)
    keep = np.argsort(r.random((n, k)), axis=1)[:, :edges]
    mask = np.zeros((n, k), dtype=bool)
    np.put_along_axis(mask, keep, True, axis=1)
    cost[~mask] = np.nan
    test_cost = np.linalg.norm(t_raw[:, None] - p_raw[None], axis=2)
    return feat(p_raw), feat(x_raw), cost, feat(t_raw), test_cost


def hand_paths(n, seed=0, arm=DEFAULT_ARM):
    """n start-goal paths through 3 random waypoints near the straight joint-space sweep."""
    r = np.random.default_rng(seed)
    s, g = arm.start_q, arm.goal_q
    t = np.linspace(0.0, 1.0, 5)[1:-1, None]
    out = []
    for _ in range(n):
        mid = np.clip(s + t * (g - s) + r.normal(0.0, 0.8, (3, 4)), -math.pi, math.pi)
        out.append(np.vstack([s, mid, g]))
    return out


def planned_paths(n, sampler):
    from primsel.motion.planning import plan

    out, pid = [], 0
    while len(out) < n:
        res = plan(
            sampler.sample(0, "bench-library", pid),
            DEFAULT_ARM,
            seed=pid,
            termination="vertices",
            n_vertices=300,
        )
        pid += 1
        if res.solved:
            out.append(res.path)
    return out


def stats(sec):
    sec = np.asarray(sec)
    us = sec * 1e6
    return f"median {np.median(us):9.1f} us  mean {us.mean():9.1f} us  max {us.max():9.1f} us"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--plan", type=int, default=0, help="library paths planned with PRM*")
    ap.add_argument("--queries", type=int, default=100, help="problems for collision counting")
    ap.add_argument("--max-iter", type=int, default=50, help="NCA max_iter")
    args = ap.parse_args()
    # NCA's degenerate classes are expected here (reported below), not worth a log line each
    logging.getLogger("primsel.selection.base").setLevel(logging.ERROR)

    with threadpool_limits(1):
        # ---- NCA
        P, X, cost, T, test_cost = motion_shape(0)
        fits = []
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            nca = NCASelector(max_iter=args.max_iter).fit(P, X, cost)
            fits.append(time.perf_counter() - t0)
        rep = nca.fit_report_
        print(
            f"NCA fit (k=100, n=500, d=100, 20 edges/point): {min(fits):.3f} s "
            f"(n_iter {rep['n_iter']}, converged {rep['converged']}, classes {rep['n_classes']}, "
            f"singleton classes {rep.get('n_singleton_classes', 0)})"
        )
        euc = EuclideanSelector().fit(P, X, cost)
        for name, sel in (("nca_global", nca), ("euclidean", euc)):
            print(f"  {name:10s} test loss {adaptation_loss(test_cost, sel.select(T))['loss']:.4f}")
        nca.select(T)  # warm
        t0 = time.perf_counter()
        nca.select(T)
        batch = (time.perf_counter() - t0) / T.shape[0]
        single = []
        for x in T:
            t0 = time.perf_counter()
            nca.select(x[None, :])
            single.append(time.perf_counter() - t0)
        print(f"NCA selection, batch of {T.shape[0]}: {batch * 1e6:.1f} us per query")
        print(f"NCA selection, one query at a time: {stats(single)}")

        # ---- collision counting
        sampler = ProblemSampler()
        paths = planned_paths(args.plan, sampler) + hand_paths(100 - args.plan)
        n_states = np.mean([densify(p, 0.05).shape[0] for p in paths])
        problems = sampler.sample_many(0, "bench-queries", range(args.queries))
        print(
            f"library: 100 paths ({args.plan} planned), {n_states:.0f} states per path at "
            f"e = 0.05; {len(problems)} problems"
        )
        for sel in (FullScanSelector(), LightningSelector(n_candidates=10)):
            sel.select_problems(paths[:2], problems[:1], DEFAULT_ARM)  # compile / load cache
            idx, invalid, sec = sel.select_problems(paths, problems, DEFAULT_ARM)
            print(
                f"{sel.name:9s} per query: {stats(sec)}; "
                f"chosen path free in {np.mean(invalid == 0):.0%} of problems"
            )


if __name__ == "__main__":
    main()
