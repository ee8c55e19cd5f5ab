"""Markdown summary and figure of the measured online pipeline (not from the paper), rendered
from its data files: online_summary.csv and the per-method runs.

Both show wall times (a measurement), so neither is byte-reproducible.
"""

import numpy as np
import pandas as pd

from primsel.io import load_npz, write_text
from primsel.report.online import online_markdown, plot_online_times
from primsel.report.race import race_markdown
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
with np.load(snakemake.input.data) as z:
    n_primitives = int(z["primitive_path_offsets"].shape[0] - 1)
md = online_markdown(
    pd.read_csv(snakemake.input.summary).to_dict("records"),
    n_primitives=n_primitives,
    seed=p.seed,
    plan_time_s=p.plan_time_s,
    rrtconnect_cap_s=p.rrtconnect_cap_s,
    nominal_adapt_s=p.nominal_adapt_s,
    nominal_plan_s=p.nominal_plan_s,
    learners=p.learners,
)
race = pd.read_csv(snakemake.input.race)
race = race[race["problems"] == "any_solved"].assign(study="main study")
md += "\n\n## The race\n\n" + race_markdown(race, "study", p.level, p.margin) + "\n"
write_text(snakemake.output.md, md)
runs = {
    method: load_npz(path) for method, path in zip(p.methods, snakemake.input.runs, strict=True)
}
plot_online_times(
    runs,
    snakemake.output.png,
    snakemake.output.pdf,
    marks={
        f"nominal adaptation {p.nominal_adapt_s:g} s": p.nominal_adapt_s,
        f"nominal plan {p.nominal_plan_s:g} s": p.nominal_plan_s,
    },
)
log.info("\n%s", md)
