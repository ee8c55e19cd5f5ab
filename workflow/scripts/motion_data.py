"""Assemble the motion study's data.npz (same layout as the synthetic study's)."""

import numpy as np

from primsel.io import load_npz, read_json, save_npz, write_json
from primsel.motion.study import assemble_cost_matrix
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

problems = load_npz(snakemake.input.problems)
library = load_npz(snakemake.input.library)
k = library["X"].shape[0]
out = {
    "primitives": library["X"],
    "primitive_candidate_ids": library["candidate_ids"],
    # ragged paths, packed: path j is primitive_path_points[offsets[j]:offsets[j + 1]]
    "primitive_path_points": library["path_points"],
    "primitive_path_offsets": library["path_offsets"],
    "grid": problems["grid"],
}
for key in ("centres", "radii", "counts"):
    out[f"primitive_{key}"] = library[f"problem_{key}"]
summary = {}
for split, files in (("train", snakemake.input.train), ("test", snakemake.input.test)):
    n = problems[f"{split}_X"].shape[0]
    m = assemble_cost_matrix([load_npz(f) for f in files], n, k)
    out[f"{split}_X"] = problems[f"{split}_X"]
    out[f"{split}_cost"] = m["cost"]
    out[f"{split}_mean_checks"] = m["mean_checks"]
    out[f"{split}_colliding"] = m["colliding"]
    for key in ("centres", "radii", "counts"):
        out[f"{split}_{key}"] = problems[f"{split}_{key}"]
    known = ~np.isnan(m["cost"])
    if split == "test" and not known.all():
        raise ValueError("test costs must be complete (every problem x every primitive)")
    costs = m["cost"][known]
    summary[split] = {
        "n_problems": int(n),
        "n_pairs": int(known.sum()),
        "colliding_fraction": float(m["colliding"][known].mean()),
        "mean_rate": float(costs.mean()),
        "fraction_rate_0": float(np.mean(costs == 0)),
        "fraction_rate_1": float(np.mean(costs == 1)),
        "fraction_graded": float(np.mean((costs > 0) & (costs < 1))),
        "problems_with_a_free_primitive": int(np.sum(np.nanmin(m["cost"], axis=1) == 0)),
        "problems_no_primitive_adapts": int(np.sum(np.nanmin(m["cost"], axis=1) == 1)),
    }
timings = [
    read_json(f) for f in list(snakemake.input.train_timing) + list(snakemake.input.test_timing)
]
checks = sum(t["checks"] for t in timings)
trial_seconds = sum(t["trial_seconds"] for t in timings)
save_npz(snakemake.output.data, **out)
write_json(snakemake.output.summary, summary)
# Timings vary run to run: kept apart from the deterministic outputs.
write_json(
    snakemake.output.timing,
    {
        "cost_seconds_total": float(sum(t["seconds"] for t in timings)),
        "trials": int(sum(t["trials"] for t in timings)),
        "checks": int(checks),
        "trial_seconds": float(trial_seconds),
        "seconds_per_check": trial_seconds / checks if checks else float("nan"),
        "trials_per_second": sum(t["trials"] for t in timings) / trial_seconds
        if trial_seconds
        else float("nan"),
    },
)
log.info("data: %s", summary)
