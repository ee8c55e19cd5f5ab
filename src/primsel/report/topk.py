"""Markdown of top-k retrieval with fallback (:mod:`primsel.selection.topk`).

The renderer takes ``topk_timing.csv`` and the measured times and returns Markdown; nothing
here computes a result.
"""

from __future__ import annotations

import pandas as pd

from primsel.report.tables import interval_cell, markdown_table, method_label


def topk_markdown(
    df: pd.DataFrame, learners, k_max: int, plan_s: float, level: float, select_s: dict
) -> str:
    """Top-k retrieval with fallback: P(all k fail) and the expected online time per k.

    Parameters
    ----------
    df : DataFrame
        ``topk_timing.csv``: learner, k, failure_rate, expected_s.
    learners : sequence of str
        Row order.
    k_max : int
        Largest k shown.
    plan_s : float
        The fallback's measured planning time (s).
    level : float
        Coverage of the intervals.
    select_s : dict
        Median selection time per single query by learner (s; the baselines table's
        measurement), shown beside the rows.

    Returns
    -------
    str
    """
    ks = range(1, k_max + 1)
    md = markdown_table(
        ["Learner", "selection (ms)"] + [f"k = {k}" for k in ks],
        [
            [method_label(name, " *")]
            + [f"{1e3 * select_s[name]:.3f}" if name in select_s else "n/a"]
            + [
                interval_cell(r.failure_rate, r.failure_rate_lo, r.failure_rate_hi)
                + f" ({r.expected_s * 1e3:.0f} ms)"
                + (" E" if getattr(r, "beats_euclidean", False) else "")
                + (" C" if getattr(r, "beats_constant", False) else "")
                for r in df[df["learner"] == name].itertuples()
            ]
            for name in learners
        ],
    )
    return (
        "## Top-k retrieval with fallback\n\nTry the k nearest primitives under the learner's "
        "metric in order, one adaptation attempt each, until one succeeds; else plan with "
        "PRM*. Cells: probability that all k fail (trials of different primitives are "
        "independent, so it is the product of their failure rates per problem, averaged over "
        "test problems) and, in brackets, the expected online time with measured adaptation "
        f"times and PRM* at {plan_s:.2f} s (a measurement). Square brackets: "
        f"{100 * level:g} % paired bootstrap interval over test problems; E / C: the "
        "failure probability is below "
        "Euclidean's / the constant choice's at the same k, the whole interval of the "
        "difference below zero. * = not from the paper.\n\n" + md
    )


__all__ = ["topk_markdown"]
