"""One sweep cell, either study: the sweep's learners at one value of the swept parameter."""

import pandas as pd

from primsel.io import load_npz, write_csv
from primsel.runtime import limit_threads, setup_logging
from primsel.sweeps.cells import cell_setup, evaluate_cell, synthetic_datasets

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

s = snakemake.params.setup
if s["study"] == "synthetic":
    spec, eps, learner_params = cell_setup(
        s["param"], s["value"], s["spec"], s["eps"], s["learner_params"]
    )
    log.info("%s = %s: spec %s, eps %s", s["param"], s["value"], spec, eps)
    datasets = synthetic_datasets(spec, s["seeds"])
    train_cost_key = "train_cost_full"
    intervals = None  # ten seeds: the table's interval is over seeds
else:  # the motion study: the cell's costs were computed by its data job
    eps, learner_params = s["eps"], s["learner_params"]
    datasets = [(s["seed"], load_npz(snakemake.input.data[0]))]
    train_cost_key = "train_cost"
    intervals = s["intervals"]  # one replicate: a paired bootstrap over its test problems
records = evaluate_cell(datasets, eps, learner_params, train_cost_key, intervals)
df = pd.DataFrame.from_records(records)
df.insert(0, "value", s["value"])
df.insert(0, "param", s["param"])
write_csv(snakemake.output.evals, df)
