"""Expected online time with fallback to planning, per learner: nominal and measured."""

import pandas as pd

from primsel.io import load_npz, read_json, write_csv
from primsel.motion.speedup import selected_failure_and_adapt_time, speedup_rows
from primsel.runtime import limit_threads, setup_logging
from primsel.selection import load_learner

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
data = load_npz(snakemake.input.data)
s_per_check = read_json(snakemake.input.timing)["seconds_per_check"]
fail, adapt_s = {}, {}
for name, model_path in zip(p.learners, snakemake.input.models, strict=True):
    selected = load_learner(model_path).select(data["test_X"])
    fail[name], adapt_s[name] = selected_failure_and_adapt_time(
        selected, data["test_cost"], data["test_mean_checks"], s_per_check
    )
plan_s = read_json(snakemake.input.planning)["planning_seconds_solved_mean"]
df = pd.DataFrame(
    speedup_rows(p.learners, fail, adapt_s, plan_s, p.nominal_adapt_s, p.nominal_plan_s)
)
# The formula's columns are a function of the data; measured times vary run to run.
nominal = ["learner", "failure_rate", "expected_s_nominal", "speedup_nominal"]
write_csv(snakemake.output.csv, df[nominal])
write_csv(snakemake.output.measured, df.drop(columns=nominal[1:]))
log.info("\n%s", df.to_string())
