"""primsel: learning problem-space metrics for motion primitive selection.

Library code only (no Snakemake): datasets, the near/far split, the metric
learners, evaluation, and the motion-study substrate (arm geometry, OMPL
planning, the adaptation kernel).
"""

from primsel.compiled import use_source_keyed_cache

__version__ = "0.1.0"

# before any compiled module: numba's cache keyed by the sources it compiles from
use_source_keyed_cache()
