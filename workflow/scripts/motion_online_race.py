"""The main study's races (not from the paper): the best learned metric, the best cost
predictor, the constant choice and the full scan each race the library against RRTConnect
from scratch on the first n test problems (``run_race``). One npz of per-problem arrays per
race, keyed ``{selector}+race/{array}``; the times are wall clock, so the file is not
byte-reproducible.
"""

import pandas as pd

from primsel.io import load_npz, save_npz, write_json
from primsel.motion.domain import make_domain
from primsel.online.comparison import RACE, best_selectors, setting_selectors
from primsel.online.race import run_race
from primsel.online.study import study_inputs
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
domain = make_domain(p.domain)
# the roles the config has (a config may fit no cost predictor)
roles = best_selectors(
    pd.read_csv(snakemake.input.baselines),
    p.learners,
    require_fullscan=p.require_fullscan,
    strict=False,
)
_, racers = setting_selectors(
    roles, dict(zip(p.fitted, snakemake.input.models, strict=True)), p.fullscan
)
inputs = study_inputs(load_npz(snakemake.input.data), p.n_problems, domain)
runs = {}
for sel, selector in racers.items():
    log.info("%s%s on %d problems", sel, RACE, len(inputs["problems"]))
    run = run_race(
        selector,
        inputs["problems"],
        inputs["problem_ids"],
        inputs["X"],
        inputs["paths"],
        domain,
        adapt_params=domain.adapt_params(p.adapt),
        mode=p.race["mode"],
        top_k=p.race["top_k"],
        rrtconnect_cap_s=p.rrtconnect_cap_s,
        seed=p.seed,
    )
    log.info(
        "%s%s: success %.3f, library won %.3f, mean %.4f s",
        sel,
        RACE,
        run["success"].mean(),
        run["library_won"].mean(),
        run["total_s"].mean(),
    )
    runs[f"{sel}{RACE}"] = run
save_npz(snakemake.output.run, **{f"{r}/{k}": v for r, run in runs.items() for k, v in run.items()})
write_json(snakemake.output.roles, roles)
