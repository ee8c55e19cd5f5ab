"""One motion sweep cell's data: adaptation costs at one value of the swept setting.

The cell at the study's own settings gets the study's cost shards as input and assembles
them; every other cell computes its costs.
"""

from primsel.extensions.adaptation_sweep import (
    motion_cell_data,
    motion_cell_setup,
    study_cell_data,
)
from primsel.io import load_npz, read_json, save_npz, write_json
from primsel.motion.domain import make_domain
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

s = snakemake.params.setup
inp = snakemake.input
adapt, n_trials, edges = motion_cell_setup(
    s["param"], s["value"], s["adapt"], s["n_trials"], s["edges_per_problem"]
)
problems, library = load_npz(inp.problems), load_npz(inp.library)
if hasattr(inp, "train"):  # the study's own settings: its costs, assembled
    log.info("%s = %s: the study's settings; assembling its cost shards", s["param"], s["value"])
    data, summary, timing = study_cell_data(
        problems,
        library,
        [load_npz(f) for f in inp.train],
        [load_npz(f) for f in inp.test],
        [read_json(f) for f in inp.train_timing],
        [read_json(f) for f in inp.test_timing],
        n_train=s["n_train"],
        n_test=s["n_test"],
    )
else:
    log.info(
        "%s = %s: adapt %s, %d trials, %d edges", s["param"], s["value"], adapt, n_trials, edges
    )
    data, summary, timing = motion_cell_data(
        problems,
        library,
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
