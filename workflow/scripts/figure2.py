"""Figure 2: a library problem with the robot at start/goal and along its path; its features."""

from primsel.io import load_npz
from primsel.motion.domain import make_domain
from primsel.motion.study import library_problems
from primsel.report.motion import plot_problem_figure
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
domain = make_domain(p.domain)
library = load_npz(snakemake.input.library)
j = p.problem
problem = library_problems(library, domain)[j]
path = domain.unpack_paths(library["path_points"], library["path_offsets"])[j]
plot_problem_figure(
    **domain.figure_data(problem, path), png=snakemake.output.png, pdf=snakemake.output.pdf
)
log.info("figure 2: library primitive %d of the %s domain", j, domain.name)
