"""results/summary.md: every number read from the tables of this run."""

import pandas as pd

from primsel.io import read_json, write_text
from primsel.report.summary import RunTables, Sweep, SyntheticTable, summary_markdown
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

i, p = snakemake.input, snakemake.params
synthetic = [
    SyntheticTable(
        name, pd.read_csv(path), list(p.synthetic[name]), p.paper_tables[name], pd.read_csv(paired)
    )
    for name, path, paired in zip(p.synthetic, i.synthetic, i.paired, strict=True)
]
sweeps = [
    Sweep(name, pd.read_csv(path), p.sweeps[name])
    for name, path in zip(p.sweeps, i.sweeps, strict=True)
]
runs = {  # with the files, relative to results/ as the summary links them
    seed: {
        "planning": read_json(plan),
        "costs": read_json(costs),
        "files": [f.removeprefix("results/") for f in (plan, costs)],
    }
    for seed, plan, costs in zip(p.motion_seeds, i.planning, i.costs, strict=True)
}
run = RunTables(
    synthetic=synthetic,
    paper=pd.read_csv(i.paper, dtype={"value": str}),  # as the paper prints them
    table3=pd.read_csv(i.table3),
    speedup=pd.read_csv(i.speedup),
    speedup_measured=pd.read_csv(i.speedup_measured),
    topk=pd.read_csv(i.topk),
    topk_timing=pd.read_csv(i.topk_timing),
    baselines=pd.read_csv(i.baselines),
    baseline_times=read_json(i.baseline_times),
    scaling=pd.read_csv(i.scaling),
    scaling_time=pd.read_csv(i.scaling_time),
    online=pd.read_csv(i.online),
    race=pd.read_csv(i.race),
    margin=p.margin,
    motion_runs=runs,
    sweeps=sweeps,
    level=p.level,
)
write_text(snakemake.output.md, summary_markdown(run))
log.info("wrote %s", snakemake.output.md)
