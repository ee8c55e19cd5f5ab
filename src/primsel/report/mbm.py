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


def _speedup_cell(rows: pd.DataFrame) -> str:
    if rows.empty:
        return "n/a"
    r = rows.iloc[0]
    verdict = "faster" if r["speedup_lo"] > 1.0 else "slower" if r["speedup_hi"] < 1.0 else "tie"
    return f"{r['speedup']:.2f}x [{r['speedup_lo']:.2f}, {r['speedup_hi']:.2f}] ({verdict})"


def speedup_statement(speedups: pd.DataFrame, roles: dict, level: float) -> str:
    """Whether learned selection beats RRTConnect to a first solution and PRM*/BIT* to an
    equal path length in one scenario.

    Parameters
    ----------
    speedups : pandas.DataFrame
        The scenario's rows of ``speedups.csv``.
    roles : dict
        Its ``online_roles.json``.
    level : float
        The intervals' coverage.

    Returns
    -------
    str
        One sentence; "faster" where the whole interval of the speedup is above 1.
    """
    metric = roles["metric"]
    first = speedups[
        (speedups["comparison"] == "first_solution")
        & (speedups["problems"] == "any_solved")
        & (speedups["method"] == f"{metric}+rrtconnect")
    ]
    parts = [
        f"{method_label(metric)} + adapt + RRTConnect against RRTConnect to a first "
        f"solution: {_speedup_cell(first)}"
    ]
    for ref in ("prmstar", "bitstar"):
        eq = speedups[
            (speedups["comparison"] == "equal_length")
            & (speedups["problems"] == "with_target")
            & (speedups["reference"] == ref)
        ]
        if not eq.empty:
            parts.append(f"against {method_label(ref)} to its path length: {_speedup_cell(eq)}")
    return f"{'; '.join(parts)} ({_pct(level)} paired intervals)."


def mbm_markdown(
    losses: pd.DataFrame,
    scenarios: pd.DataFrame,
    level: float,
    speedups: pd.DataFrame | None = None,
    roles: dict | None = None,
    planners: pd.DataFrame | None = None,
    pooled: pd.DataFrame | None = None,
) -> str:
    """The summary section: per scenario, the library, the costs, the selectors, the speedups.

    Parameters
    ----------
    losses : pandas.DataFrame
        ``results/mbm/losses.csv``.
    scenarios : pandas.DataFrame
        ``results/mbm/scenarios.csv``.
    level : float
        The intervals' coverage.
    speedups : pandas.DataFrame, optional
        ``results/mbm/speedups.csv``.
    roles : dict, optional
        Scenario -> its ``online_roles.json``.
    planners : pandas.DataFrame, optional
        ``results/mbm/planners.csv`` (measured rows and VAMP's published one).
    pooled : pandas.DataFrame, optional
        ``results/mbm/pooled.csv``.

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
    if planners is not None:
        header = [
            "scenario",
            "source",
            "RRTConnect solved",
            "median ms",
            "mean ms",
            "p95 ms",
            "ns per check",
            "adaptation attempt ms",
        ]

        def ms(v):
            return f"{1e3 * v:.3f}" if v == v else "n/a"

        rows = []
        for r in planners.to_dict("records"):
            solved = r.get("rrtconnect_solved")
            n = r.get("n_problems")
            rows.append(
                [
                    r["scenario"],
                    r["source"],
                    f"{int(solved)} / {int(n)}" if solved == solved else "n/a",
                    ms(r["rrtconnect_median_s"]),
                    ms(r["rrtconnect_mean_s"]),
                    ms(r["rrtconnect_p95_s"]),
                    f"{r['ns_per_check']:.0f}"
                    if r.get("ns_per_check") == r.get("ns_per_check")
                    else "n/a",
                    ms(r.get("adapt_attempt_s", float("nan"))),
                ]
            )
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
    if pooled is not None:
        out += [
            "Pooled over the scenarios (each selector fitted per scenario; paired intervals "
            "over every scenario's test problems):",
            "",
        ]
        rows = [
            [
                r["label"],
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
            for r in pooled.to_dict("records")
        ]
        header = ["method", f"test loss [{_pct(level)}]", "vs Euclidean", "vs constant"]
        out += [markdown_table(header, rows), ""]
        best = pooled.loc[pooled["test_loss"].idxmin()]
        out += [f"Pooled, lowest test loss: {best['label']} ({best['test_loss']:.3f}).", ""]
    for scenario, group in losses.groupby("scenario", sort=False):
        line = f"- **{scenario}**: {selector_statement(group, level)}"
        if speedups is not None and roles is not None and scenario in roles:
            own = speedups[speedups["scenario"] == scenario]
            line += " " + speedup_statement(own, roles[scenario], level)
        out.append(line)
    return "\n".join(out) + "\n"


__all__ = ["mbm_markdown", "selector_statement", "speedup_statement"]
