"""Fit one learner on every seed of one result group and evaluate it."""

import time

from primsel.evaluation import evaluate
from primsel.io import load_npz, write_json
from primsel.learners import make_learner
from primsel.nearfar import NearFarSplit
from primsel.runtime import limit_threads, setup_logging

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
    data = load_npz(data_path)
    split = NearFarSplit.load(split_path)
    selector = make_learner(learner, **params)
    t0 = time.perf_counter()
    selector.fit(data["primitives"], data["train_X"], data["train_cost"], split=split)
    fit_seconds = time.perf_counter() - t0
    result = evaluate(
        selector,
        data["train_X"],
        data[snakemake.params.train_cost_key],
        data["test_X"],
        data["test_cost"],
    )
    result.update(
        learner=learner,
        dataset=group,
        seed=int(seed),
        params=params,
        fit_seconds=fit_seconds,
        fit_report=selector.fit_report_,
    )
    selector.save(model_path)
    write_json(eval_path, result)
    log.info(
        "[%d/%d] seed %d: train loss %.4f, test loss %.4f, test accuracy %.3f, fit %.2f s",
        i,
        len(snakemake.params.seeds),
        seed,
        result["train_loss"],
        result["test_loss"],
        result["test_accuracy"],
        fit_seconds,
    )
