"""The difficulty study's summary: the fair speedups of the best learned metric."""

import pandas as pd

from primsel.report.difficulty import crossover_statement, fair_speedup_rows


def _row(comparison, problems, method, reference, speedup, lower_bound=False, rate=float("nan")):
    return {
        "level": "links7",
        "comparison": comparison,
        "problems": problems,
        "method": method,
        "reference": reference,
        "speedup": speedup,
        "speedup_lo": speedup - 0.1,
        "speedup_hi": speedup + 0.1,
        "lower_bound": lower_bound,
        "reference_success_rate": rate,
    }


def test_the_fair_speedups_are_the_metrics_pipelines_with_their_bounds(tmp_path):
    speedups = pd.DataFrame(
        [
            _row("first_solution", "all", "lmnn_local+rrtconnect", "rrtconnect", 0.5),
            _row("first_solution", "all", "cost_ridge+rrtconnect", "rrtconnect", 0.7),
            _row("equal_length", "with_target", "lmnn_local+prmstar", "prmstar", 3.0, True, 0.8),
            _row("equal_length", "adapted", "lmnn_local+prmstar", "prmstar", 9.0, True, 0.9),
            _row("equal_length", "with_target", "lmnn_local+prmstar", "bitstar", 2.0, False, 1.0),
            _row("formula_nominal", "all", "lmnn_local+prmstar", "prmstar", 4.0),
            _row("vs_fullscan", "all", "lmnn_local+prmstar", "fullscan+prmstar", 1.5),
        ]
    )
    # through a CSV, as the summary rule reads it
    speedups.to_csv(tmp_path / "s.csv", index=False)
    speedups = pd.read_csv(tmp_path / "s.csv")
    cross = pd.DataFrame(
        [
            {"level": "links7", "role": "metric", "selector": "lmnn_local"},
            {"level": "links7", "role": "predictor", "selector": "cost_ridge"},
        ]
    )
    rows = fair_speedup_rows(speedups, cross)
    assert [(r[1][:3], r[3]) for r in rows] == [
        ("(a)", "rrtconnect"),
        ("(b)", "prmstar"),
        ("(b)", "bitstar"),
        ("(c)", "prmstar"),
    ]
    assert rows[0][4] == "0.50x [0.40, 0.60]"
    assert rows[1][4] == ">= 3.00x [2.90, 3.10]" and rows[1][5] == "0.80"
    assert rows[2][4] == "2.00x [1.90, 2.10]"
    assert rows[3][5] == ""


def _cross(level, role, selector, rrt, scan):
    return {
        "level": level,
        "role": role,
        "selector": selector,
        **{f"vs_rrtconnect{k}": v for k, v in (("", rrt), ("_lo", rrt - 0.1), ("_hi", rrt + 0.1))},
        **{f"vs_fullscan{k}": v for k, v in (("", scan), ("_lo", scan - 0.1), ("_hi", scan + 0.1))},
        "beats_rrtconnect": rrt - 0.1 > 1.0,
        "beats_fullscan": scan - 0.1 > 1.0,
    }


def test_the_crossover_statement_names_the_first_level_for_each_reference():
    cross = pd.DataFrame(
        [
            _cross("paper", "metric", "lmnn_local", 0.9, 1.0),
            _cross("paper", "predictor", "cost_ridge", 0.9, 0.9),
            _cross("links7", "metric", "lmnn_local", 0.9, 1.5),
            _cross("links7", "predictor", "cost_ridge", 0.9, 0.9),
            _cross("links10", "metric", "kissme_local", 2.0, 3.0),
            _cross("links10", "predictor", "cost_ridge", 0.9, 0.9),
        ]
    )
    metric, predictor = crossover_statement(cross).splitlines()
    assert metric == (
        "* The best learned metric beats RRTConnect from scratch first at level `links10` "
        "(KISSME local, 2.00x [1.90, 2.10]); it beats the full scan's pipeline first at level "
        "`links7` (LMNN local, 1.50x [1.40, 1.60])."
    )
    assert predictor.startswith("* At no level does the best cost predictor beat RRTConnect")
    assert predictor.endswith(", and at no level the full scan's pipeline with the same fallback.")
