"""Benchmark of PRM* planning: roadmap vertices in 1 s and path costs.

Run: .venv/bin/python benchmarks/bench_planning.py [--problems 10]
"""

from __future__ import annotations

import argparse

import numpy as np

from primsel.motion.arm import DEFAULT_ARM
from primsel.motion.planning import plan
from primsel.motion.problems import ProblemSampler


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--problems", type=int, default=10)
    ap.add_argument("--time", type=float, default=1.0)
    args = ap.parse_args()
    sampler = ProblemSampler()
    rows = []
    for i in range(args.problems):
        p = sampler.sample(0, "bench-planning", i)
        raw = plan(p, DEFAULT_ARM, seed=i, time_limit_s=args.time, simplify=False)
        simp = plan(p, DEFAULT_ARM, seed=i, time_limit_s=args.time, simplify=True)
        vx = plan(p, DEFAULT_ARM, seed=i, termination="vertices", n_vertices=2000)
        rows.append(
            (
                p.n_obstacles,
                raw.vertices,
                raw.cost,
                simp.cost,
                simp.repaired,
                vx.seconds,
                vx.cost,
                simp.path.shape[0] if simp.solved else 0,
            )
        )
        print(
            f"problem {i}: {p.n_obstacles} obstacles, {raw.vertices} vertices in "
            f"{raw.seconds:.2f} s, cost raw {raw.cost:.3f} simplified {simp.cost:.3f} "
            f"({rows[-1][7]} waypoints{', repaired' if simp.repaired else ''}); "
            f"2000 vertices in {vx.seconds:.2f} s cost {vx.cost:.3f}"
        )
    a = np.array([r[:4] + (r[5], r[6]) for r in rows], dtype=float)
    solved = ~np.isnan(a[:, 2])
    print(
        f"\nmean roadmap vertices in {args.time:.1f} s: {a[:, 1].mean():.0f} "
        f"(min {a[:, 1].min():.0f}, max {a[:, 1].max():.0f}); solved {solved.sum()}/{len(a)}"
    )
    print(
        f"mean path cost (joint-space length) raw {np.nanmean(a[:, 2]):.3f}, simplified "
        f"{np.nanmean(a[:, 3]):.3f}, straight line {np.linalg.norm([np.pi / 2] * 2):.3f}"
    )
    print(
        f"vertices mode (2000 vertices): mean {np.nanmean(a[:, 4]):.2f} s, "
        f"mean cost {np.nanmean(a[:, 5]):.3f}"
    )


if __name__ == "__main__":
    main()
