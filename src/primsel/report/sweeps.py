"""Markdown of the parameter sweeps (:mod:`primsel.sweeps`): a sweep's table, its ordering.

The renderers take a sweep's ``table.csv`` (:func:`primsel.sweeps.cells.sweep_table`'s rows)
and return Markdown; nothing here computes a result.
"""

from __future__ import annotations

import pandas as pd

from primsel.report.tables import REFERENCE_LABELS, interval_cell, markdown_table, method_label


def sweep_ordering_markdown(table: pd.DataFrame) -> str:
    """A sweep's selectors ranked by mean test loss at every value, side by side.

    Parameters
    ----------
    table : pandas.DataFrame
        ``sweeps/<name>/table.csv``: ``param``, ``learner``, ``value``, ``test_loss_mean``.

    Returns
    -------
    str
        A Markdown table: one row per rank, one column per value, each cell a selector and
        its loss (ties broken by name), so a change of the ordering is read across a row.
    """
    param = str(table["param"].iloc[0])
    values = sorted(table["value"].unique())
    columns = []
    for v in values:
        at = table[table["value"] == v].sort_values(["test_loss_mean", "learner"], kind="stable")
        columns.append(
            [f"{method_label(r.learner, ' *')} {r.test_loss_mean:.3f}" for r in at.itertuples()]
        )
    n = max(len(c) for c in columns)
    rows = [[str(i + 1), *[c[i] if i < len(c) else "" for c in columns]] for i in range(n)]
    return markdown_table(["Rank", *[f"{param} = {v:g}" for v in values]], rows)


def sweep_markdown(table: pd.DataFrame, values: list, title: str, level: float) -> str:
    """A sweep's table: test loss with its interval at every value, and the comparison.

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`primsel.sweeps.cells.sweep_table`'s rows.
    values : list
        The swept values, in column order.
    title : str
        The heading.
    level : float
        Coverage of the intervals.

    Returns
    -------
    str
        Markdown: the losses ("mean [lo, hi]", over seeds or test problems as
        ``n_seeds`` says), then each learner's difference against the reference (a
        negative interval: it beats the reference).
    """
    header = ["Learner"] + [f"{v:g}" for v in values]
    loss_rows, diff_rows = [], []
    for learner in dict.fromkeys(table["learner"]):
        sub = table[table["learner"] == learner].set_index("value")
        loss_rows.append(
            [method_label(learner, " *")]
            + [
                interval_cell(
                    sub.at[v, "test_loss_mean"],
                    sub.at[v, "test_loss_lo"],
                    sub.at[v, "test_loss_hi"],
                )
                for v in values
            ]
        )
        diff_rows.append(
            [method_label(learner, " *")]
            + [
                interval_cell(
                    sub.at[v, "diff"], sub.at[v, "diff_lo"], sub.at[v, "diff_hi"], sign="+"
                )
                for v in values
            ]
        )
    one_seed = bool((table["n_seeds"] == 1).all())
    over = "the test problems (paired bootstrap)" if one_seed else "seeds (Student t)"
    out = f"## {title}\n\nTest loss, {level:.0%} interval over {over}.\n\n"
    out += markdown_table(header, loss_rows)
    refs = sorted(set(table["reference"]) - {""})
    if refs:
        ref = REFERENCE_LABELS.get(refs[0], method_label(refs[0]))
        out += f"\n\nDifference in test loss against {ref} (paired; below zero: better).\n\n"
        out += markdown_table(header, diff_rows)
    return out


__all__ = ["sweep_markdown", "sweep_ordering_markdown"]
