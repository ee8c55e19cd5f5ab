"""Table III, extra rows (not from the paper): what a user would pick instead.

NCA (scikit-learn) on the features, Lightning-style retrieval (10 random candidates, fewest
invalid states) and the full collision scan, each with its test loss and selection time
per query, beside the eight learners' selection times (measured on the saved models).
"""

import numpy as np
import pandas as pd

from primsel.baselines import make_baseline
from primsel.evaluation import adaptation_loss, selection_accuracy
from primsel.io import load_npz, read_json, write_csv, write_json, write_text
from primsel.learners import load_learner
from primsel.motion.problems import unpack_paths, unpack_problems
from primsel.motion.study import make_arm
from primsel.nearfar import NearFarSplit
from primsel.retrieval import selection_time_per_query
from primsel.runtime import limit_threads, setup_logging
from primsel.tables import LEARNER_LABELS, markdown_table

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
data = load_npz(snakemake.input.data)
split = NearFarSplit.load(snakemake.input.split)
test_cost = data["test_cost"]
paths = unpack_paths(data["primitive_path_points"], data["primitive_path_offsets"])
problems = unpack_problems(data["test_centres"], data["test_radii"], data["test_counts"])
arm = make_arm(p.arm)
rows, timing = [], {}


def row(name, sel, train_loss, label):
    return {
        "method": name,
        "label": label,
        "from_paper": False,
        "train_loss": train_loss,
        "test_loss": adaptation_loss(test_cost, sel)["loss"],
        "test_accuracy": selection_accuracy(test_cost, sel),
        "test_selected_cost": float(test_cost[np.arange(len(sel)), sel].mean()),
    }


# The paper's learners: losses from their eval.json, selection time measured here.
for name, eval_path, model_path in zip(
    p.learners, snakemake.input.evals, snakemake.input.models, strict=True
):
    ev = read_json(eval_path)
    t = selection_time_per_query(load_learner(model_path), data["test_X"], repeats=p.repeats)
    rows.append(
        {
            "method": name,
            "label": LEARNER_LABELS[name],
            "from_paper": True,
            "train_loss": ev["train_loss"],
            "test_loss": ev["test_loss"],
            "test_accuracy": ev["test_accuracy"],
            "test_selected_cost": ev["test_selected_cost"],
        }
    )
    timing[name] = t["single_median_s"]

nca = make_baseline("nca_global", **p.baselines["nca_global"]).fit(
    data["primitives"], data["train_X"], data["train_cost"], split=split
)
train = adaptation_loss(data["train_cost"], nca.select(data["train_X"]))["loss"]
rows.append(row("nca_global", nca.select(data["test_X"]), train, "NCA (scikit-learn), global"))
timing["nca_global"] = selection_time_per_query(nca, data["test_X"], repeats=p.repeats)[
    "single_median_s"
]
log.info("NCA: %s", nca.fit_report_)
for name, label in (
    ("lightning", "Lightning-style (10 random candidates)"),
    ("fullscan", "Full scan (fewest invalid states)"),
):
    sel_obj = make_baseline(name, **p.baselines[name])
    idx, invalid, secs = sel_obj.select_problems(
        paths, problems, arm, query_ids=np.arange(len(problems))
    )
    rows.append(row(name, np.asarray(idx), float("nan"), label))
    timing[name] = float(np.median(secs))
    log.info(
        "%s: %d of %d selections have no invalid state", name, int((invalid == 0).sum()), len(idx)
    )
table = pd.DataFrame(rows)
write_csv(snakemake.output.csv, table)
write_json(snakemake.output.timing, {"selection_seconds_median": timing})
md_rows = [
    [
        r.label + ("" if r.from_paper else " *"),
        f"{r.train_loss:.3f}" if r.train_loss == r.train_loss else "n/a",
        f"{r.test_loss:.3f}",
        f"{r.test_selected_cost:.3f}",
        f"{timing[r.method] * 1e6:.0f}",
    ]
    for r in table.itertuples()
]
write_text(
    snakemake.output.md,
    "## Table III with baselines a user would pick instead (* = not from the paper)\n\n"
    "Selection time: median per single query on this machine (a measurement; the losses are "
    "deterministic). Lightning-style: start and goal are fixed in this study, so the 10 "
    "candidates nearest in start/goal tie and are a seeded random draw; full scan: every "
    "library path is collision-checked in the new problem.\n\n"
    + markdown_table(
        [
            "Method",
            "avg train loss",
            "avg test loss",
            "failure rate of selection",
            "selection time (µs)",
        ],
        md_rows,
    ),
)
log.info("\n%s", table.to_string())
