"""Fit time of every learner in ``primsel.selection.LEARNERS``, on one core.

Shapes:

* ``noisy``: the Noisy synthetic baseline, k = 10 primitives, n = 1,000 training points,
  d = 13 (10 warped + 3 noise dimensions), all 10,000 edges;
* ``x10``: the x10 ablation, n = 10,000 points, 100,000 edges;
* ``motion``: the motion-study shape, k = 100 primitives, n = 500 points, d = 100
  (10 warped + 90 noise dimensions), 20 random edges per point (10,000 edges).

Data (generated here, independent of the workflow): primitives and points uniform in
[0,1]^10, features = raw**2 with U[0,1] noise columns appended, cost = Euclidean distance
between the raw point and the raw primitive.

Usage::

    .venv/bin/python benchmarks/bench_learners.py [--repeats 3] [--shapes noisy x10 motion]
        [--learners lmnn_global direct_global ...]

Prints seconds per fit (the minimum over the repeats) and, for the synthetic shapes, the
adaptation loss on 1,000 test points.  BLAS is limited to one thread with threadpoolctl.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from threadpoolctl import threadpool_limits

from primsel.selection import LEARNERS, make_learner
from primsel.selection.nearfar import near_far_split


def synthetic(seed, n, k=10, n_test=1000, alpha=2.0, n_noise=3, edges_per_point=None, raw_dim=10):
    """(P, X, cost, T, test_cost): the paper's synthetic data; NaN for dropped edges."""
    r = np.random.default_rng(seed)
    p_raw, x_raw, t_raw = (
        r.random((k, raw_dim)),
        r.random((n, raw_dim)),
        r.random((n_test, raw_dim)),
    )

    def feat(a):
        return np.hstack([a**alpha, r.random((a.shape[0], n_noise))])

    P, X, T = feat(p_raw), feat(x_raw), feat(t_raw)
    cost = np.linalg.norm(x_raw[:, None] - p_raw[None], axis=2)
    test_cost = np.linalg.norm(t_raw[:, None] - p_raw[None], axis=2)
    if edges_per_point is not None and edges_per_point < k:
        keep = np.argsort(r.random((n, k)), axis=1)[:, :edges_per_point]
        mask = np.zeros((n, k), dtype=bool)
        np.put_along_axis(mask, keep, True, axis=1)
        cost[~mask] = np.nan
    return P, X, cost, T, test_cost


SHAPES = {
    "noisy": dict(n=1000, k=10),
    "x10": dict(n=10_000, k=10),
    "motion": dict(n=500, k=100, n_noise=90, edges_per_point=20),
}


def test_loss(sel, T, test_cost):
    s = sel.select(T)
    return float(np.mean(test_cost[np.arange(len(T)), s] - test_cost.min(1)))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--shapes", nargs="+", default=list(SHAPES), choices=list(SHAPES))
    ap.add_argument("--learners", nargs="+", default=list(LEARNERS), choices=list(LEARNERS))
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    rows = []
    with threadpool_limits(limits=1):
        for shape in args.shapes:
            P, X, cost, T, test_cost = synthetic(args.seed, **SHAPES[shape])
            split = near_far_split(cost, 0.1)
            n_edges = int((~np.isnan(cost)).sum())
            print(
                f"# {shape}: k={P.shape[0]} n={X.shape[0]} d={P.shape[1]} edges={n_edges}",
                flush=True,
            )
            for name in args.learners:
                times = []
                for _ in range(args.repeats):
                    sel = make_learner(name)
                    t0 = time.perf_counter()
                    sel.fit(P, X, cost, split=split)
                    times.append(time.perf_counter() - t0)
                loss = test_loss(sel, T, test_cost)
                n_iter = sel.fit_report_.get("n_iter", "")
                rows.append((shape, name, min(times), n_iter, loss))
                print(
                    f"  {name:18s} {min(times):8.3f} s  iter={n_iter!s:>5}  test_loss={loss:.4f}",
                    flush=True,
                )
    print()
    print("| shape | learner | seconds per fit | iterations | test loss |")
    print("|---|---|---:|---:|---:|")
    for shape, name, t, it, loss in rows:
        print(f"| {shape} | {name} | {t:.3f} | {it} | {loss:.4f} |")


if __name__ == "__main__":
    main()
