"""Tables of the measured online pipeline (not from the paper): one row per problem per
method, the per-method summary over all problems and over those PRM* solved, and the races
against RRTConnect alone over the problems some method solved.

All hold wall times (a measurement), so none is byte-reproducible.
"""

import numpy as np
import pandas as pd

from primsel.io import load_npz, write_csv
from primsel.online.fair_speedup import race_rows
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

stored = load_npz(snakemake.input.race)
races = {}
for key, value in stored.items():
    name, _, array = key.rpartition("/")
    races.setdefault(name, {})[array] = value
solved = np.any([r["success"] for r in (*runs.values(), *races.values())], axis=0)
boot = {"level": p.level, "n_resamples": p.n_resamples, "seed": p.interval_seed}
race = [
    row
    for name, run in races.items()
    for row in race_rows(
        run, runs["rrtconnect"], method=name, solved=solved, margin=p.race["margin"], **boot
    )
]
write_csv(snakemake.output.race, pd.DataFrame(race))
log.info("%d per-problem rows, %d summary rows, %d race rows", len(rows), len(summary), len(race))
