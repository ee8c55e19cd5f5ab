"""Diagnostics of the adaptation procedure: length cap, round budget calibration, histogram.

The budget calibration times the plain numpy reference
(:mod:`primsel.motion.adaptation.reference`): the rounds it performs in the paper's 0.1 s
cutoff are what "a straightforward implementation" does in that time.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from primsel.motion.adaptation.arm_robot import DEFAULT_ROBOT
from primsel.motion.adaptation.driver import failure_rates
from primsel.motion.adaptation.params import DEFAULT_PARAMS, AdaptParams
from primsel.motion.adaptation.reference import failure_rates_reference
from primsel.motion.adaptation.seam import LoopRobot
from primsel.motion.problems import Problem

#: Keys of ``diag["budget"]`` that are wall-time measurements (saved apart from the rest).
BUDGET_TIMING_KEYS = (
    "kernel_seconds_per_check_one_thread",
    "kernel_seconds_per_round_wall",
    "kernel_threads",  # the job's thread count: differs between a 1- and a 2-core run
    "projected_full_study_seconds",
    "reference_failure_seconds_at_default",
    "reference_rounds_in_cutoff",
    "reference_seconds_per_round",
)


def split_timings(diag: dict) -> tuple[dict, dict]:
    """(diagnostics without wall times, the wall times): the first is reproducible.

    Parameters
    ----------
    diag : dict
        :func:`adaptation_diagnostics`'s result (not modified).

    Returns
    -------
    rates : dict
        ``diag`` with the :data:`BUDGET_TIMING_KEYS` removed from ``diag["budget"]``.
    timing : dict
        Those keys and their values (the ones present).
    """
    budget = dict(diag["budget"])
    timing = {k: budget.pop(k) for k in BUDGET_TIMING_KEYS if k in budget}
    return {**diag, "budget": budget}, timing


def join_timings(rates: dict, timing: dict) -> dict:
    """The inverse of :func:`split_timings`: the diagnostics with their wall times back.

    Parameters
    ----------
    rates : dict
        ``adaptation_diagnostics.json`` (the reproducible part).
    timing : dict
        ``adaptation_timing.json`` (the wall times).

    Returns
    -------
    dict
        The diagnostics as :func:`adaptation_diagnostics` returned them.
    """
    return {**rates, "budget": {**rates["budget"], **timing}}


def adaptation_diagnostics(
    paths: Sequence[np.ndarray | None],
    problems: Sequence[Problem],
    pair_problem_ids,
    pair_primitive_ids,
    *,
    n_trials: int = 100,
    seed: int = 0,
    stream: str = "diagnostics",
    params: AdaptParams = DEFAULT_PARAMS,
    budgets: Sequence[int] = (10, 25, 50, 100, 150, 200),
    caps: Sequence[float] = (1.5, 2.0, 3.0, 4.0, 8.0),
    reference_pairs: int = 8,
    reference_trials: int = 5,
    paper_cutoff_s: float = 0.1,
    full_study_pairs: int = 60_000,
    n_cores: int = 2,
    robot: LoopRobot = DEFAULT_ROBOT,
) -> dict:
    """Data for the adaptation report: cap, budget calibration and rate histogram.

    One run with the largest budget and no length cap gives, per trial, the success round and
    the largest dense-length ratio reached; since a trial's random numbers do not depend on
    the budget or the cap, the outcome under any smaller budget B and cap c follows exactly:
    success iff it succeeded by round B without exceeding c.

    Parameters
    ----------
    paths, problems, pair_problem_ids, pair_primitive_ids
        The pairs, as in :func:`primsel.motion.adaptation.failure_rates`.
    n_trials : int
        Trials per colliding pair.
    seed : int
        Seed of the random numbers.
    stream : str
        Name of the random stream.
    params : AdaptParams
        The adaptation parameters; ``params.max_rounds`` is the default budget.
    budgets : sequence of int
        Round budgets to evaluate (``params.max_rounds`` is always added).
    caps : sequence of float
        Length caps to evaluate at the default budget.
    reference_pairs : int
        Colliding pairs on which the numpy reference's time per round is measured.
    reference_trials : int
        Trials per pair of that measurement.
    paper_cutoff_s : float
        The paper's wall-clock cutoff per trial.
    full_study_pairs : int
        Pairs of the full study, for the projected run time.
    n_cores : int
        Cores of the projected run time.
    robot : LoopRobot
        The robot (default the paper's arm).

    Returns
    -------
    dict
        Plain dicts and lists (JSON-serialisable):

        * ``cap``: failure rates with each cap in ``caps`` and without, at
          ``params.max_rounds``;
        * ``budget``: mean rate and graded fraction per budget, and the calibration: seconds
          per round of the straightforward numpy reference, hence the rounds the reference
          performs in ``paper_cutoff_s``, beside the compiled kernel's seconds per round and
          the projected time of the full study (``full_study_pairs`` x ``n_trials`` at the
          measured colliding fraction);
        * ``histogram``: counts of failure rates of the colliding pairs in 10 bins at the
          default budget, with the fractions at 0, strictly between, and at 1;
        * ``rates_all_pairs``, and the counts ``n_pairs``, ``n_colliding``,
          ``colliding_fraction``, ``n_trials``, ``params``.
        Without colliding pairs only the counts are returned.
    """
    budgets = sorted({int(b) for b in budgets} | {int(params.max_rounds)})
    run_params = AdaptParams(
        **{**params.as_dict(), "max_rounds": max(budgets), "length_cap": 1e9, "time_limit_s": None}
    )
    rates, st = failure_rates(
        paths,
        problems,
        pair_problem_ids,
        pair_primitive_ids,
        n_trials=n_trials,
        seed=seed,
        stream=stream,
        params=run_params,
        robot=robot,
        return_trials=True,
    )
    d = st["trials_detail"]
    colliding = np.flatnonzero(st["colliding"])
    n_col = colliding.size
    out: dict = {
        "n_pairs": st["n_pairs"],
        "n_colliding": int(n_col),
        "colliding_fraction": n_col / max(st["n_pairs"], 1),
        "n_trials": n_trials,
        "params": params.as_dict(),
    }
    if n_col == 0:
        return out
    succ = d["success"].reshape(n_col, n_trials)
    rounds = d["rounds"].reshape(n_col, n_trials)
    ratio = d["max_length_ratio"].reshape(n_col, n_trials)
    checks = d["checks"].reshape(n_col, n_trials)

    def rates_at(budget, cap=np.inf):
        ok = succ & (rounds <= budget) & (ratio <= cap)
        return 1.0 - ok.mean(axis=1)

    def summary(r):
        return {
            "mean_rate": float(r.mean()),
            "frac_zero": float(np.mean(r == 0)),
            "frac_one": float(np.mean(r == 1)),
            "frac_graded": float(np.mean((r > 0) & (r < 1))),
        }

    default_b = int(params.max_rounds)
    base = rates_at(default_b)
    out["cap"] = {
        "default_cap": params.length_cap,
        "no_cap": summary(base),
        "per_cap": [
            {
                "cap": float(c),
                **summary(rates_at(default_b, c)),
                "pairs_changed": int(np.sum(rates_at(default_b, c) != base)),
            }
            for c in caps
        ],
        "max_length_ratio_failed": {
            "median": float(np.median(ratio[~(succ & (rounds <= default_b))]))
            if np.any(~(succ & (rounds <= default_b)))
            else None,
            "p99": float(np.quantile(ratio[~(succ & (rounds <= default_b))], 0.99))
            if np.any(~(succ & (rounds <= default_b)))
            else None,
            "max": float(ratio.max()),
        },
    }
    # mean cost of a failed trial at the default budget, in rounds and checks (the kernel
    # keeps running to max(budgets), so scale the checks of long failures by rounds)
    fail_default = ~(succ & (rounds <= default_b))
    per_round_checks = checks.sum() / max(rounds.sum(), 1)
    # calibration with the straightforward reference
    ref_sel = colliding[:reference_pairs]
    pp = np.asarray(pair_problem_ids)[ref_sel]
    pm = np.asarray(pair_primitive_ids)[ref_sel]
    ref_params = AdaptParams(**{**params.as_dict(), "time_limit_s": None})
    _, rst = failure_rates_reference(
        paths,
        problems,
        pp,
        pm,
        n_trials=reference_trials,
        seed=seed,
        stream=stream,
        params=ref_params,
        robot=robot,
    )
    ref_rounds = int(rst["trials_detail"]["rounds"].sum()) if rst["trials"] else 0
    ref_s_per_round = rst["seconds"] / ref_rounds if ref_rounds else float("nan")
    kernel_s_per_round = st["trial_seconds"] / max(int(rounds.sum()), 1)  # wall, all threads
    mean_checks_default = float(
        np.where(rounds <= default_b, checks, per_round_checks * default_b).mean()
    )
    trials_full = full_study_pairs * out["colliding_fraction"] * n_trials
    s_per_check = st["trial_seconds"] / max(int(checks.sum()), 1) * st["n_threads"]
    out["budget"] = {
        "per_budget": [{"budget": b, **summary(rates_at(b))} for b in budgets],
        "default_budget": default_b,
        "success_round_quantiles": {
            q: float(np.quantile(rounds[succ], q)) if succ.any() else None for q in (0.5, 0.9, 0.99)
        },
        "reference_seconds_per_round": ref_s_per_round,
        "reference_rounds_in_cutoff": paper_cutoff_s / ref_s_per_round
        if ref_rounds
        else float("nan"),
        "reference_failure_seconds_at_default": ref_s_per_round * default_b,
        "kernel_seconds_per_round_wall": kernel_s_per_round,
        "kernel_threads": st["n_threads"],
        "checks_per_round": float(per_round_checks),
        "mean_checks_per_trial_at_default": mean_checks_default,
        "kernel_seconds_per_check_one_thread": s_per_check,
        "projected_full_study_seconds": trials_full * mean_checks_default * s_per_check / n_cores,
        "full_study_pairs": full_study_pairs,
        "failed_fraction_at_default": float(fail_default.mean()),
    }
    edges = np.linspace(0.0, 1.0, 11)
    counts, _ = np.histogram(base, bins=edges)
    out["histogram"] = {
        "bin_edges": edges.tolist(),
        "counts": counts.tolist(),
        "rates": base.tolist(),
        **summary(base),
    }
    all_rates = rates.copy()
    all_rates[colliding] = base
    out["rates_all_pairs"] = {
        "mean_rate": float(all_rates.mean()),
        "frac_free": float(np.mean(~st["colliding"] & ~st["endpoint_collisions"])),
    }
    return out
