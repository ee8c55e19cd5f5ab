"""The race's overhead where the library can never win: two threads against two processes.

Not from the paper (docs/online.md, "The race"). On ``--problems`` problems of the study's
sampler (the 4-link arm), three things are timed in one run, so machine speed cancels:

1. **Two threads.** RRTConnect from scratch on every problem it solves, twice in a row on
   one thread, then the same two passes at once on two threads: ``sequential / threaded``
   near 2 means the planners run in parallel (the compiled checks and OMPL's C++ outside
   the interpreter lock), near 1 that the lock serialises them.
2. **Scratch alone**: RRTConnect from scratch per problem (``plan`` with a stop that never
   fires, as the race's scratch side runs it), time to its first certified path.
3. **The race where the library never wins**, against that, with the scratch side on a
   second thread (``race``) and in the race's child process (``race_worker`` with a
   ``ScratchWorker``, the library side on the calling thread). The library side never
   answers: it returns at once (``idle``: the race's own cost, threads started and joined
   or the request sent and answered), checks configurations with the domain's compiled
   check until it is stopped or reaches the cap (``busy``: a library side that competes
   for the interpreter lock and a core all the time, the worst case for a scratch side on
   a thread), or adapts the straight start-goal path trial after trial (``adapting``: a
   library whose primitives all fail, its time in the compiled trial loop, as the race's
   library side spends it).

The bound (stated, and checked here only; the suite never asserts a time): with an idle
library side either race's median time is at most ``--bound`` times scratch alone's median
plus 1 ms. The adapting and busy sides' ratios are printed as the worst cases, a library
side that never stops working before the cap: on threads the two sides share one
interpreter for the Python between their compiled calls; in two processes they share
nothing but the two cores.

Usage::

    .venv/bin/python benchmarks/bench_race.py [--problems 60] [--repeats 3] [--bound 1.5]

Prints each mode's median and mean time per problem and its ratio to scratch alone, and
exits non-zero if the bound is broken.
"""

from __future__ import annotations

import argparse
import sys
import threading
import time

import numpy as np

from primsel.motion.arm import DEFAULT_ARM
from primsel.motion.planar_arm import PlanarArmDomain, ProblemSampler
from primsel.motion.planning import plan
from primsel.online import race as race_module
from primsel.online.planners import plan_seed
from primsel.online.race import race, race_worker
from primsel.online.scratch import ScratchWorker


def scratch_side(problem, domain, seed: int, cap_s: float):
    def side(stop):
        r = plan(
            problem,
            domain,
            seed=seed,
            termination="time",
            time_limit_s=cap_s,
            planner="rrtconnect",
            stop=stop,
        )
        return r.path if r.solved else None

    return side


def busy_side(problem, domain, cap_s: float):
    """Checks configurations with the compiled check until stopped or at the cap (as the
    race's library side gives up there); never answers."""
    state_free, _ = domain.checkers(problem, 0.05)
    g = np.random.default_rng(0)
    qs = g.uniform(-np.pi, np.pi, size=(256, domain.state_dim))

    def side(stop):
        t_end = time.perf_counter() + cap_s
        i = 0
        while not stop() and time.perf_counter() < t_end:
            state_free(qs[i % 256])
            i += 1
        return None

    return side


