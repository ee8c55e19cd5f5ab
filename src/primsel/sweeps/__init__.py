"""Parameter sweeps: one parameter varied over a list of values, one *cell* per value.

Synthetic sweeps (``sweeps:``) vary the near/far tolerance, a dataset parameter or a
learner's hyper-parameter; motion sweeps (``motion_sweeps:``; not in the paper) vary an
adaptation setting of the motion study.

Modules
-------
cells       the mechanism both share: a cell's settings and data, fitting and evaluating
            its learners, the sweep's table
adaptation  a motion sweep's cell: the main study's first seed with one adaptation
            setting changed (its data are computed by the motion study's rules)

The Markdown is in :mod:`primsel.report.sweeps` (the figure: :mod:`primsel.report.plots`).
"""
