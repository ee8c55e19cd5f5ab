"""Markdown of the difficulty study (not from the paper): the summary of its levels.

Takes the study's tables (DataFrames) and returns Markdown; nothing here computes a result.
"""

from __future__ import annotations

import pandas as pd

from primsel.report.tables import interval_cell, markdown_table, method_label


def _speedup(r, key: str) -> str:
    return f"{r[key]:.2f}x [{r[key + '_lo']:.2f}, {r[key + '_hi']:.2f}]"


def crossover_statement(crossovers: pd.DataFrame) -> str:
    """Which level, if any, learned selection beats RRTConnect and the full scan at.

    Parameters
    ----------
    crossovers : pandas.DataFrame
        :func:`primsel.extensions.difficulty_online.crossovers`' rows.

    Returns
    -------
    str
        One sentence per role, from the rows (whole interval above 1 = beats).
    """
    lines = []
    for role, what in (("metric", "learned metric"), ("predictor", "cost predictor")):
        sub = crossovers[crossovers["role"] == role]
        both = sub[sub["beats_rrtconnect"] & sub["beats_fullscan"]]
        rrt = sub[sub["beats_rrtconnect"]]
        if len(both):
            r = both.iloc[0]
            lines.append(
                f"* The best {what} beats both RRTConnect from scratch and the full scan "
                f"first at level `{r['level']}` ({method_label(r['selector'])}: "
                f"{_speedup(r, 'vs_rrtconnect')} against RRTConnect, "
                f"{_speedup(r, 'vs_fullscan')} against the full scan)."
            )
        elif len(rrt):
            r = rrt.iloc[0]
            lines.append(
                f"* The best {what} beats RRTConnect from scratch first at level "
                f"`{r['level']}` ({method_label(r['selector'])}, "
                f"{_speedup(r, 'vs_rrtconnect')}), but at no level the full scan."
            )
        else:
            lines.append(
                f"* At no level does the best {what} beat RRTConnect from scratch (the "
                "whole interval of the speedup above 1)."
            )
    return "\n".join(lines)


def difficulty_markdown(
    methods: pd.DataFrame, crossovers: pd.DataFrame, planners: pd.DataFrame, level: float
) -> str:
    """The difficulty study's section: the crossovers and every level's methods.

    Parameters
    ----------
    methods : pandas.DataFrame
        ``results/difficulty/table.csv``.
    crossovers : pandas.DataFrame
        ``results/difficulty/crossovers.csv``.
    planners : pandas.DataFrame
        ``results/difficulty/planners.csv``.
    level : float
        Coverage of the intervals.

    Returns
    -------
    str
    """
    pct = f"{100 * level:g} %"
    out = ["## The difficulty study\n", crossover_statement(crossovers), ""]
    rows = [
        [
            r["level"],
            method_label(r["selector"]),
            r["role"],
            _speedup(r, "vs_rrtconnect"),
            _speedup(r, "vs_fullscan"),
        ]
        for r in crossovers.to_dict("records")
    ]
    out.append(
        f"Speedups (mean time of the reference / of the pipeline, {pct} paired bootstrap "
        "over problems; the pipelines fall back on RRTConnect):\n"
    )
    out.append(
        markdown_table(
            ["Level", "Selector", "Role", "vs RRTConnect", "vs the full scan's pipeline"], rows
        )
    )
    rows = [
        [
            r["level"],
            r["method"],
            f"{r['success']:.2f}",
            interval_cell(1e3 * r["mean_s"], 1e3 * r["mean_s_lo"], 1e3 * r["mean_s_hi"], 1),
            f"{1e3 * r['median_s']:.1f}",
            "" if r["test_loss"] != r["test_loss"] else f"{r['test_loss']:.3f}",
        ]
        for r in methods.to_dict("records")
    ]
    out.append(f"\nEvery method per level (time per problem in ms, {pct} interval):\n")
    out.append(markdown_table(["Level", "Method", "Success", "Mean", "Median", "Test loss"], rows))
    rows = [
        [
            r["level"],
            f"{r['rrtconnect_solved']}/{r['n_problems']}",
            f"{1e3 * r['rrtconnect_median_s']:.2f}",
            f"{1e3 * r['rrtconnect_mean_s']:.1f}",
            f"{1e3 * r['rrtconnect_p90_s']:.1f}",
            f"{r['prmstar_solve_rate']:.2f}",
            f"{r['checks_per_second']:.3g}",
            f"{1e3 * r['adapt_attempt_s']:.2f}",
        ]
        for r in planners.to_dict("records")
    ]
    out.append("\nPlanning from scratch and one adaptation attempt per level:\n")
    out.append(
        markdown_table(
            [
                "Level",
                "RRTConnect solved",
                "median ms",
                "mean ms",
                "p90 ms",
                "PRM* 1 s solve rate",
                "checks/s",
                "adaptation ms",
            ],
            rows,
        )
    )
    return "\n".join(out) + "\n"


__all__ = ["crossover_statement", "difficulty_markdown"]
