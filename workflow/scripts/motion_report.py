"""The adaptation report: length cap, round budget calibration, histogram of failure rates."""

import numpy as np

from primsel.io import load_npz, write_json, write_text
from primsel.motion.adaptation import adaptation_diagnostics
from primsel.motion.problems import unpack_paths
from primsel.motion.study import make_adapt_params, make_arm, pool_problems
from primsel.report.motion import adaptation_report_markdown, plot_rate_histogram, split_timings
from primsel.runtime import limit_threads, setup_logging
from primsel.seeding import rng

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
library = load_npz(snakemake.input.library)
paths = unpack_paths(library["path_points"], library["path_offsets"])
problems = pool_problems(load_npz(snakemake.input.problems), "test")
n_all = len(problems) * len(paths)
pick = np.sort(
    rng(p.seed, "adaptation-report").choice(n_all, min(p.report["n_pairs"], n_all), replace=False)
)
prob, prim = pick // len(paths), pick % len(paths)
log.info("diagnostics on %d test pairs x %d trials", pick.size, p.n_trials)
diag = adaptation_diagnostics(
    paths,
    problems,
    prob,
    prim,
    n_trials=p.n_trials,
    seed=p.seed,
    stream="diagnostics",
    params=make_adapt_params(p.adapt),
    budgets=tuple(p.report["budgets"]),
    caps=tuple(p.report["caps"]),
    paper_cutoff_s=p.nominal_adapt_s,
    full_study_pairs=p.n_full_pairs,
    arm=make_arm(p.arm),
)
rates, timing = split_timings(diag)
write_json(snakemake.output.data, rates)
write_json(snakemake.output.timing, timing)  # wall times vary run to run: kept apart
write_text(snakemake.output.report, adaptation_report_markdown(diag))
plot_rate_histogram(diag, snakemake.output.png, snakemake.output.pdf)
log.info("report written")
