"""Top-k retrieval with fallback: try the k nearest primitives in order until one adapts."""

import pandas as pd

from primsel.io import load_npz, read_json, write_csv, write_text
from primsel.learners import load_learner
from primsel.plots import plot_topk
from primsel.retrieval import topk_rows
from primsel.runtime import limit_threads, setup_logging
from primsel.tables import LEARNER_LABELS, markdown_table

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
data = load_npz(snakemake.input.data)
timing = read_json(snakemake.input.timing)
planning = read_json(snakemake.input.planning)
cost = data["test_cost"]
# measured adaptation time per pair: its mean configuration checks x seconds per check
adapt_s = data["test_mean_checks"] * timing["seconds_per_check"]
plan_s = planning["planning_seconds_solved_mean"]
rows = []
for name, model_path in zip(p.learners, snakemake.input.models, strict=True):
    ranking = load_learner(model_path).select_topk(data["test_X"], cost.shape[1])
    rows += topk_rows(name, cost, ranking, adapt_s, plan_s, p.k_max)
df = pd.DataFrame(rows)
# failure rates are deterministic; times are measurements and live in their own file
write_csv(snakemake.output.csv, df[["learner", "k", "failure_rate"]])
write_csv(snakemake.output.timing, df)
ks = list(range(1, p.k_max + 1))
md = markdown_table(
    ["Learner"] + [f"k = {k}" for k in ks],
    [
        [LEARNER_LABELS.get(name, name)]
        + [
            f"{r.failure_rate:.3f} ({r.expected_s * 1e3:.0f} ms)"
            for r in df[df["learner"] == name].itertuples()
        ]
        for name in p.learners
    ],
)
write_text(
    snakemake.output.md,
    "## Top-k retrieval with fallback\n\nTry the k nearest primitives under the learner's "
    "metric in order, one adaptation attempt each, until one succeeds; else plan with PRM*. "
    "Cells: probability that all k fail (trials of different primitives are independent, so "
    "it is the product of their failure rates per problem, averaged over test problems) and, "
    f"in brackets, the expected online time with measured adaptation times and PRM* at "
    f"{plan_s:.2f} s (a measurement).\n\n" + md,
)
plot_topk(df, snakemake.output.png, snakemake.output.pdf)
log.info("\n%s", df.to_string())
