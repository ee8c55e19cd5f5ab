"""The MotionBenchMaker study's tables and summary: every scenario's selectors and library."""

import pandas as pd

from primsel.io import read_json, write_csv, write_text
from primsel.mbm.tables import loss_table, scenario_row
from primsel.report.mbm import mbm_markdown
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p, inp = snakemake.params, snakemake.input
losses = loss_table({s: pd.read_csv(f) for s, f in zip(p.scenarios, inp.baselines, strict=True)})
scenarios = pd.DataFrame(
    [
        scenario_row(s, read_json(plan), read_json(costs))
        for s, plan, costs in zip(p.scenarios, inp.planning, inp.costs, strict=True)
    ]
)
write_csv(snakemake.output.csv, losses)
write_csv(snakemake.output.scenarios, scenarios)
write_text(snakemake.output.md, mbm_markdown(losses, scenarios, p.level))
log.info("\n%s\n%s", scenarios.to_string(), losses.to_string())
