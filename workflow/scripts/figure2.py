"""Figure 2: a library problem with the arm at start/goal and along its path; its features."""

from primsel.io import load_npz
from primsel.motion.problems import unpack_paths
from primsel.motion.report import plot_problem_figure
from primsel.motion.study import library_problems, make_arm
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
library = load_npz(snakemake.input.library)
problems = load_npz(snakemake.input.problems)
j = p.problem
prob = library_problems(library)[j]
path = unpack_paths(library["path_points"], library["path_offsets"])[j]
plot_problem_figure(
    make_arm(p.arm),
    prob.centres,
    prob.radii,
    path,
    problems["grid"],
    library["X"][j],
    p.box,
    snakemake.output.png,
    snakemake.output.pdf,
)
log.info("figure 2: library primitive %d (%d obstacles)", j, prob.n_obstacles)
