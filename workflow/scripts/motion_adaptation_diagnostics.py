"""Adaptation diagnostics: length cap, round budget calibration, failure-rate histogram."""

import numpy as np

from primsel.io import load_npz, write_json
from primsel.motion.adaptation.arm_robot import arm_robot
from primsel.motion.adaptation.calibration import adaptation_diagnostics, split_timings
from primsel.motion.domain import make_domain
from primsel.motion.planar_arm import arm_of
from primsel.motion.study import pool_problems
from primsel.runtime import limit_threads, setup_logging
from primsel.seeding import rng

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
domain = make_domain(p.domain)
arm = arm_of(domain, "the adaptation report")  # the arm's compiled kernel: planar_arm only
library = load_npz(snakemake.input.library)
paths = domain.unpack_paths(library["path_points"], library["path_offsets"])
problems = pool_problems(load_npz(snakemake.input.problems), "test", domain)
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
    params=domain.adapt_params(p.adapt),
    budgets=tuple(p.report["budgets"]),
    caps=tuple(p.report["caps"]),
    paper_cutoff_s=p.nominal_adapt_s,
    full_study_pairs=p.n_full_pairs,
    robot=arm_robot(arm),
)
rates, timing = split_timings(diag)
write_json(snakemake.output.data, rates)
write_json(snakemake.output.timing, timing)  # wall times vary run to run: kept apart
log.info("diagnostics written")
