"""Benchmark of the Panda's compiled checks on MotionBenchMaker scenes.

Run: .venv/bin/python benchmarks/bench_panda.py [--configs 20000] [--motions 300] [--repeats 5]

For one problem of every scenario: ns per configuration check on uniform random
configurations within the joint limits (mostly colliding: the check stops at the first
contact) and on configurations near the start and the goal (N(0, 0.3^2) per joint, mostly
free: every bounding sphere is tested), through the batch path (one workspace reused, as
the trial loop's batch check) and through ``config_collides`` (its own workspace per call,
as the loop's start/goal check), both called from compiled code; then microseconds per
certified motion (:func:`primsel.motion.panda.certify.motion_certified`) on motions of
N(0, 0.2^2) per joint from free configurations near the start. Best of ``--repeats``
runs, single thread.
"""

from __future__ import annotations

import argparse
import time

import numba
import numpy as np

from primsel.motion.panda.certify import motion_certified
from primsel.motion.panda.checks import config_collides, configs_collide
from primsel.motion.panda.robot import panda_model
from primsel.motion.panda.scenes import SCENARIOS, PandaScene, load_problem


@numba.njit(cache=True)
def _each_config(kernel, scene, Q):
    n = 0
    for i in range(Q.shape[0]):
        n += config_collides(kernel, scene, Q[i])
    return n


@numba.njit(cache=True)
def _each_motion(kernel, scene, A, B):
    n = 0
    for i in range(A.shape[0]):
        n += motion_certified(kernel, scene, A[i], B[i])
    return n


def best_time(fn, fn_args, repeats):
    """The least wall time of ``fn(*fn_args)`` over ``repeats`` runs (s)."""
    best = np.inf
    for _ in range(repeats):
        t = time.perf_counter()
        fn(*fn_args)
        best = min(best, time.perf_counter() - t)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--configs", type=int, default=20000)
    parser.add_argument("--motions", type=int, default=300)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    numba.set_num_threads(1)
    model = panda_model()
    kernel = model.kernel()
    g = np.random.default_rng(0)
    print(f"{'scenario':18s} {'set':8s} {'colliding':>9s} {'batch ns':>9s} {'single ns':>9s}")
    totals = {"uniform": [], "near": []}
    cert_us = []
    for name in SCENARIOS:
        p = load_problem(name, 1)
        scene = PandaScene.of(p)
        sets = {
            "uniform": g.uniform(model.lower, model.upper, (args.configs, 7)),
            "near": np.clip(
                np.where((np.arange(args.configs) % 2)[:, None] == 1, p.start, p.goal)
                + g.normal(0, 0.3, (args.configs, 7)),
                model.lower,
                model.upper,
            ),
        }
        hit = np.empty(args.configs, dtype=bool)
        for label, Q in sets.items():
            configs_collide(kernel, scene, Q[:10], hit[:10])  # compile / warm
            _each_config(kernel, scene, Q[:10])
            tb = best_time(configs_collide, (kernel, scene, Q, hit), args.repeats)
            ts = best_time(_each_config, (kernel, scene, Q), args.repeats)
            ns_b = 1e9 * tb / len(Q)
            ns_s = 1e9 * ts / len(Q)
            totals[label].append(ns_b)
            print(f"{name:18s} {label:8s} {hit.mean():9.2f} {ns_b:9.0f} {ns_s:9.0f}")
        A = np.clip(p.start + g.normal(0, 0.05, (4 * args.motions, 7)), model.lower, model.upper)
        free = ~np.array([config_collides(kernel, scene, a) for a in A])
        A = A[free][: args.motions]
        B = np.clip(A + g.normal(0, 0.2, A.shape), model.lower, model.upper)
        _each_motion(kernel, scene, A[:2], B[:2])
        tm = best_time(_each_motion, (kernel, scene, A, B), args.repeats)
        n_cert = _each_motion(kernel, scene, A, B)
        cert_us.append(1e6 * tm / len(A))
        print(f"{name:18s} motions  certified {n_cert}/{len(A)}, {cert_us[-1]:.1f} us per motion")
    for label, v in totals.items():
        print(f"mean over scenarios, {label}: {np.mean(v):.0f} ns per configuration (batch)")
    print(f"mean over scenarios: {np.mean(cert_us):.1f} us per certified-motion check")


if __name__ == "__main__":
    main()
