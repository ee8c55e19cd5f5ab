"""A Franka Emika Panda among MotionBenchMaker's scenes (not from the paper).

The vendored data (``data/motionbenchmaker/``, :mod:`.data`), the robot's arrays from its
URDF and SRDF (:mod:`.robot`), the problems from their MoveIt YAML (:mod:`.scenes`), the
compiled kinematics (:mod:`.kinematics`), exact configuration check (:mod:`.checks`) and
motion certificate (:mod:`.certify`), an independent numpy check (:mod:`.oracle`), the
robot behind the trial loop's seam (:mod:`.loop_robot`), and the motion domain
``panda_mbm`` (:mod:`.domain`) with its splits (:mod:`.splits`), features
(:mod:`.features`) and array packing (:mod:`.packing`). Design:
``docs/motionbenchmaker.md``.
"""
