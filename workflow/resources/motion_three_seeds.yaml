# The motion study over three library seeds (docs/predictors.md, "The three-seed motion run"):
#   snakemake --cores 2 --configfile workflow/resources/motion_three_seeds.yaml
# Table III becomes the mean ± std over the seeds, beside the first seed alone.
motion:
  seeds: [0, 1, 2]
