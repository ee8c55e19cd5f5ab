"""What the study adds beyond the paper; every result built from here is marked as such.

Modules
-------
adaptation_sweep the data of the motion sweeps of adaptation settings
online           the measured select -> adapt -> plan pipeline: run loops, planners,
                 statistics (docs/online.md; its Markdown and figure: primsel.report.online)
fair_speedup     speedups that do not hold by construction: first solution against first
                 solution, equal path length, the paper's formula; with intervals
difficulty       the difficulty study: planners per level, the combined rows
difficulty_online  its online comparison of pipelines and planners per level, crossovers
                 (docs/difficulty.md; its Markdown: primsel.report.difficulty)
"""
