"""The difficulty study's planner measurements and combined rows."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from primsel.difficulty.levels import (
    is_main_study,
    level_motion,
    level_rows,
    planner_level_row,
    planner_rows,
    planner_summary,
    same_domain,
)

CONFIG = yaml.safe_load((Path(__file__).parents[2] / "config.yaml").read_text())


def test_planner_rows_pair_the_two_planners_problem_by_problem():
    rrt = {"problem_id": np.array([0, 1]), "total_s": np.array([0.002, 5.0]),
           "success": np.array([True, False])}  # fmt: skip
    prm = {"problem_id": np.array([0, 1]), "total_s": np.array([1.0, 1.0]),
           "success": np.array([True, True])}  # fmt: skip
    rows = planner_rows(rrt, prm)
    assert rows == [
        {"problem_id": 0, "rrtconnect_solved": True, "rrtconnect_s": 0.002, "prmstar_solved": True},
        {"problem_id": 1, "rrtconnect_solved": False, "rrtconnect_s": 5.0, "prmstar_solved": True},
    ]
    with pytest.raises(ValueError, match="same problems"):
        planner_rows(rrt, {**prm, "problem_id": np.array([0, 2])})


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


def test_a_level_is_the_study_with_its_arm_and_obstacles():
    motion = CONFIG["motion"]
    lv = level_motion(motion, {"n_links": 7, "min_obstacles": 4, "max_obstacles": 12, "x": 1})
    assert lv["arm"] == {"n_links": 7}
    assert lv["problems"] == {**motion["problems"], "min_obstacles": 4, "max_obstacles": 12}
    assert lv["adapt"] == motion["adapt"] and lv["planning"] == motion["planning"]


def test_the_shipped_paper_level_is_the_main_study_and_the_long_arms_are_not():
    motion, levels = CONFIG["motion"], CONFIG["difficulty"]["levels"]
    assert {name for name, lv in levels.items() if is_main_study(lv)} == {"paper"}
    assert same_domain(motion, level_motion(motion, levels["paper"]))
    for name in ("links7", "links10"):
        assert not same_domain(motion, level_motion(motion, levels[name]))
