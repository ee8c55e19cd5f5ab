"""One motion sweep cell's evaluation: the sweep's learners fitted on the cell's data."""

import pandas as pd

from primsel.io import load_npz, write_csv
from primsel.motion.sweep import fit_motion_cell
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

s = snakemake.params.setup
records = fit_motion_cell(load_npz(snakemake.input.data), s["eps"], s["learner_params"])
df = pd.DataFrame.from_records(records)
df.insert(0, "seed", s["seed"])
df.insert(0, "value", s["value"])
df.insert(0, "param", s["param"])
write_csv(snakemake.output.evals, df)
log.info("\n%s", df.to_string())
