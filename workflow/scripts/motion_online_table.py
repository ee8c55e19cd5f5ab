"""Tables of the measured online pipeline (not from the paper): one row per problem per
method, and the per-method summary over all problems and over those PRM* solved.

Both hold wall times (a measurement), so neither is byte-reproducible.
"""

import pandas as pd

from primsel.io import load_npz, write_csv
from primsel.online.stats import online_rows, online_summary
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
runs = {
    method: load_npz(path) for method, path in zip(p.methods, snakemake.input.runs, strict=True)
}

rows = pd.DataFrame(online_rows(runs, reference="prmstar"))
for col in ("adapt_success", "fallback_ran", "fallback_success"):
    rows[col] = rows[col].astype("boolean")
rows["selected"] = rows["selected"].astype("Int64")
write_csv(snakemake.output.csv, rows)

# both over all problems and over those PRM* solved (column "problems")
summary = online_summary(runs, nominal_adapt_s=p.nominal_adapt_s, nominal_plan_s=p.nominal_plan_s)
write_csv(snakemake.output.summary, pd.DataFrame(summary))
log.info("%d per-problem rows, %d summary rows", len(rows), len(summary))
