"""Fit one learner on every seed of one result group and evaluate it."""

from primsel.io import load_npz, write_json
from primsel.runtime import limit_threads, setup_logging
from primsel.selection import make_selector
from primsel.selection.evaluation import fit_and_evaluate, selection_time_per_query
from primsel.selection.nearfar import NearFarSplit

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

learner = snakemake.wildcards.learner
params = dict(snakemake.params.learner_params)
group = snakemake.wildcards.get("dataset", snakemake.params.get("group", ""))
files = zip(
    snakemake.params.seeds,
    snakemake.input.data,
    snakemake.input.split,
    snakemake.output.evals,
    snakemake.output.models,
    strict=True,
)
for i, (seed, data_path, split_path, eval_path, model_path) in enumerate(files, start=1):
    selector = make_selector(learner, **params)
    data = load_npz(data_path)
    result, fit_seconds = fit_and_evaluate(
        selector, data, NearFarSplit.load(split_path), snakemake.params.train_cost_key
    )
    result.update(learner=learner, dataset=group, seed=int(seed), params=params)
    result.update(fit_seconds=fit_seconds, fit_report=selector.fit_report_)
    # one query at a time, as a motion library answers them (a measurement, like fit_seconds)
    timing = selection_time_per_query(
        selector,
        data["test_X"][: snakemake.params.timing["queries"]],
        snakemake.params.timing["repeats"],
    )
    result.update(select_seconds=timing["single_median_s"], selection_timing=timing)
    selector.save(model_path)
    write_json(eval_path, result)
    log.info(
        "[%d/%d] seed %d: train loss %.4f, test loss %.4f, test accuracy %.3f, fit %.2f s, "
        "selection %.3g ms per query",
        *(i, len(snakemake.params.seeds), seed, result["train_loss"], result["test_loss"]),
        *(result["test_accuracy"], fit_seconds, 1e3 * timing["single_median_s"]),
    )
