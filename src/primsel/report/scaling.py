"""Markdown of the library-size scaling study (:mod:`primsel.scaling`).

The renderers take the data files' contents (tables as DataFrames) and return Markdown; the
time model and its crossovers are :mod:`primsel.scaling.selection_time`'s; nothing here
measures a result.
"""

from __future__ import annotations

import pandas as pd

from primsel.report.tables import interval_cell, markdown_table, method_label
from primsel.scaling.selection_time import crossover_size, linear_time_model, size_reaching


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
        Method -> :func:`~primsel.scaling.selection_time.linear_time_model`.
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


__all__ = ["scaling_crossovers", "scaling_markdown"]
