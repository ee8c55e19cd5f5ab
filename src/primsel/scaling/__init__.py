"""The library-size scaling study of the motion study (not in the paper).

A size-s library is the first s primitives of one planned pool; each size is a motion
setting of its own (``motion.scaling``, resolved by :mod:`primsel.study_settings`), built by
the motion study's own data and fit rules. This package measures what the size changes.

Modules
-------
selection_time  every size's test losses with paired intervals and selection time per
                query, the linear time model a + b k and where two selectors cross over

The Markdown is in :mod:`primsel.report.scaling` (the figure: :mod:`primsel.report.plots`).
"""
