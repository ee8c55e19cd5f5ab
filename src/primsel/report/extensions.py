"""Markdown of the results that are not from the paper: baselines, top-k, library scaling.

Every renderer takes the data files' contents (tables as DataFrames, JSON as dicts) and
returns Markdown; nothing here computes a result.
"""

from __future__ import annotations

import pandas as pd

from primsel.extensions.scaling import crossover_size, linear_time_model, size_reaching
from primsel.report.tables import REFERENCE_LABELS, interval_cell, markdown_table, method_label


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


def _label(name: str) -> str:
    """A method's label, starred when it is not from the paper."""
    return method_label(name, " *")


def _size_cells(df: pd.DataFrame, methods, sizes, column: str, fmt) -> list[list[str]]:
    return [
        [_label(m)] + [fmt(df[(df.method == m) & (df["size"] == s)][column].iloc[0]) for s in sizes]
        for m in methods
    ]


def scaling_crossovers(
    times: pd.DataFrame, adapt_s: float, nominal_adapt_s: float
) -> tuple[dict, list[str]]:
    """Fitted time per query (a + b size) of every method and where the local ones cross.

    Parameters
    ----------
    times : DataFrame
        ``selection_time.csv``: size, method, kind, single_median_s.
    adapt_s : float
        Measured time of one adaptation attempt (s).
    nominal_adapt_s : float
        The paper's nominal adaptation time (s).

    Returns
    -------
    fits : dict
        Method -> :func:`~primsel.extensions.scaling.linear_time_model`.
    lines : list of str
        The Markdown lines naming the crossovers.
    """
    methods = list(dict.fromkeys(times["method"]))
    kinds = times.groupby("method", sort=False)["kind"].first().to_dict()
    if times["size"].nunique() < 2:
        return {}, []
    fits = {}
    for m in methods:
        sub = times[times.method == m]
        fits[m] = linear_time_model(sub["size"], sub["single_median_s"])
    learners = [m for m in methods if m != "fullscan"]
    lines = [
        "Fitted time per query = a + b x size (median single queries): "
        + "; ".join(
            f"{method_label(m, ' *')} b = {fits[m]['per_primitive_s'] * 1e6:.2f} µs/primitive"
            for m in methods
        )
        + "."
    ]
    # the reference: the learned global metric that grows slowest (else Euclidean/random)
    globals_ = [m for m in learners if kinds[m] == "global"] or [
        m for m in learners if kinds[m] == "none"
    ]
    fastest = min(globals_, key=lambda m: fits[m]["per_primitive_s"]) if globals_ else None
    for m in (m for m in learners if kinds[m] == "local"):
        parts = []
        if fastest:
            at = crossover_size(fits[m], fits[fastest])
            parts.append(f"slower than {method_label(fastest, ' *')} from {at:.0f}")
        if "fullscan" in fits:
            at = crossover_size(fits[m], fits["fullscan"])
            parts.append(f"slower than the full scan from {at:.0f}")
        parts.append(
            "its selection alone reaches one measured adaptation attempt "
            f"({adapt_s * 1e3:.1f} ms) at {size_reaching(fits[m], adapt_s):.0f} and the "
            f"paper's nominal {nominal_adapt_s} s at "
            f"{size_reaching(fits[m], nominal_adapt_s):.0f}"
        )
        lines.append(
            f"- {method_label(m, ' *')} (local, k d^2 per query): "
            + "; ".join(parts)
            + " primitives."
        )
    return fits, lines


def _loss_cell(r: dict) -> str:
    if "test_loss_lo" not in r:
        return f"{r['test_loss']:.3f}"
    return (
        interval_cell(r["test_loss"], r["test_loss_lo"], r["test_loss_hi"])
        + (" E" if r.get("beats_euclidean") is True else "")
        + (" C" if r.get("beats_constant") is True else "")
    )


def scaling_markdown(
    losses: pd.DataFrame,
    times: pd.DataFrame,
    adapt_s: float,
    nominal_adapt_s: float,
    level: float,
) -> str:
    """The library-size scaling: loss and selection time per size, and the crossovers.

    Parameters
    ----------
    losses : DataFrame
        ``table.csv``: size, method, test_loss, best_cost.
    times : DataFrame
        ``selection_time.csv``: size, method, kind, n_features, single_median_s.
    adapt_s, nominal_adapt_s : float
        Measured and nominal time of one adaptation attempt (s).
    level : float
        Coverage of the intervals.

    Returns
    -------
    str
    """
    sizes = list(dict.fromkeys(losses["size"]))
    methods = list(dict.fromkeys(losses["method"]))
    heads = ["Method"] + [f"{s}" for s in sizes]
    best_row = [
        ["best in library (mean min cost)"]
        + [f"{losses[losses['size'] == s]['best_cost'].iloc[0]:.3f}" for s in sizes]
    ]
    _, lines = scaling_crossovers(times, adapt_s, nominal_adapt_s)
    d = int(times["n_features"].iloc[0])
    losses = losses.assign(cell=[_loss_cell(r) for r in losses.to_dict("records")])
    loss_cells = _size_cells(losses, methods, sizes, "cell", str)
    time_cells = _size_cells(times, methods, sizes, "single_median_s", lambda v: f"{v * 1e6:.0f}")
    return (
        "## Library-size scaling (not from the paper)\n\n"
        "A size-s library is the first s primitives of one planned pool; each size has its "
        "own training edges and the test costs of its s columns. Full scan: every library "
        "path collision-checked in the new problem (fewest invalid states).\n\n"
        "### Average test loss\n\n"
        f"[{100 * level:g} % paired bootstrap interval over the size's test problems]; "
        "E / C: beats "
        "Euclidean / the constant choice of the same size (the whole interval of the "
        "difference below zero); * = not from the paper.\n\n"
        + markdown_table(heads, loss_cells + best_row)
        + "\n\n### Selection time per query (µs, median of single queries; a measurement)\n\n"
        + markdown_table(heads, time_cells)
        + "\n\n### Where the local metrics' k d^2 cost crosses over\n\n"
        + f"Operation count at d = {d}: a local metric costs k (d^2 + 2d) = {d * d + 2 * d} "
        f"multiply-adds per primitive; a global metric maps the query once (r d) and then "
        f"pays at most r = {d} per primitive in the k-d tree.\n\n" + "\n".join(lines) + "\n"
    )


__all__ = [
    "baselines_markdown",
    "scaling_crossovers",
    "scaling_markdown",
    "topk_markdown",
]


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
        columns.append([f"{_label(r.learner)} {r.test_loss_mean:.3f}" for r in at.itertuples()])
    n = max(len(c) for c in columns)
    rows = [[str(i + 1), *[c[i] if i < len(c) else "" for c in columns]] for i in range(n)]
    return markdown_table(["Rank", *[f"{param} = {v:g}" for v in values]], rows)


def sweep_markdown(table: pd.DataFrame, values: list, title: str, level: float) -> str:
    """A sweep's table: test loss with its interval at every value, and the comparison.

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`primsel.sweeps.sweep_table`'s rows.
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
