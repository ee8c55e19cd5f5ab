"""Markdown of Table III beside the selectors a user would pick instead (docs/baselines.md).

The rows come from :func:`primsel.selection.baselines.baseline_rows`; the renderer takes the
table and the measured selection times and returns Markdown; nothing here computes a result.
"""

from __future__ import annotations

import pandas as pd

from primsel.report.tables import REFERENCE_LABELS, interval_cell, markdown_table


def baselines_markdown(table: pd.DataFrame, seconds: dict[str, float], level: float) -> str:
    """Table III with the selectors a user would pick instead, with paired intervals.

    Parameters
    ----------
    table : DataFrame
        ``table3_baselines.csv``: method, label, from_paper, train/test loss, selected cost,
        and the interval columns of
        :func:`~primsel.intervals.paired_comparison_columns`.
    seconds : dict
        Median selection time per single query by method (a measurement).
    level : float
        Coverage of the intervals.

    Returns
    -------
    str
    """
    refs = [r for r in ("euclidean", "constant") if f"beats_{r}" in table.columns]
    rows = []
    for r in table.to_dict("records"):
        row = [
            r["label"] + ("" if r["from_paper"] else " *"),
            f"{r['train_loss']:.3f}" if r["train_loss"] == r["train_loss"] else "n/a",
            interval_cell(r["test_loss"], r["test_loss_lo"], r["test_loss_hi"]),
        ]
        for ref in refs:
            diff = [r[f"diff_vs_{ref}{s}"] for s in ("", "_lo", "_hi")]
            row += [interval_cell(*diff, sign="+"), "yes" if r[f"beats_{ref}"] else ""]
        row += [f"{r['test_selected_cost']:.3f}", f"{seconds[r['method']] * 1e6:.0f}"]
        rows.append(row)
    head = ["Method", "avg train loss", "avg test loss [interval]"]
    for ref in refs:
        head += [f"− {REFERENCE_LABELS[ref]} [interval]", f"beats {REFERENCE_LABELS[ref]}"]
    head += ["failure rate of selection", "selection time (µs)"]
    return (
        "## Table III with baselines a user would pick instead (* = not from the paper)\n\n"
        f'Intervals: {100 * level:g} % paired bootstrap over test problems; "beats": the '
        "whole interval of the difference below zero. Selection time: median per single "
        "query on this machine (a measurement; the losses are deterministic). "
        "Lightning-style: start and goal are fixed in this study, so the 10 candidates "
        "nearest in start/goal tie and are a seeded random draw; full scan: every library "
        "path is collision-checked in the new problem.\n\n" + markdown_table(head, rows)
    )


__all__ = ["baselines_markdown"]
