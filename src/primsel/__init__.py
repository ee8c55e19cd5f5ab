"""primsel: learning problem-space metrics for motion primitive selection.

Library code only (no Snakemake): datasets, the near/far split, the metric
learners, evaluation, and the motion-study substrate (arm geometry, OMPL
planning, the adaptation kernel).
"""

__version__ = "0.1.0"
