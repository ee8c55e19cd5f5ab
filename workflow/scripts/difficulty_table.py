"""The difficulty study's tables and figure: every level's selectors and planners."""

import pandas as pd

from primsel.extensions.difficulty import level_rows, planner_level_row
from primsel.io import read_json, write_csv
from primsel.report.plots import plot_difficulty
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
inp = snakemake.input
losses, planners = [], []
for level, base, plan, costs in zip(p.levels, inp.baselines, inp.planners, inp.costs, strict=True):
    losses += level_rows(level, p.levels[level], pd.read_csv(base))
    planners.append(planner_level_row(level, read_json(plan), read_json(costs)))
losses, planners = pd.DataFrame(losses), pd.DataFrame(planners)
write_csv(snakemake.output.csv, losses)
write_csv(snakemake.output.planners, planners)  # wall times: measurements
plot_difficulty(losses, planners, p.level, snakemake.output.png, snakemake.output.pdf)
log.info("\n%s\n%s", losses.to_string(), planners.to_string())
