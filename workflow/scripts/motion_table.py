"""Table III: mean ± std over library seeds, paired bootstrap intervals over test problems,
the comparison with the paper and the timings."""

import pandas as pd

from primsel.intervals import paired_comparison_columns, pooled_regrets
from primsel.io import load_npz, read_json, write_csv, write_text
from primsel.report.tables import (
    compare_with_paper,
    comparison_markdown,
    interval_markdown,
    metric_tables_markdown,
    summarise,
)
from primsel.runtime import limit_threads, setup_logging
from primsel.selection import load_learner
from primsel.selection.registry import COST_PREDICTORS

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
records = [read_json(path) for path in snakemake.input.evals]
summary = summarise(records)
datas = [load_npz(path) for path in snakemake.input.data]
models = dict(zip(p.model_keys, snakemake.input.models, strict=True))
selections = {
    name: [
        load_learner(models[f"{seed}/{name}"]).select(d["test_X"])
        for seed, d in zip(p.seeds, datas, strict=True)
    ]
    for name in p.learners
}
regrets = pooled_regrets(selections, [d["test_cost"] for d in datas])
cols = paired_comparison_columns(
    regrets, best_of=COST_PREDICTORS, level=p.level, n_resamples=p.n_resamples, seed=p.seed
)
table = summary.merge(
    pd.DataFrame.from_dict(cols, orient="index"), left_on="learner", right_index=True
)
write_csv(snakemake.output.csv, table)
times = summarise(records, metrics=("fit_seconds", "select_seconds"))
write_csv(snakemake.output.fit_seconds, times)
shown = table.merge(times[["learner", "fit_seconds_mean", "select_seconds_mean"]], on="learner")
shown = shown.rename(
    columns={"learner": "method", "test_loss_mean": "test_loss"}
    | {"fit_seconds_mean": "fit_seconds", "select_seconds_mean": "select_seconds"}
)
title = f"{p.title}: test loss with intervals, fit and selection times"
write_text(
    snakemake.output.md,
    metric_tables_markdown(summary, p.metrics, ["motion"], p.title)
    + "\n"
    + interval_markdown(shown, title, p.level),
)
cmp = compare_with_paper(summary, pd.read_csv(snakemake.input.paper), "table3", tuple(p.metrics))
write_text(snakemake.output.vs_paper, comparison_markdown(cmp, f"{p.title}: ours vs the paper"))
log.info("%d records -> %s\n%s", len(records), snakemake.output.csv, table.to_string())
