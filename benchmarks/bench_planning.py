"""Benchmark of PRM* planning: roadmap vertices in 1 s and path costs.

Run: .venv/bin/python benchmarks/bench_planning.py [--problems 10]
     .venv/bin/python benchmarks/bench_planning.py --validator [--problems 5] [--library 30]

``--validator`` compares the arm's certified motion check (the planner's) with the sampled
check at e (:func:`primsel.motion.collision.motion_collides`, the former validator): ns per
check on the edges PRM* asks about, roadmap vertices in ``--time`` s with each, and, on a
library of ``--library`` problems planned with the sampled validator (vertices mode, as
benchmarks/bench_adaptation.py), how many stored paths pass at e and how many are certified.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import dataclass

import numba
import numpy as np

from primsel.motion.arm import DEFAULT_ARM, Arm
from primsel.motion.certify import motion_certified, path_is_certified
from primsel.motion.collision import motion_collides, obstacle_tables, path_is_free
from primsel.motion.planar_arm import ProblemSampler
from primsel.motion.planning import DEFAULT_RESOLUTION, plan


@dataclass(frozen=True)
class SampledArm(Arm):
    """The arm with the former checks: motions and paths sampled at resolution e."""

    def checkers(self, problem, resolution):  # noqa: D102
        state_free, _ = super().checkers(problem, resolution)
        tables = (self.lengths, *obstacle_tables(self.lengths, problem.centres, problem.radii))

        def motion_free(s1, s2):
            return not motion_collides(*(s1[j] for j in range(4)), *(s2[j] for j in range(4)),
                                       resolution, *tables)  # fmt: skip

        return state_free, motion_free

    def path_is_valid(self, path, problem, resolution):  # noqa: D102
        return path_is_free(path, resolution, self.lengths, problem.centres, problem.radii)


class RecordingArm(Arm):
    """The arm recording the edges its planner checks (in ``edges``)."""

    edges: list = []

    def checkers(self, problem, resolution):  # noqa: D102
        state_free, motion_free = super().checkers(problem, resolution)

        def record(s1, s2):
            RecordingArm.edges.append([[s1[j] for j in range(4)], [s2[j] for j in range(4)]])
            return motion_free(s1, s2)

        return state_free, record


@numba.njit(cache=True)
def _certified_loop(edges, lengths, cx, cy, r2, link_obs, link_cnt):
    n = 0
    for i in range(edges.shape[0]):
        n += motion_certified(edges[i, 0], edges[i, 1], lengths, cx, cy, r2, link_obs, link_cnt)
    return n


@numba.njit(cache=True)
def _sampled_loop(edges, res, lengths, cx, cy, r2, link_obs, link_cnt):
    n = 0
    for i in range(edges.shape[0]):
        a, b = edges[i, 0], edges[i, 1]
        n += not motion_collides(a[0], a[1], a[2], a[3], b[0], b[1], b[2], b[3], res,
                                 lengths, cx, cy, r2, link_obs, link_cnt)  # fmt: skip
    return n


def _ns_per_call(fn, edges, *args, repeat=5):
    fn(edges[:2], *args)  # compile or load from the cache
    t0 = time.perf_counter_ns()
    for _ in range(repeat):
        n = fn(edges, *args)
    return (time.perf_counter_ns() - t0) / repeat / len(edges), n


def compare_validators(args) -> None:
    sampler, res, lengths = ProblemSampler(), DEFAULT_RESOLUTION, DEFAULT_ARM.lengths
    rows = []
    for i in range(args.problems):
        p = sampler.sample(0, "bench-planning", i)
        RecordingArm.edges = []
        plan(p, RecordingArm(), seed=i, termination="vertices", n_vertices=1000)
        edges = np.ascontiguousarray(RecordingArm.edges, dtype=np.float64)
        tables = obstacle_tables(lengths, p.centres, p.radii)
        ns_c, n_c = _ns_per_call(_certified_loop, edges, lengths, *tables)
        ns_s, n_s = _ns_per_call(_sampled_loop, edges, res, lengths, *tables)
        new = plan(p, DEFAULT_ARM, seed=i, time_limit_s=args.time, simplify=False)
        old = plan(p, SampledArm(), seed=i, time_limit_s=args.time, simplify=False)
        rows.append((ns_c, ns_s, new.vertices, old.vertices))
        print(
            f"problem {i}: {p.n_obstacles} obstacles, {len(edges)} PRM* edges: certified "
            f"{ns_c:.0f} ns/edge ({n_c} free), at e {ns_s:.0f} ns/edge ({n_s} free); "
            f"vertices in {args.time:g} s: certified {new.vertices}, at e {old.vertices}"
        )
    a = np.array(rows)
    print(
        f"\nmean ns/edge certified {a[:, 0].mean():.0f}, at e {a[:, 1].mean():.0f}; mean "
        f"vertices in {args.time:g} s certified {a[:, 2].mean():.0f}, at e {a[:, 3].mean():.0f}"
    )
    n_lib, n_e, n_cert, pid = 0, 0, 0, 0
    while n_lib < args.library:
        p = sampler.sample(0, "bench-library", pid)
        r = plan(p, SampledArm(), seed=pid, termination="vertices", n_vertices=1500)
        pid += 1
        if r.solved:
            n_lib += 1
            n_e += path_is_free(r.path, res, lengths, p.centres, p.radii)
            n_cert += path_is_certified(r.path, lengths, p.centres, p.radii)
    print(
        f"library of {n_lib} paths planned with the sampled validator: {n_e} pass at e, "
        f"{n_cert} certified"
    )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--problems", type=int, default=10)
    ap.add_argument("--time", type=float, default=1.0)
    ap.add_argument("--validator", action="store_true", help="compare certified vs sampled")
    ap.add_argument("--library", type=int, default=30)
    args = ap.parse_args()
    if args.validator:
        compare_validators(args)
        return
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
