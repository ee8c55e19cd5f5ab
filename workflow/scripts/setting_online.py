"""One motion setting's online comparison (a difficulty level, a MotionBenchMaker scenario):
pipelines with both fallbacks against the planners from scratch, on its first test
problems."""

import pandas as pd

from primsel.difficulty.levels import planner_rows, planner_summary
from primsel.io import load_npz, save_npz, write_csv, write_json
from primsel.motion.domain import make_domain
from primsel.online.comparison import (
    best_selectors,
    method_rows,
    run_setting,
    setting_selectors,
    speedup_rows,
)
from primsel.online.study import study_inputs
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
name = p.name
domain = make_domain(p.domain)
data = load_npz(snakemake.input.data)
table = pd.read_csv(snakemake.input.baselines)
# the best metric, the best predictor, the constant choice and the full scan (where the
# domain counts collisions); the pipelines run all but the constant, the races all
roles = best_selectors(table, p.learners, require_fullscan=p.require_fullscan)
models = dict(zip(p.fitted, snakemake.input.models, strict=True))
selectors, racers = setting_selectors(roles, models, p.fullscan)
n = p.online["n_problems"]
inputs = study_inputs(data, n, domain)
runs = run_setting(
    selectors,
    inputs["problems"],
    inputs["X"],
    inputs["paths"],
    domain,
    seed=p.seed,
    adapt_params=domain.adapt_params(p.adapt),
    plan_time_s=p.online["plan_time_s"],
    rrtconnect_cap_s=p.online["rrtconnect_cap_s"],
    cost_cap_s=p.online["cost_cap_s"],
    metric=roles["metric"],
    equal_length_planners=p.online["equal_length_planners"],
    race_selectors=racers,
    race_mode=p.race["mode"],
    race_top_k=p.race["top_k"],
    progress=lambda run: log.info("%s: %s on %d problems", name, run, n),
)
boot = {"level": p.level, "n_resamples": p.n_resamples, "seed": p.interval_seed}
losses = dict(zip(table["method"], table["test_loss"], strict=True))
save_npz(
    snakemake.output.runs, **{f"{r}/{k}": v for r, run in runs.items() for k, v in run.items()}
)
# the setting's column is named as its study names it (level, scenario)
named = {"level": p.group}
methods = pd.DataFrame(method_rows(name, runs, roles, losses, **boot)).rename(columns=named)
speedups = pd.DataFrame(speedup_rows(name, runs, roles, margin=p.race["margin"], **boot)).rename(
    columns=named
)
write_csv(snakemake.output.methods, methods)
write_csv(snakemake.output.speedups, speedups)
write_json(snakemake.output.roles, roles)
# the setting's planners from scratch, from the same runs (wall times: measurements)
write_json(
    snakemake.output.planners, planner_summary(planner_rows(runs["rrtconnect"], runs["prmstar"]))
)
