"""Rendering: tables, figures and Markdown built from the data files of a run.

Nothing here computes a result; a change of wording or layout reruns only the report jobs.

Modules
-------
tables       the result tables (Tables I-III): aggregation, Markdown, the paper's numbers
plots        every figure (matplotlib, byte-stable)
motion       the motion study's reports: adaptation report, Figure 2, speedup
motion_run   what a motion run's library and cost matrices are made of
baselines    Table III beside the selectors a user would pick instead
topk         top-k retrieval with fallback
online       the measured online pipeline (:mod:`primsel.online`)
scaling      the library-size scaling study (:mod:`primsel.scaling`)
difficulty   the difficulty study (:mod:`primsel.difficulty`)
sweeps       the parameter sweeps (:mod:`primsel.sweeps`)
conclusions  which selector to pick, stated from the tables
summary      the results summary of a run
"""
