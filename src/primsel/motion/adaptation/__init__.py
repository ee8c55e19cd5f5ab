"""Adapting a primitive's path to a new problem (paper V.B), compiled with numba.

The paper: discretise the path at resolution e, collision-check it against the new problem;
if a configuration collides, perturb "the configurations in collision" with zero-mean
Gaussian noise (std 5 degrees per joint) and repeat until the path is free or the cutoff is
reached; the cost of a (primitive, problem) pair is the failure rate over 100 trials.

Perturbing single configurations (the literal reading) is ill-posed: because 5 degrees > e
the dense path grows ~4x per round and every failure is a length-cap failure within a few
rounds (measured on a prototype). We read "perturb the configurations in collision" as a
**smooth local deformation**, one trial being:

1. Control points ``C`` = the primitive path densified at e (``n`` points). The start
   ``C[0]`` and goal ``C[n-1]`` never move.
2. Segment i joins ``C[i]`` and ``C[i+1]``; it is discretised into
   ``k_i = max(1, ceil(max_j |C[i+1,j] - C[i,j]| / e))`` configurations
   ``C[i] + (t/k_i)(C[i+1]-C[i])``, t = 0..k_i-1 (the dense path is all of them + the goal).
   Segment i *collides* when any of its configurations does.
3. Round 0: check every segment; no collision -> success after 0 rounds.
4. Each round r = 1..max_rounds:
   a. every maximal run of colliding segments a..b-1 is the control-point range [a, b];
      ranges are taken in order and merged while ``next_a - current_b < merge_gap``;
   b. for each range, in order, draw one displacement ``delta ~ N(0, sigma^2 I_n)`` for the
      robot's n joints (n counter-based normals: the pairs at ``counter``, ``counter + 2``, ..
      of ceil(n/2) Box-Muller pairs, the last pair's second normal unused for odd n, the
      counter then advanced by 2 ceil(n/2); for the paper's 4 links the pairs at ``counter``
      and ``counter + 2``, advanced by 4), add ``w * delta`` to ``C[a-taper .. b+taper]``
      (clipped to ``1 .. n-2``) with ``w = 1`` on [a, b] and the cosine taper
      ``w = (1 + cos(pi d / (taper+1))) / 2`` at distance d = 1..taper outside it, then clamp
      to the joint limits. Displacements accumulate on C (a random walk), and the dense path
      is rebuilt from C, so nothing ratchets;
   c. re-discretise the segments whose end points moved (re-densify where neighbours are now
      farther apart than e); if the dense path is longer than ``length_cap x`` its initial
      length the trial fails (cap hit);
   d. re-check only those segments; no colliding segment -> success after r rounds.
5. After ``max_rounds`` rounds without success the trial fails (or earlier, when the opt-in
   wall-clock limit ``time_limit_s`` is exceeded; that mode is not reproducible).

``n_checks`` counts configuration checks (every configuration of every re-checked segment:
the checks run as vectorised batches, without early exit). The random numbers of a trial
depend only on (seed, stream, problem id, primitive id, trial index) through
:mod:`primsel.motion.rng`, so results do not depend on how pairs are sharded nor on the
numba thread count.

Modules
-------
params       :class:`AdaptParams` (validated, frozen) and the defaults
packing      the loop's grouped inputs and outputs (named tuples of arrays)
seam         what a robot supplies to the loop: compiled operations dispatched on its kernel
             type (exact and batch checks, certification, scenes) and a numpy oracle
loop         the one trial loop (numba): segment checks, one trial, the parallel drivers
arm_robot    the planar arm as a robot of the loop (4-link and n-link batch checks)
batch        the planar arm's compiled batch collision check (single precision, exact flags)
driver       :func:`failure_rates` and :func:`adapt_once`, the Python entry points
reference    the same procedure in plain numpy, for any robot; tests check the two agree
calibration  :func:`adaptation_diagnostics`: length cap, round budget, rate histogram
"""

from primsel.motion.adaptation.calibration import adaptation_diagnostics
from primsel.motion.adaptation.driver import adapt_once, failure_rates
from primsel.motion.adaptation.params import DEFAULT_MAX_ROUNDS, DEFAULT_PARAMS, AdaptParams

__all__ = [
    "DEFAULT_MAX_ROUNDS",
    "DEFAULT_PARAMS",
    "AdaptParams",
    "adapt_once",
    "adaptation_diagnostics",
    "failure_rates",
]
