"""Markdown of the MotionBenchMaker study (not from the paper): which selector to pick.

Takes the study's tables (:mod:`primsel.mbm.tables`) and returns Markdown; nothing here
computes a result.
"""

from __future__ import annotations

import pandas as pd

from primsel.report.tables import interval_cell, markdown_table, method_label


def _pct(level: float) -> str:
    return f"{100 * level:.0f} %"


def selector_statement(rows: pd.DataFrame, level: float) -> str:
    """Which selector has the lowest test loss in a scenario, and what its intervals say.

    Parameters
    ----------
    rows : pandas.DataFrame
        One scenario's rows of ``table.csv``.
    level : float
        The intervals' coverage.

    Returns
    -------
    str
        One sentence.
    """
    best = rows.loc[rows["test_loss"].idxmin()]
    parts = [f"lowest test loss: {method_label(best['method'])} ({best['test_loss']:.3f})"]
    for ref in ("euclidean", "constant"):
        if best["method"] == ref:
            continue
        flag = bool(best.get(f"beats_{ref}", False))
        verdict = "below" if flag else "not below"
        parts.append(f"its {_pct(level)} interval of the difference is {verdict} {ref}'s")
    return "; ".join(parts) + "."


def mbm_markdown(losses: pd.DataFrame, scenarios: pd.DataFrame, level: float) -> str:
    """The summary section: per scenario, the library, the costs, the selectors.

    Parameters
    ----------
    losses : pandas.DataFrame
        ``results/mbm/table.csv``.
    scenarios : pandas.DataFrame
        ``results/mbm/scenarios.csv``.
    level : float
        The intervals' coverage.

    Returns
    -------
    str
        Markdown.
    """
    out = [
        "## MotionBenchMaker: the Franka Panda (not from the paper)",
        "",
        "Each scenario's problems are split into library candidates, training and test "
        "problems; a problem selects within its own scenario's library "
        "(docs/motionbenchmaker.md).",
        "",
    ]
    header = ["scenario", "library (solved / planned)", "test mean failure rate", "graded"]
    rows = [
        [
            r["scenario"],
            f"{r['library_size']} ({r['candidates_solved']} / {r['candidates_planned']})",
            f"{r['test_mean_rate']:.3f}",
            f"{r['test_graded_fraction']:.2f}",
        ]
        for r in scenarios.to_dict("records")
    ]
    out += [markdown_table(header, rows), ""]
    header = ["scenario", "method", f"test loss [{_pct(level)}]", "vs Euclidean", "vs constant"]
    rows = []
    for r in losses.to_dict("records"):
        rows.append(
            [
                r["scenario"],
                method_label(r["method"]),
                interval_cell(r["test_loss"], r["test_loss_lo"], r["test_loss_hi"]),
                interval_cell(
                    r["diff_vs_euclidean"],
                    r["diff_vs_euclidean_lo"],
                    r["diff_vs_euclidean_hi"],
                    sign="+",
                ),
                interval_cell(
                    r["diff_vs_constant"],
                    r["diff_vs_constant_lo"],
                    r["diff_vs_constant_hi"],
                    sign="+",
                ),
            ]
        )
    out += [markdown_table(header, rows), ""]
    for scenario, group in losses.groupby("scenario", sort=False):
        out.append(f"- **{scenario}**: {selector_statement(group, level)}")
    return "\n".join(out) + "\n"


__all__ = ["mbm_markdown", "selector_statement"]
