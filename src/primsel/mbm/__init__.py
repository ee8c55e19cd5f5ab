"""The motion study on MotionBenchMaker's Franka Panda problems (not from the paper).

Each scenario is a motion setting of the ``panda_mbm`` domain
(:mod:`primsel.motion.panda.domain`, :func:`primsel.study_settings.mbm_motion`), built by
the motion study's own steps; :mod:`.tables` gathers the scenarios' results into the
study's tables, :mod:`primsel.report.mbm` writes its summary.
"""