def adapting_side(problem, domain, cap_s: float):
    """Adapts the straight start-goal path by the paper's rounds, trial after trial, until
    stopped or at the cap, and never answers: a library side whose primitives all fail,
    spending its time in the compiled trial loop as the race's does."""
    start, goal = domain.endpoints(problem)
    straight = np.stack([start, goal])
    params = domain.adapt_params()

    def side(stop):
        t_end = time.perf_counter() + cap_s
        trial = 0
        while not stop() and time.perf_counter() < t_end:
            domain.adapt_once(
                straight,
                problem,
                seed=0,
                stream="bench-race",
                problem_id=0,
                primitive_id=0,
                trial=trial,
                params=params,
            )
            trial += 1
        return None

    return side


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--problems", type=int, default=60)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--cap", type=float, default=2.0, help="RRTConnect's cap (s)")
    ap.add_argument("--bound", type=float, default=1.5)
    ap.add_argument(
        "--switch-interval",
        type=float,
        default=None,
        help="the race's thread switch interval (s; default: the race's own)",
    )
    args = ap.parse_args()
    if args.switch_interval is not None:
        race_module.SWITCH_INTERVAL_S = args.switch_interval
    print(f"thread switch interval during a race: {race_module.SWITCH_INTERVAL_S * 1e3:g} ms")

    domain = PlanarArmDomain.for_arm(DEFAULT_ARM)
    problems = ProblemSampler().sample_many(0, "bench-race", range(args.problems))
    seeds = [plan_seed(0, i) for i in range(args.problems)]
    # warm the compiled checks and OMPL
    race(
        {
            "s": scratch_side(problems[0], domain, 1, args.cap),
            "b": busy_side(problems[0], domain, args.cap),
        }
    )
    # the two-thread pass takes the problems RRTConnect solves: the same work either way
    # (seeded, to the first solution), where a capped problem would time the cap
    solved = [
        (p, s)
        for p, s in zip(problems, seeds, strict=True)
        if plan(p, domain, seed=s, time_limit_s=args.cap, planner="rrtconnect").solved
    ]

    def one_pass():
        for p, s in solved:
            plan(p, domain, seed=s, time_limit_s=args.cap, planner="rrtconnect")

    t = time.perf_counter()
    one_pass()
    one_pass()
    sequential = time.perf_counter() - t
    threads = [threading.Thread(target=one_pass) for _ in range(2)]
    t = time.perf_counter()
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    threaded = time.perf_counter() - t
    print(
        f"two RRTConnect passes over the {len(solved)} solved problems: sequential "
        f"{sequential:.3f} s, two threads {threaded:.3f} s, ratio {sequential / threaded:.2f}"
    )

    worker = ScratchWorker(domain, problems, 0.05, args.cap)
    library_sides = {
        "idle": lambda p: lambda stop: None,
        "adapting": lambda p: adapting_side(p, domain, args.cap),
        "busy": lambda p: busy_side(p, domain, args.cap),
    }
    modes = {
        "scratch alone": lambda i, p, s: race({"scratch": scratch_side(p, domain, s, args.cap)})
    }
    for name, library in library_sides.items():
        modes[f"thread race, {name} library"] = lambda i, p, s, library=library: race(
            {"library": library(p), "scratch": scratch_side(p, domain, s, args.cap)}
        )
        modes[f"process race, {name} library"] = lambda i, p, s, library=library: race_worker(
            library(p), worker, i, s
        )
    bounded = ("thread race, idle library", "process race, idle library")
    times = {m: np.zeros((args.repeats, args.problems)) for m in modes}
    for rep in range(args.repeats):
        for i, (p, s) in enumerate(zip(problems, seeds, strict=True)):
            for m, run in modes.items():  # interleaved: a load change hits every mode
                out = run(i, p, s)
                if out.winner not in (None, "scratch"):
                    raise RuntimeError(f"{m}: the library side answered")
                times[m][rep, i] = out.total_s
    worker.close()
    base = np.median(times["scratch alone"], axis=0)
    ok = True
    for m, t in times.items():
        per_problem = np.median(t, axis=0)  # the median over repeats, per problem
        med, mean = float(np.median(per_problem)), float(per_problem.mean())
        ratio = med / float(np.median(base))
        print(
            f"{m:32s} median {med * 1e3:8.3f} ms  mean {mean * 1e3:8.3f} ms  "
            f"median ratio to scratch alone {ratio:.3f}"
        )
        if m in bounded and med > args.bound * float(np.median(base)) + 1e-3:
            ok = False
    print(
        f"bound ({', '.join(bounded)}): median <= {args.bound} x scratch alone's + 1 ms: "
        f"{'holds' if ok else 'BROKEN'}"
    )
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
