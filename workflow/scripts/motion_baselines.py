"""Table III, extra rows (not from the paper): what a user would pick instead.

NCA (scikit-learn) on the features, Lightning-style retrieval and the full collision scan,
each with its test loss and selection time per query, beside the learners and the cost
predictors (selection times measured on the saved models), with paired bootstrap intervals
over test problems against Euclidean and the constant choice.
"""

import pandas as pd

from primsel.intervals import paired_comparison_columns, per_problem_regret
from primsel.io import load_npz, read_json, save_npz, write_csv, write_json
from primsel.motion.domain import make_domain
from primsel.runtime import limit_threads, setup_logging
from primsel.selection import load_learner
from primsel.selection.baselines import baseline_rows
from primsel.selection.nearfar import NearFarSplit
from primsel.selection.registry import COST_PREDICTORS

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
files = zip(p.learners, snakemake.input.evals, snakemake.input.models, strict=True)
learners = {name: (read_json(ev), load_learner(model)) for name, ev, model in files}
data = load_npz(snakemake.input.data)
rows, seconds, selected = baseline_rows(
    data,
    NearFarSplit.load(snakemake.input.split),
    learners,
    p.baselines,
    make_domain(p.domain),
    p.repeats,
    p.timing_queries,
)
regrets = {name: per_problem_regret(data["test_cost"], idx) for name, idx in selected.items()}
cols = paired_comparison_columns(
    regrets, best_of=COST_PREDICTORS, level=p.level, n_resamples=p.n_resamples, seed=p.seed
)
table = pd.DataFrame(rows).merge(
    pd.DataFrame.from_dict(cols, orient="index"), left_on="method", right_index=True
)
write_csv(snakemake.output.csv, table)
# every method's per-problem regret on the test problems, for intervals pooled over settings
save_npz(snakemake.output.regrets, **regrets)
write_json(snakemake.output.timing, {"selection_seconds_median": seconds})
log.info("\n%s", table.to_string())
