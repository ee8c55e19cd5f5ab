"""Sweeps of the motion study's adaptation settings (not from the paper): a cell's settings.

A cell of a motion sweep is the main study's first seed with one setting changed
(:func:`motion_cell_setup`), its data kept to the first ``n_train`` training and ``n_test``
test problems (the costs are the expensive part). :mod:`primsel.study_settings` resolves
it like every motion setting, so a cell shares the study's problems and library, and the
cell at the study's own value shares the study's costs (pairs and trials are keyed by
problem, primitive and trial, so the first problems' costs are the same wherever they are
computed); :func:`primsel.sweeps.cells.evaluate_cell` then fits and evaluates the sweep's
learners.

Sweepable: the adaptation settings ``max_rounds`` (the budget), ``sigma_deg``, ``taper``,
``merge_gap``, ``length_cap``; ``n_trials`` (trials per pair); ``edges_per_problem`` (|D|).
The costs go through the motion domain (:mod:`primsel.motion.domain`); an adaptation setting
counts only where the domain reads it (:data:`primsel.motion.domain.ADAPT_KEYS`: the
point robot reads ``max_rounds`` and ``length_cap`` of these), which the config check
enforces.
"""

from __future__ import annotations

ADAPT_PARAMS = ("max_rounds", "sigma_deg", "taper", "merge_gap", "length_cap")
MOTION_SWEEPABLE = (*ADAPT_PARAMS, "n_trials", "edges_per_problem")
#: Sweep parameters taking integers (the config checks refuse other values for them).
INTEGER_PARAMS = ("max_rounds", "taper", "merge_gap", "n_trials", "edges_per_problem")


def motion_cell_setup(
    param: str, value, adapt: dict, n_trials: int, edges_per_problem: int
) -> tuple[dict, int, int]:
    """(adapt settings, n_trials, edges_per_problem) of one cell: the study's, param = value.

    Parameters
    ----------
    param : str
        One of :data:`MOTION_SWEEPABLE`.
    value : float or int
        The cell's value; cast to int for :data:`INTEGER_PARAMS`.
    adapt : dict
        The study's adaptation settings (``motion.adapt``; not modified).
    n_trials : int
        The study's trials per pair.
    edges_per_problem : int
        The study's edges per training problem (|D| / n_train).

    Returns
    -------
    adapt : dict
        A copy of ``adapt``, with ``param`` set when it is an adaptation setting.
    n_trials : int
    edges_per_problem : int

    Raises
    ------
    ValueError
        If ``param`` is not sweepable, or an integer parameter gets a non-integral value.
    """
    if param not in MOTION_SWEEPABLE:
        raise ValueError(
            f"unknown motion sweep parameter {param!r}; allowed: {', '.join(MOTION_SWEEPABLE)}"
        )
    if param in INTEGER_PARAMS:
        if float(value) != int(value):
            raise ValueError(f"{param} takes integers, got {value!r}")
        value = int(value)
    adapt = dict(adapt)
    if param in ADAPT_PARAMS:
        adapt[param] = value
    elif param == "n_trials":
        n_trials = value
    else:
        edges_per_problem = value
    return adapt, int(n_trials), int(edges_per_problem)


__all__ = ["ADAPT_PARAMS", "INTEGER_PARAMS", "MOTION_SWEEPABLE", "motion_cell_setup"]
