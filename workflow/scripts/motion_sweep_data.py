"""One motion sweep cell's data: adaptation costs at one value of the swept setting."""

from primsel.extensions.adaptation_sweep import motion_cell_data, motion_cell_setup
from primsel.io import load_npz, save_npz, write_json
from primsel.motion.domain import make_domain
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

s = snakemake.params.setup
adapt, n_trials, edges = motion_cell_setup(
    s["param"], s["value"], s["adapt"], s["n_trials"], s["edges_per_problem"]
)
log.info(
    "%s = %s: adapt %s, %d trials, %d edges per training problem",
    s["param"],
    s["value"],
    adapt,
    n_trials,
    edges,
)
data, summary, timing = motion_cell_data(
    load_npz(snakemake.input.problems),
    load_npz(snakemake.input.library),
    adapt=adapt,
    n_trials=n_trials,
    edges_per_problem=edges,
    n_train=s["n_train"],
    n_test=s["n_test"],
    seed=s["seed"],
    domain=make_domain(s["domain"]),
)
save_npz(snakemake.output.data, **data)
write_json(snakemake.output.summary, summary)
write_json(snakemake.output.timing, timing)  # wall times: kept apart
