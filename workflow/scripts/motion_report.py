"""Render the adaptation report and its histogram from the diagnostics files."""

from primsel.io import read_json, write_text
from primsel.motion.adaptation.calibration import join_timings
from primsel.report.motion import adaptation_report_markdown, plot_rate_histogram
from primsel.runtime import setup_logging

log = setup_logging(snakemake.log[0])
diag = join_timings(read_json(snakemake.input.data), read_json(snakemake.input.timing))
write_text(snakemake.output.report, adaptation_report_markdown(diag))
plot_rate_histogram(diag, snakemake.output.png, snakemake.output.pdf)
