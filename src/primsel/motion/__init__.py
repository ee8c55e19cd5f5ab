"""The motion study's substrate (paper V.B): arm, problems, PRM* planning, adaptation.

Modules
-------
domain                the seam: the MotionDomain protocol the study uses, make_domain
planar_arm            the paper's domain: the arm below as a MotionDomain (motion.domain),
                      with the arm's obstacle sampler
point_robot           a second domain: a point robot among the same discs (not in the paper)
disc_domain           what both domains of disc problems share: features, packing, summaries
study                 the pipeline steps the workflow scripts call (domain-agnostic):
                      problem pools, planning shards, the library
costs                 the cost steps: failure-rate shards of (problem, primitive) pairs and
                      the study's data file (domain-agnostic)
arm                   the 4-link planar arm (Arm: link lengths, start, goal, planning space)
geometry              the arm's constants, polynomial sin/cos, kinematics, numpy
                      segment-circle tests
collision             the arm's compiled (numba) collision checks: configurations, motions,
                      densified paths
problems              disc problems and their keyed draw
features              the problems' grid features (distance to the nearest obstacle)
problem_files         problems and paths as arrays for .npz files
planning              OMPL PRM* library planning with an exact motion validator
adaptation            package: the one trial loop (failure_rates, adapt_once), the seam a
                      robot supplies its checks through, the planar arm's checks, the numpy
                      reference (test oracle) and diagnostics (budget calibration)
point_checks          the point robot's exact checks, in numpy and for the trial loop
rng                   counter-based random numbers identical in numba and numpy
panda                 package: the Franka Emika Panda on MotionBenchMaker's problems (not in
                      the paper): vendored data, model, exact check, certificate, its seam

Submodules are imported lazily by the caller (``from primsel.motion.adaptation import ...``)
so that importing the package does not compile kernels or import OMPL.
"""
