"""Figure 1: the selections of several learners on a 5-primitive 2+1-dimensional dataset."""

from primsel.io import save_npz
from primsel.report.plots import plot_selection_panels
from primsel.runtime import limit_threads, setup_logging
from primsel.synthetic.datasets import SyntheticSpec
from primsel.synthetic.figure1 import compute_figure1, figure1_panels

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

fig = snakemake.params.fig
spec = SyntheticSpec(
    n_primitives=fig["n_primitives"],
    dim=2,
    alpha=fig["alpha"],
    noise_dims=fig["noise_dims"],
    n_train=fig["n_train"],
    n_test=fig["n_test"],
)
result = compute_figure1(
    spec,
    fig["seed"],
    snakemake.params.learner_params,
    eps=snakemake.params.eps,
    grid=fig["grid"],
    noise_value=fig["noise_value"],
)
save_npz(snakemake.output.data, **result)
panels = figure1_panels(result, list(fig["learners"]))
for p in panels:
    log.info("%s", p["title"])
plot_selection_panels(
    panels, result["primitives"][:, :2], (0, 1, 0, 1), snakemake.output.png, snakemake.output.pdf
)
