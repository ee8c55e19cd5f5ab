"""Library-size scaling: test loss and selection time per query against the library size."""

import numpy as np
import pandas as pd

from primsel.baselines import make_baseline
from primsel.evaluation import adaptation_loss, selection_accuracy
from primsel.io import load_npz, read_json, write_csv, write_text
from primsel.learners import load_learner
from primsel.motion.problems import unpack_paths, unpack_problems
from primsel.motion.study import make_arm
from primsel.plots import plot_library_scaling
from primsel.retrieval import (
    crossover_size,
    linear_time_model,
    selection_time_per_query,
    size_reaching,
)
from primsel.runtime import limit_threads, setup_logging
from primsel.tables import LEARNER_LABELS, markdown_table

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
sizes, learners = list(p.sizes), list(p.learners)
evals = iter(snakemake.input.evals)
models = iter(snakemake.input.models)
arm = make_arm(p.arm)
losses, times, kinds = [], [], {"fullscan": "collision scan"}
for size, data_path in zip(sizes, snakemake.input.data, strict=True):
    data = load_npz(data_path)
    cost = data["test_cost"]
    best = cost.min(axis=1)
    for name in learners:
        ev, selector = read_json(next(evals)), load_learner(next(models))
        kinds[name] = selector.kind
        losses.append(
            {
                "size": size,
                "method": name,
                "train_loss": ev["train_loss"],
                "test_loss": ev["test_loss"],
                "test_accuracy": ev["test_accuracy"],
                "test_selected_cost": ev["test_selected_cost"],
                "best_cost": float(best.mean()),
            }
        )
        t = selection_time_per_query(selector, data["test_X"], repeats=p.repeats)
        times.append({"size": size, "method": name, **t})
    paths = unpack_paths(data["primitive_path_points"], data["primitive_path_offsets"])
    problems = unpack_problems(data["test_centres"], data["test_radii"], data["test_counts"])
    idx, _, secs = make_baseline("fullscan", **p.fullscan).select_problems(
        paths, problems, arm, query_ids=np.arange(len(problems))
    )
    idx = np.asarray(idx)
    losses.append(
        {
            "size": size,
            "method": "fullscan",
            "train_loss": float("nan"),
            "test_loss": adaptation_loss(cost, idx)["loss"],
            "test_accuracy": selection_accuracy(cost, idx),
            "test_selected_cost": float(cost[np.arange(len(idx)), idx].mean()),
            "best_cost": float(best.mean()),
        }
    )
    secs = np.asarray(secs)
    times.append(
        {
            "size": size,
            "method": "fullscan",
            "n_queries": int(secs.size),
            "single_median_s": float(np.median(secs)),
            "single_mean_s": float(secs.mean()),
            "single_max_s": float(secs.max()),
        }
    )
    log.info("size %d: %d methods evaluated", size, len(learners) + 1)
losses, times = pd.DataFrame(losses), pd.DataFrame(times)
# losses are deterministic; times are measurements and live in their own file
write_csv(snakemake.output.csv, losses)
write_csv(snakemake.output.timing, times)
plot_library_scaling(losses, times, snakemake.output.png, snakemake.output.pdf)

methods = [*learners, "fullscan"]
label = {**LEARNER_LABELS, "fullscan": "Full scan (fewest invalid states) *"}


def cells(df, column, fmt):
    return [
        [label.get(m, m)]
        + [fmt(df[(df.method == m) & (df["size"] == s)][column].iloc[0]) for s in sizes]
        for m in methods
    ]


heads = ["Method"] + [f"{s}" for s in sizes]
best_row = [
    ["best in library (mean min cost)"]
    + [f"{losses[losses['size'] == s]['best_cost'].iloc[0]:.3f}" for s in sizes]
]
fits = {}
if len(sizes) >= 2:
    for m in methods:
        sub = times[times.method == m]
        fits[m] = linear_time_model(sub["size"], sub["single_median_s"])
adapt = read_json(snakemake.input.adapt_timing)
adapt_s = adapt["trial_seconds"] / adapt["trials"]
lines = []
if fits:
    lines.append(
        "Fitted time per query = a + b x size (median single queries): "
        + "; ".join(
            f"{label.get(m, m)} b = {fits[m]['per_primitive_s'] * 1e6:.2f} µs/primitive"
            for m in methods
        )
        + "."
    )
    # the reference: the learned global metric that grows slowest (else Euclidean/random)
    globals_ = [m for m in learners if kinds[m] == "global"] or [
        m for m in learners if kinds[m] == "none"
    ]
    fastest = min(globals_, key=lambda m: fits[m]["per_primitive_s"]) if globals_ else None
    for m in (m for m in learners if kinds[m] == "local"):
        parts = []
        if fastest:
            parts.append(
                f"slower than {label[fastest]} from {crossover_size(fits[m], fits[fastest]):.0f}"
            )
        parts.append(
            f"slower than the full scan from {crossover_size(fits[m], fits['fullscan']):.0f}"
        )
        parts.append(
            f"its selection alone reaches one measured adaptation attempt ({adapt_s * 1e3:.1f} ms) "
            f"at {size_reaching(fits[m], adapt_s):.0f} and the paper's nominal "
            f"{p.nominal_adapt_s} s at {size_reaching(fits[m], p.nominal_adapt_s):.0f}"
        )
        lines.append(f"- {label[m]} (local, k d^2 per query): " + "; ".join(parts) + " primitives.")
d = int(load_npz(snakemake.input.data[0])["test_X"].shape[1])
write_text(
    snakemake.output.md,
    "## Library-size scaling (not from the paper)\n\n"
    "A size-s library is the first s primitives of one planned pool; each size has its own "
    "training edges and the test costs of its s columns. Full scan: every library path "
    "collision-checked in the new problem (fewest invalid states).\n\n"
    "### Average test loss\n\n"
    + markdown_table(heads, cells(losses, "test_loss", lambda v: f"{v:.3f}") + best_row)
    + "\n\n### Selection time per query (µs, median of single queries; a measurement)\n\n"
    + markdown_table(heads, cells(times, "single_median_s", lambda v: f"{v * 1e6:.0f}"))
    + "\n\n### Where the local metrics' k d^2 cost crosses over\n\n"
    + f"Operation count at d = {d}: a local metric costs k (d^2 + 2d) = {d * d + 2 * d} "
    f"multiply-adds per primitive; a global metric maps the query once (r d) and then pays "
    f"at most r = {d} per primitive in the k-d tree.\n\n" + "\n".join(lines) + "\n",
)
log.info("\n%s\n%s", losses.to_string(), times.to_string())
