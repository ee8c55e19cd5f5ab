"""A difficulty level's planners from scratch: RRTConnect and PRM* on its first test problems."""

import pandas as pd

from primsel.extensions.difficulty import planner_runs, planner_summary
from primsel.io import load_npz, write_csv, write_json
from primsel.motion.domain import make_domain
from primsel.motion.study import pool_problems
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
domain = make_domain(p.domain)
problems = pool_problems(load_npz(snakemake.input.problems), "test", domain)
rows = planner_runs(
    problems[: p.stats["n_problems"]],
    domain,
    p.seed,
    rrtconnect_cap_s=p.stats["rrtconnect_cap_s"],
    prmstar_time_s=p.stats["prmstar_time_s"],
)
summary = planner_summary(rows)
# wall times: measurements, like every timing file
write_csv(snakemake.output.csv, pd.DataFrame(rows))
write_json(snakemake.output.summary, summary)
log.info("%s", summary)
