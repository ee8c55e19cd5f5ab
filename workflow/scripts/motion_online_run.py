"""The measured online pipeline for one method on the first n test problems (not from the paper).

A learner or a collision-count baseline: select -> adapt once -> on failure PRM* for
plan_time_s (``run_online``).  ``prmstar`` / ``rrtconnect``: plan every problem from scratch
(``run_planner_baseline``; plan_time_s is PRM*'s time and RRTConnect's cap).  One npz of
per-problem arrays; the times are wall clock, so the file is not byte-reproducible.
"""

from primsel.io import load_npz, save_npz
from primsel.motion.domain import make_domain
from primsel.online.study import run_method
from primsel.runtime import limit_threads, setup_logging
from primsel.selection import load_learner
from primsel.selection.registry import make_selector

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
domain = make_domain(p.domain)
method = snakemake.wildcards.method
selector = None  # a planner from scratch
if p.kind == "learner":
    selector = load_learner(snakemake.input.model)
elif p.kind == "baseline":
    selector = make_selector(method, **p.baseline)
out = run_method(
    load_npz(snakemake.input.data),
    method,
    selector,
    n_problems=p.n_problems,
    domain=domain,
    seed=p.seed,
    plan_time_s=p.plan_time_s,
    adapt_params=None if selector is None else domain.adapt_params(p.adapt),
    resolution=p.resolution,
    log_every=p.log_every,
)
save_npz(snakemake.output.run, **out)
