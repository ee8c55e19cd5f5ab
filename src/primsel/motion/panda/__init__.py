"""A Franka Emika Panda among MotionBenchMaker's scenes (not from the paper).

The vendored data (``data/motionbenchmaker/``, :mod:`.data`), the robot's arrays from its
URDF and SRDF (:mod:`.robot`), the problems from their MoveIt YAML (:mod:`.scenes`), the
compiled kinematics (:mod:`.kinematics`) and an independent numpy check (:mod:`.oracle`).
Design: ``docs/motionbenchmaker.md``.
"""
