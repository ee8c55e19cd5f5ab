"""Tables, Markdown summary and figure of the measured online pipeline (not from the paper).

Every output holds wall times (a measurement), so none is byte-reproducible.
"""

import numpy as np
import pandas as pd

from primsel.io import load_npz, write_csv, write_text
from primsel.motion.online import online_markdown, online_rows, online_summary
from primsel.motion.online_plots import plot_online_times
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
runs = {
    method: load_npz(path) for method, path in zip(p.methods, snakemake.input.runs, strict=True)
}
with np.load(snakemake.input.data) as z:
    n_primitives = int(z["primitive_path_offsets"].shape[0] - 1)

rows = pd.DataFrame(online_rows(runs, reference="prmstar"))
for col in ("adapt_success", "fallback_ran", "fallback_success"):
    rows[col] = rows[col].astype("boolean")
rows["selected"] = rows["selected"].astype("Int64")
write_csv(snakemake.output.csv, rows)

# both over all problems and over those PRM* solved (column "problems")
summary = online_summary(runs, nominal_adapt_s=p.nominal_adapt_s, nominal_plan_s=p.nominal_plan_s)
write_csv(snakemake.output.summary, pd.DataFrame(summary))
md = online_markdown(
    summary,
    n_primitives=n_primitives,
    seed=p.seed,
    plan_time_s=p.plan_time_s,
    rrtconnect_cap_s=p.rrtconnect_cap_s,
    nominal_adapt_s=p.nominal_adapt_s,
    nominal_plan_s=p.nominal_plan_s,
    learners=p.learners,
)
write_text(snakemake.output.md, md)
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
