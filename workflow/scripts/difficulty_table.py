"""The difficulty study's tables, figure and summary: every level's methods and selectors."""

import pandas as pd

from primsel.difficulty.levels import level_rows, planner_level_row
from primsel.io import read_json, write_csv, write_text
from primsel.online.comparison import crossovers, race_verdicts
from primsel.report.difficulty import difficulty_markdown
from primsel.report.plots import plot_difficulty
from primsel.report.race import race_markdown
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p, inp = snakemake.params, snakemake.input
losses, planners = [], []
files = zip(p.levels, inp.baselines, inp.planners, inp.costs, strict=True)
for level, base, plan, costs in files:
    losses += level_rows(level, p.levels[level], pd.read_csv(base))
    planners.append(planner_level_row(level, read_json(plan), read_json(costs)))
losses, planners = pd.DataFrame(losses), pd.DataFrame(planners)
methods = pd.concat([pd.read_csv(f) for f in inp.methods], ignore_index=True)
speedups = pd.concat([pd.read_csv(f) for f in inp.speedups], ignore_index=True)
roles = {level: read_json(f) for level, f in zip(p.levels, inp.roles, strict=True)}
cross = crossovers(speedups, roles)
races = race_verdicts(speedups, "level")
# table.csv, losses.csv and the crossovers are the run's numbers; times are measurements
for out, df in (
    (snakemake.output.csv, methods),
    (snakemake.output.losses, losses),
    (snakemake.output.planners, planners),
    (snakemake.output.speedups, speedups),
    (snakemake.output.crossovers, cross),
    (snakemake.output.race, races),
):
    write_csv(out, df)
write_text(
    snakemake.output.md,
    difficulty_markdown(methods, cross, planners, p.level, p.main_levels, speedups)
    + "\n\n"
    + race_markdown(races, "level", p.level, p.margin),
)
plot_difficulty(methods, losses, p.level, snakemake.output.png, snakemake.output.pdf)
log.info("\n%s\n%s", methods.to_string(), cross.to_string())
