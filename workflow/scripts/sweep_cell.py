"""One sweep cell: the synthetic study's learners at one value of the swept parameter."""

import pandas as pd

from primsel.io import write_csv
from primsel.runtime import limit_threads, setup_logging
from primsel.sweeps import cell_setup, run_cell

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

s = snakemake.params.setup
spec, eps, learner_params = cell_setup(
    s["param"], s["value"], s["spec"], s["eps"], s["learner_params"]
)
log.info("%s = %s: spec %s, eps %s", s["param"], s["value"], spec, eps)
records = run_cell(spec, s["seeds"], eps, learner_params)
df = pd.DataFrame.from_records(records)
df.insert(0, "value", s["value"])
df.insert(0, "param", s["param"])
write_csv(snakemake.output.evals, df)
