"""Top-k retrieval with fallback: try the k nearest primitives in order until one adapts."""

import pandas as pd

from primsel.intervals import paired_comparison_columns
from primsel.io import load_npz, read_json, write_csv
from primsel.runtime import limit_threads, setup_logging
from primsel.selection import load_learner
from primsel.selection.topk import topk_failure, topk_rows

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
data = load_npz(snakemake.input.data)
cost = data["test_cost"]
# measured adaptation time per pair: its mean configuration checks x seconds per check
adapt_s = data["test_mean_checks"] * read_json(snakemake.input.timing)["seconds_per_check"]
plan_s = read_json(snakemake.input.planning)["planning_seconds_solved_mean"]
rows, per_problem = [], {}
for name, model_path in zip(p.learners, snakemake.input.models, strict=True):
    ranking = load_learner(model_path).select_topk(data["test_X"], cost.shape[1])
    rows += topk_rows(name, cost, ranking, adapt_s, plan_s, p.k_max)
    per_problem[name] = topk_failure(cost, ranking, p.k_max)[1]
# paired bootstrap over test problems at each k, against Euclidean and the constant choice
cols = {
    (name, k): c
    for k in range(1, p.k_max + 1)
    for name, c in paired_comparison_columns(
        {name: f[:, k - 1] for name, f in per_problem.items()},
        metric="failure_rate",
        level=p.level,
        n_resamples=p.n_resamples,
        seed=p.seed,
    ).items()
}
df = pd.DataFrame(rows)
df = pd.concat([df, pd.DataFrame([cols[(r.learner, r.k)] for r in df.itertuples()])], axis=1)
# failure rates are deterministic; times are measurements and live in their own file
write_csv(snakemake.output.csv, df.drop(columns=["expected_s", "speedup"]))
df["plan_s"] = plan_s
write_csv(snakemake.output.timing, df)
log.info("\n%s", df.to_string())
