"""The MotionBenchMaker study's tables, figure and summary: every scenario's selectors,
library, online comparison and planners."""

import pandas as pd

from primsel.io import load_npz, read_json, write_csv, write_text
from primsel.mbm.tables import (
    VAMP_PUBLISHED,
    loss_table,
    method_table,
    planner_row,
    pooled_table,
    scenario_row,
)
from primsel.online.comparison import race_verdicts
from primsel.report.mbm import mbm_markdown
from primsel.report.plots import plot_difficulty
from primsel.report.race import race_markdown
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p, inp = snakemake.params, snakemake.input
names = p.scenarios
losses = loss_table({s: pd.read_csv(f) for s, f in zip(names, inp.baselines, strict=True)})
scenarios = pd.DataFrame(
    [
        scenario_row(s, read_json(plan), read_json(costs))
        for s, plan, costs in zip(names, inp.planning, inp.costs, strict=True)
    ]
)
pooled = pooled_table(
    {s: load_npz(f) for s, f in zip(names, inp.regrets, strict=True)},
    dict(zip(losses["method"], losses["label"], strict=False)),
    level=p.level,
    n_resamples=p.n_resamples,
    seed=p.interval_seed,
)
methods = method_table(pd.concat([pd.read_csv(f) for f in inp.methods]), losses)
speedups = pd.concat([pd.read_csv(f) for f in inp.speedups], ignore_index=True)
roles = {s: read_json(f) for s, f in zip(names, inp.roles, strict=True)}
races = race_verdicts(speedups, "scenario")
planners = pd.DataFrame(
    [
        planner_row(s, read_json(plan), read_json(timing))
        for s, plan, timing in zip(names, inp.planners, inp.costs_timing, strict=True)
    ]
    + [VAMP_PUBLISHED]
)
for out, df in (
    (snakemake.output.csv, methods),
    (snakemake.output.losses, losses),
    (snakemake.output.pooled, pooled),
    (snakemake.output.scenarios, scenarios),
    (snakemake.output.speedups, speedups),
    (snakemake.output.planners, planners),
    (snakemake.output.race, races),
):
    write_csv(out, df)
write_text(
    snakemake.output.md,
    mbm_markdown(losses, scenarios, p.level, speedups, roles, planners, pooled)
    + "\n\n"
    + race_markdown(races, "scenario", p.level, p.margin),
)
plot_difficulty(
    methods, losses, p.level, snakemake.output.png, snakemake.output.pdf, group="scenario"
)
log.info("\n%s\n%s\n%s", scenarios.to_string(), methods.to_string(), planners.to_string())
