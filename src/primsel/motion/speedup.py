"""The speedup of retrieval and adaptation with fallback to planning (paper V.B).

The paper's figure: T = (1 - f) t_adapt + f t_plan with nominal times (0.1 s adaptation,
1 s planning), f the failure rate of the selected primitive. Beside it the same formula with
measured times: the mean adaptation time of the selected pair (its mean configuration checks
per trial at the measured seconds per check) and the measured planning time.
"""

from __future__ import annotations

import numpy as np


def selected_failure_and_adapt_time(
    selected, test_cost, test_mean_checks, seconds_per_check: float
) -> tuple[float, float]:
    """Mean failure rate and measured adaptation time of one selector's choices.

    Parameters
    ----------
    selected : (n,) int array
        The chosen primitive of every test problem.
    test_cost : (n, k) array
        Failure rates of every (test problem, primitive) pair.
    test_mean_checks : (n, k) array
        Mean configuration checks per trial of every pair.
    seconds_per_check : float
        Measured wall time of one configuration check.

    Returns
    -------
    failure_rate : float
        f, the mean failure rate of the selected pairs.
    adapt_seconds : float
        Mean measured time of one adaptation attempt of the selected pairs.
    """
    rows = np.arange(len(selected))
    selected = np.asarray(selected, dtype=np.int64)
    f = float(np.asarray(test_cost)[rows, selected].mean())
    t = float(np.asarray(test_mean_checks)[rows, selected].mean() * seconds_per_check)
    return f, t


def speedup_rows(
    learners, fail_rates, adapt_seconds, plan_seconds, nominal_adapt_s, nominal_plan_s
) -> list[dict]:
    """Expected online time per query with fallback to planning, and the speedup.

    Parameters
    ----------
    learners : sequence of str
        Row order.
    fail_rates, adapt_seconds : mapping of str to float
        Per learner: f and the measured mean adaptation time of its selections.
    plan_seconds : float
        Measured planning time (the fallback).
    nominal_adapt_s, nominal_plan_s : float
        The paper's nominal times.

    Returns
    -------
    list of dict
        One row per learner: ``failure_rate``, ``expected_s_nominal`` and
        ``speedup_nominal`` (the paper's formula), ``adapt_s_measured``, ``plan_s_measured``,
        ``expected_s_measured`` (mean over queries of t_adapt + f t_plan) and
        ``speedup_measured``.
    """
    rows = []
    for name in learners:
        f = float(fail_rates[name])
        t_nominal = (1 - f) * nominal_adapt_s + f * nominal_plan_s
        t_measured = float(adapt_seconds[name]) + f * plan_seconds
        rows.append(
            {
                "learner": name,
                "failure_rate": f,
                "expected_s_nominal": t_nominal,
                "speedup_nominal": nominal_plan_s / t_nominal,
                "adapt_s_measured": float(adapt_seconds[name]),
                "plan_s_measured": float(plan_seconds),
                "expected_s_measured": t_measured,
                "speedup_measured": plan_seconds / t_measured,
            }
        )
    return rows
