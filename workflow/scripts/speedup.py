"""Expected online time with fallback to planning, per learner: nominal and measured."""

import numpy as np
import pandas as pd

from primsel.io import load_npz, read_json, write_csv, write_text
from primsel.learners import load_learner
from primsel.motion.report import plot_speedup, speedup_rows
from primsel.runtime import limit_threads, setup_logging
from primsel.tables import LEARNER_LABELS, markdown_table

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
data = load_npz(snakemake.input.data)
timing = read_json(snakemake.input.timing)
planning = read_json(snakemake.input.planning)
s_per_check = timing["seconds_per_check"]
rows_idx = np.arange(data["test_X"].shape[0])
fail, adapt_s = {}, {}
for name, model_path in zip(p.learners, snakemake.input.models, strict=True):
    sel = load_learner(model_path).select(data["test_X"])
    fail[name] = float(data["test_cost"][rows_idx, sel].mean())
    # measured adaptation time of the selected pair: its mean configuration checks per trial
    # (the first check for free paths) at the measured seconds per check
    adapt_s[name] = float(data["test_mean_checks"][rows_idx, sel].mean() * s_per_check)
plan_s = planning["planning_seconds_solved_mean"]
rows = speedup_rows(p.learners, fail, adapt_s, plan_s, p.nominal_adapt_s, p.nominal_plan_s)
df = pd.DataFrame(rows)
# The formula's columns are a function of the data; measured times vary run to run.
nominal = ["learner", "failure_rate", "expected_s_nominal", "speedup_nominal"]
write_csv(snakemake.output.csv, df[nominal])
write_csv(snakemake.output.measured, df.drop(columns=nominal[1:]))
md = markdown_table(
    [
        "Learner",
        "failure rate f",
        "T paper formula (s)",
        "speedup",
        "t_adapt measured (ms)",
        "t_plan measured (s)",
        "T measured (s)",
        "speedup measured",
    ],
    [
        [
            LEARNER_LABELS.get(r["learner"], r["learner"]),
            f"{r['failure_rate']:.3f}",
            f"{r['expected_s_nominal']:.3f}",
            f"{r['speedup_nominal']:.2f}x",
            f"{r['adapt_s_measured'] * 1e3:.3f}",
            f"{r['plan_s_measured']:.3f}",
            f"{r['expected_s_measured']:.3f}",
            f"{r['speedup_measured']:.2f}x",
        ]
        for r in rows
    ],
)
write_text(
    snakemake.output.md,
    "## Speedup of retrieval + adaptation with fallback to planning\n\n"
    f"Paper formula T = (1 - f) {p.nominal_adapt_s} s + f {p.nominal_plan_s} s (the paper: "
    "0.89 x 0.1 + 0.11 x 1 = 0.199 s, five-fold); measured T = mean over test problems of the "
    "measured adaptation time of the selected primitive + f x the measured PRM* planning time. "
    "f is the mean failure rate of the selected primitive over the test problems.\n\n" + md,
)
plot_speedup(rows, snakemake.output.png, snakemake.output.pdf)
log.info("\n%s", md)
