"""The difficulty study's planner measurements and combined rows."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from primsel.extensions.difficulty import (
    level_rows,
    planner_level_row,
    planner_runs,
    planner_summary,
)
from primsel.motion.arm import Arm
from primsel.motion.domain import as_domain
from primsel.motion.problems import Problem, ProblemSampler


def test_planner_runs_solve_a_free_and_a_blocked_problem_with_certified_paths():
    arm = Arm.with_links(5)
    domain = as_domain(arm)
    free = Problem(np.zeros((0, 2)), np.zeros(0))
    blocked = Problem(np.array([[0.0, 0.8]]), np.array([0.15]))  # on the straight sweep
    rows = planner_runs([free, blocked], domain, 0, rrtconnect_cap_s=2.0, prmstar_time_s=0.2)
    assert [r["problem_id"] for r in rows] == [0, 1]
    for r in rows:
        assert r["rrtconnect_solved"] and r["prmstar_solved"]
        assert 0 < r["rrtconnect_s"] < 2.0
    straight = float(np.linalg.norm(arm.goal_q - arm.start_q))
    assert rows[0]["rrtconnect_length"] == pytest.approx(straight)
    assert rows[1]["prmstar_length"] > straight  # the disc forces a detour


def test_the_same_seed_plans_the_same_paths():
    sampler = ProblemSampler(arm=Arm.with_links(7), min_obstacles=4, max_obstacles=6)
    problems = sampler.sample_many(0, "test", range(2))
    domain = as_domain(sampler.arm)
    a = planner_runs(problems, domain, 3, rrtconnect_cap_s=2.0, prmstar_time_s=0.05)
    b = planner_runs(problems, domain, 3, rrtconnect_cap_s=2.0, prmstar_time_s=0.05)
    assert [r["rrtconnect_length"] for r in a] == [r["rrtconnect_length"] for r in b]


def test_planner_summary_counts_an_unsolved_problem_at_its_cap():
    rows = [
        {"rrtconnect_s": s, "rrtconnect_solved": ok, "prmstar_solved": p}
        for s, ok, p in ((0.001, True, True), (0.003, True, False), (5.0, False, False))
    ]
    out = planner_summary(rows)
    assert out["n_problems"] == 3 and out["rrtconnect_solved"] == 2
    assert out["rrtconnect_mean_s"] == pytest.approx((0.001 + 0.003 + 5.0) / 3)
    assert out["rrtconnect_median_s"] == 0.003 and out["rrtconnect_max_s"] == 5.0
    assert out["prmstar_solve_rate"] == pytest.approx(1 / 3)
    with pytest.raises(ValueError, match="no planner runs"):
        planner_summary([])


def test_level_rows_keep_every_selector_and_the_level():
    table = pd.DataFrame(
        {
            "method": ["euclidean", "constant"],
            "from_paper": [True, False],
            "test_loss": [0.2, 0.1],
            "test_loss_lo": [0.15, 0.08],
            "test_loss_hi": [0.25, 0.12],
            "test_accuracy": [0.5, 0.6],
        }
    )
    spec = {"n_links": 7, "min_obstacles": 4, "max_obstacles": 12}
    rows = level_rows("links7", spec, table)
    assert [r["method"] for r in rows] == ["euclidean", "constant"]
    assert rows[1]["n_links"] == 7 and rows[1]["clutter"] == 0.0
    assert rows[0]["test_loss_hi"] == 0.25 and not rows[1]["from_paper"]
    row = planner_level_row(
        "links7", {"n_problems": 3}, {"seconds_per_check": 2e-8, "trials_per_second": 500.0}
    )
    assert row["checks_per_second"] == pytest.approx(5e7)
    assert row["adapt_attempt_s"] == pytest.approx(2e-3)
    assert math.isnan(planner_level_row("x", {}, {})["checks_per_second"])
