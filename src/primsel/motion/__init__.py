"""The motion study's substrate (paper V.B): arm, problems, PRM* planning, adaptation.

Modules
-------
arm                   4-link planar arm, kinematics, exact segment-circle collisions (numba)
problems              obstacle problems, keyed sampler, grid features, .npz packing
planning              OMPL PRM* library planning with an exact motion validator
adaptation            the compiled adaptation kernel: failure_rates, adapt_once, diagnostics
adaptation_reference  the same procedure in plain numpy (test oracle, budget calibration)
rng                   counter-based random numbers identical in numba and numpy

Submodules are imported lazily by the caller (``from primsel.motion.adaptation import ...``)
so that importing the package does not compile kernels or import OMPL.
"""
