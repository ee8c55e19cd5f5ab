"""The measured online pipeline: select, adapt once, plan from scratch on failure.

Not in the paper.  The paper's five-fold speedup is a formula with nominal times (0.1 s per
adaptation, 1 s per plan); this package runs the pipeline and times every stage per problem
(docs/online.md):

1. **select** a primitive (one query, wall time of the call);
2. **adapt** it once (the domain's ``adapt_once``: one trial with the study's round budget,
   the domain's ``adapt_params``);
3. on failure, **plan from scratch** with :func:`primsel.motion.planning.plan` (PRM* for
   ``plan_time_s``, the paper's baseline, or RRTConnect to its first solution).

The robot is a motion domain (:mod:`primsel.motion.domain`); the collision-count selectors
(Lightning, the full scan) run on the planar_arm domain only.

Modules
-------
pipeline  the selection adapters and the run loop (:func:`run_online`, with a PRM* or an
          RRTConnect fallback)
planners  the planners: the fallback, :func:`run_planner_baseline` for planning the same
          problems from scratch, :func:`run_cost_threshold` for PRM* run to a path length
stats     the summary statistics of the runs, with paired bootstrap intervals
study     one method on a motion study's data (:func:`run_method`, a workflow job)
fair_speedup  speedups that do not hold by construction: first solution against first
          solution, equal path length, the paper's formula, the race against RRTConnect;
          with intervals (the difficulty and MotionBenchMaker comparisons use them)
repair    Lightning's repair: the blocked stretches of a stored path replanned with
          RRTConnect, every other waypoint kept, then shortcut and certified
race      the library side (top k, adapted and/or repaired) against RRTConnect from
          scratch on two cores; the first certified path wins
scratch   planning from scratch in a child process, the race's second side
comparison  one motion setting's comparison (a difficulty level, a MotionBenchMaker
          scenario, the main study's races): the best selectors' pipelines and races, the
          planners on the same problems, fair speedups, crossovers, race verdicts

The Markdown and the figure of the results are in :mod:`primsel.report.online`.
"""

from primsel.online.pipeline import (
    PLANNERS,
    make_select_fn,
    plan_seed,
    run_online,
    run_planner_baseline,
)
from primsel.online.planners import run_cost_threshold
from primsel.online.stats import (
    SUMMARY_SETS,
    online_rows,
    online_summary,
    speedup_interval,
    summarize,
)
from primsel.online.study import run_method, study_inputs

__all__ = [
    "PLANNERS",
    "SUMMARY_SETS",
    "make_select_fn",
    "online_rows",
    "online_summary",
    "plan_seed",
    "run_cost_threshold",
    "run_method",
    "run_online",
    "run_planner_baseline",
    "speedup_interval",
    "study_inputs",
    "summarize",
]
