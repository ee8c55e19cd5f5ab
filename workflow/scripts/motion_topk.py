"""Top-k retrieval with fallback: try the k nearest primitives in order until one adapts."""

import pandas as pd

from primsel.extensions.retrieval import topk_rows
from primsel.io import load_npz, read_json, write_csv
from primsel.runtime import limit_threads, setup_logging
from primsel.selection import load_learner

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
data = load_npz(snakemake.input.data)
cost = data["test_cost"]
# measured adaptation time per pair: its mean configuration checks x seconds per check
adapt_s = data["test_mean_checks"] * read_json(snakemake.input.timing)["seconds_per_check"]
plan_s = read_json(snakemake.input.planning)["planning_seconds_solved_mean"]
rows = []
for name, model_path in zip(p.learners, snakemake.input.models, strict=True):
    ranking = load_learner(model_path).select_topk(data["test_X"], cost.shape[1])
    rows += topk_rows(name, cost, ranking, adapt_s, plan_s, p.k_max)
df = pd.DataFrame(rows)
# failure rates are deterministic; times are measurements and live in their own file
write_csv(snakemake.output.csv, df[["learner", "k", "failure_rate"]])
df["plan_s"] = plan_s
write_csv(snakemake.output.timing, df)
log.info("\n%s", df.to_string())
