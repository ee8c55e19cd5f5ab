"""Markdown of the difficulty study (not from the paper): the summary of its levels.

Takes the study's tables (DataFrames) and returns Markdown; nothing here computes a result.
"""

from __future__ import annotations

from collections.abc import Sequence

import pandas as pd

from primsel.report.tables import interval_cell, markdown_table, method_label


def _speedup(r, key: str) -> str:
    return f"{r[key]:.2f}x [{r[key + '_lo']:.2f}, {r[key + '_hi']:.2f}]"


def crossover_statement(crossovers: pd.DataFrame) -> str:
    """Which level, if any, learned selection beats RRTConnect and the full scan at.

    Parameters
    ----------
    crossovers : pandas.DataFrame
        :func:`primsel.online.comparison.crossovers`' rows.

    Returns
    -------
    str
        One sentence per role, from the rows (whole interval above 1 = beats).
    """
    lines = []
    for role, what in (("metric", "learned metric"), ("predictor", "cost predictor")):
        sub = crossovers[crossovers["role"] == role]
        rrt = sub[sub["beats_rrtconnect"].astype(bool)]
        scan = sub[sub["beats_fullscan"].astype(bool)]
        if len(rrt):
            r = rrt.iloc[0]
            first = (
                f"* The best {what} beats RRTConnect from scratch first at level "
                f"`{r['level']}` ({method_label(r['selector'])}, "
                f"{_speedup(r, 'vs_rrtconnect')})"
            )
        else:
            first = (
                f"* At no level does the best {what} beat RRTConnect from scratch (the "
                "whole interval of the speedup above 1)"
            )
        if len(scan):
            r = scan.iloc[0]
            second = (
                f"; it beats the full scan's pipeline first at level `{r['level']}` "
                f"({method_label(r['selector'])}, {_speedup(r, 'vs_fullscan')})."
            )
        else:
            second = ", and at no level the full scan's pipeline with the same fallback."
        lines.append(first + second)
    return "\n".join(lines)


#: The fair comparisons of the summary, in order: (a), (b), (c) and the measured ratio.
FAIR_COMPARISONS = {
    "first_solution": "(a) first solution",
    "equal_length": "(b) equal path length",
    "formula_nominal": "(c) paper's formula, nominal times",
    "formula_measured": "(c) paper's formula, measured times",
    "measured": "measured ratio to PRM* (1 s)",
}


def fair_speedup_rows(speedups: pd.DataFrame, crossovers: pd.DataFrame) -> list[list[str]]:
    """Rows of the summary's fair-speedup table: the best learned metric's pipelines.

    Parameters
    ----------
    speedups : pandas.DataFrame
        ``results/difficulty/speedups.csv``.
    crossovers : pandas.DataFrame
        ``results/difficulty/crossovers.csv`` (its ``metric`` rows name the selector).

    Returns
    -------
    list of list of str
        Level, comparison, pipeline, reference, speedup with its interval (``>=`` when a
        reference's unreached problems were counted at its cap), and the reference's
        success rate where it has one; over all problems, or those the pipeline returned a
        path for at equal length.
    """
    metric = {
        r["level"]: r["selector"] for r in crossovers.to_dict("records") if r["role"] == "metric"
    }
    rows = []
    for r in speedups.to_dict("records"):
        name = metric.get(r["level"])
        if r["comparison"] not in FAIR_COMPARISONS or name is None:
            continue
        if not str(r["method"]).startswith(f"{name}+"):
            continue
        if r["problems"] not in ("all", "any_solved", "with_target"):
            continue
        bound = ">= " if r.get("lower_bound") in (True, "True") else ""
        rate = r.get("reference_success_rate")
        rows.append(
            [
                r["level"],
                FAIR_COMPARISONS[r["comparison"]],
                f"{method_label(name)} + {r['method'].partition('+')[2]}",
                str(r["reference"]),
                bound + _speedup(r, "speedup"),
                "" if rate is None or rate != rate else f"{rate:.2f}",
            ]
        )
    return rows


def difficulty_markdown(
    methods: pd.DataFrame,
    crossovers: pd.DataFrame,
    planners: pd.DataFrame,
    level: float,
    main_study_levels: Sequence[str] = (),
    speedups: pd.DataFrame | None = None,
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
    main_study_levels : sequence of str
        Levels that are the main study itself (``main_study: true``).
    speedups : pandas.DataFrame, optional
        ``results/difficulty/speedups.csv``: the fair speedups of the best learned
        metric's pipelines.

    Returns
    -------
    str
    """
    pct = f"{100 * level:g} %"
    out = ["## The difficulty study\n", crossover_statement(crossovers), ""]
    if main_study_levels:
        names = ", ".join(f"`{name}`" for name in main_study_levels)
        out.append(
            f"Level {names} is the main study itself: its library, costs, learners and "
            "test losses are the main study's first seed (`results/tables/"
            "table3_baselines.csv`); only its online comparison is the difficulty study's.\n"
        )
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
    if speedups is not None:
        out.append(
            f"\nFair speedups of the best learned metric's pipelines ({pct} paired bootstrap "
            "over problems; reference time / pipeline time; at equal length over the "
            "problems the pipeline returned a path for):\n"
        )
        out.append(
            markdown_table(
                ["Level", "Comparison", "Pipeline", "Reference", "Speedup", "Reference reached"],
                fair_speedup_rows(speedups, crossovers),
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
