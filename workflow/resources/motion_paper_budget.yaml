# The motion study at the paper's adaptation budget (docs/motion.md, "The round budget"):
#   snakemake --cores 2 --configfile workflow/resources/motion_paper_budget.yaml
# 200 rounds per trial stand for the paper's 0.1 s cutoff: the adaptation report calibrates
# that cutoff in rounds of the straightforward numpy implementation of the procedure. The
# budget sweep adds the paper's budget beside 25, 50 and 100 rounds, so the summary ranks
# the selectors at 25 rounds and at the paper's budget side by side. It writes the same
# results/ as the default run.
motion:
  adapt:
    max_rounds: 200
motion_sweeps:
  adapt_budget:
    values: [25, 50, 100, 200]
