"""The measured online pipeline for one method on the first n test problems (not from the paper).

A learner or a collision-count baseline: select -> adapt once -> on failure PRM* for
plan_time_s (``run_online``).  ``prmstar`` / ``rrtconnect``: plan every problem from scratch
(``run_planner_baseline``; plan_time_s is PRM*'s time and RRTConnect's cap).  One npz of
per-problem arrays; the times are wall clock, so the file is not byte-reproducible.
"""

import time

import numpy as np

from primsel.baselines import make_baseline
from primsel.io import load_npz, save_npz
from primsel.learners import load_learner
from primsel.motion.online import run_online, run_planner_baseline
from primsel.motion.problems import unpack_paths, unpack_problems
from primsel.motion.study import make_adapt_params, make_arm
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
method = snakemake.wildcards.method
data = load_npz(snakemake.input.data)
n_test = data["test_X"].shape[0]
n = min(int(p.n_problems), n_test)
if n < p.n_problems:
    log.warning("only %d test problems, %d requested", n_test, p.n_problems)
problems = unpack_problems(data["test_centres"], data["test_radii"], data["test_counts"])[:n]
ids = np.arange(n)  # the problems' test indices: key the adaptation and planner seeds
arm = make_arm(p.arm)
t_start = time.perf_counter()


def progress(done: int, out: dict) -> None:
    if done % p.log_every and done != n:
        return
    msg = "%s: %d/%d problems done, %d solved"
    args = [method, done, n, int(out["success"][:done].sum())]
    if "fallback_ran" in out:
        msg += ", %d fallbacks"
        args.append(int(out["fallback_ran"][:done].sum()))
    log.info(msg + " (%.1f s)", *args, time.perf_counter() - t_start)


log.info("%s (%s) on %d test problems, seed %d", method, p.kind, n, p.seed)
if p.kind == "planner":
    out = run_planner_baseline(
        problems,
        arm,
        method,
        p.plan_time_s,
        p.seed,
        problem_ids=ids,
        resolution=p.resolution,
        progress=progress,
    )
else:
    if p.kind == "learner":
        selector = load_learner(snakemake.input.model)
    else:
        selector = make_baseline(method, **p.baseline)
    log.info("selector: %r", selector)
    paths = unpack_paths(data["primitive_path_points"], data["primitive_path_offsets"])
    out = run_online(
        selector,
        problems,
        ids,
        data["test_X"][:n],
        paths,
        arm,
        adapt_params=make_adapt_params(p.adapt),
        plan_time_s=p.plan_time_s,
        seed=p.seed,
        fallback="prmstar",
        progress=progress,
    )
save_npz(snakemake.output.run, **out)
t = out["total_s"]
log.info(
    "%s: success %.3f, mean %.4f s, median %.4f s per problem",
    method,
    out["success"].mean(),
    t.mean(),
    np.median(t),
)
