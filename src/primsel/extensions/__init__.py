"""What the study adds beyond the paper; every result built from here is marked as such.

Modules
-------
collision_count  Lightning-style retrieval and the full collision scan (docs/baselines.md)
retrieval        top-k retrieval with fallback, selection-time models (library scaling)
adaptation_sweep the data of the motion sweeps of adaptation settings
online           the measured select -> adapt -> plan pipeline: run loops, statistics
                 (docs/online.md; its Markdown and figure: primsel.report.online)
"""
