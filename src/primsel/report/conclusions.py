"""Which selector to pick: the conclusions of a run, stated from its tables.

Every statement is filled in from the tables passed in (the synthetic tables with their
paired comparisons over seeds; the motion baselines table, which holds every selector on
the first library seed with paired bootstrap intervals; the library-size scaling). A
claim "A beats B" is made only where the interval of the paired difference lies wholly
below zero; otherwise the page says the two cannot be told apart.
"""

from __future__ import annotations

import pandas as pd

from primsel.report.tables import DATASET_LABELS, interval_cell, markdown_table, method_label
from primsel.selection.registry import COST_PREDICTORS, SELECTORS

#: The paper's learners that learn a metric (random and Euclidean learn nothing).
LEARNED = tuple(n for n, e in SELECTORS.items() if e.in_paper and n not in ("random", "euclidean"))


def _paper(names) -> list[str]:
    return [n for n in names if n in SELECTORS and SELECTORS[n].in_paper and n != "random"]


def _verdict(diff: float, lo: float, hi: float) -> str:
    cell = interval_cell(diff, lo, hi, sign="+")
    if hi < 0:
        return cell + " (better)"
    if lo > 0:
        return cell + " (worse)"
    return cell + " (no difference at this level)"


def synthetic_conclusions(tables) -> tuple[str, list[str]]:
    """Per synthetic dataset: the lowest loss, the best paper learner against Euclidean and
    against the best cost predictor (paired over seeds), and how many learned metrics beat
    Euclidean.

    Parameters
    ----------
    tables : list of (DataFrame, DataFrame, list of str)
        Per synthetic table: its summary CSV (learner, dataset, test_loss_mean), its paired
        comparisons CSV (``<table>_paired.csv``) and its datasets in column order.

    Returns
    -------
    body : str
        A Markdown table, one row per dataset.
    facts : list of str
        The datasets where the best paper learner beats the best cost predictor (by the
        interval), for the overall statement.
    """
    rows, learner_wins, seen = [], [], set()
    for summary, paired, datasets in tables:
        for d in datasets:
            if d in seen:  # a dataset in two tables is the same runs
                continue
            seen.add(d)
            s = summary[summary["dataset"] == d].set_index("learner")["test_loss_mean"]
            if s.empty:
                continue
            pr = paired[paired["dataset"] == d] if len(paired) else paired
            pick = s.idxmin()
            paper = s[[n for n in _paper(s.index)]]
            best_paper = paper.idxmin() if len(paper) else None
            cells = [DATASET_LABELS.get(d, d), f"{method_label(pick, ' *')} ({s[pick]:.3f})"]
            for kind in ("euclidean", "best cost predictor"):
                hit = pr[(pr["reference_kind"] == kind) & (pr["learner"] == best_paper)]
                if best_paper is None or hit.empty:
                    cells.append("n/a")
                    continue
                r = hit.iloc[0]
                prefix = f"{method_label(best_paper)} vs {method_label(r['reference'], ' *')}: "
                cells.append(prefix + _verdict(r["diff"], r["diff_lo"], r["diff_hi"]))
                if kind == "best cost predictor" and r["diff_hi"] < 0:
                    learner_wins.append(DATASET_LABELS.get(d, d))
            eu = pr[(pr["reference_kind"] == "euclidean") & pr["learner"].isin(LEARNED)]
            cells.append(f"{int(eu['beats'].astype(bool).sum())} of {len(eu)}")
            rows.append(cells)
    header = [
        "Dataset",
        "lowest mean test loss",
        "best paper learner − Euclidean",
        "best paper learner − best cost predictor",
        "learned metrics that beat Euclidean",
    ]
    return markdown_table(header, rows), learner_wins


def motion_conclusions(baselines: pd.DataFrame, times: dict, level: float) -> list[str]:
    """Statements on the motion study from the baselines table (every selector, seed 0).

    Parameters
    ----------
    baselines : DataFrame
        ``table3_baselines.csv`` with its interval columns.
    times : dict
        Median selection time per single query by method (s).
    level : float
        Coverage of the intervals.

    Returns
    -------
    list of str
        Markdown bullet lines.
    """
    t = baselines.set_index("method")
    pct = f"{100 * level:g} %"
    features = [m for m in t.index if SELECTORS.get(m) and SELECTORS[m].inputs == "features"]
    pick = t.loc[features, "test_loss"].idxmin()
    overall = t["test_loss"].idxmin()
    paper = [m for m in _paper(t.index)]
    best_paper = t.loc[paper, "test_loss"].idxmin()

    def ms(m):
        return f"{1e3 * times[m]:.3f} ms" if m in times else "n/a"

    lines = [
        f"- **Pick**: {method_label(pick, ' *')}, the lowest test loss among the selectors "
        f"that read only problem features ({t.at[pick, 'test_loss']:.3f}, selection "
        f"{ms(pick)} per query). The lowest of all methods: {method_label(overall, ' *')} "
        f"({t.at[overall, 'test_loss']:.3f}, {ms(overall)} per query)."
    ]
    if "beats_euclidean" in t:
        beat = [m for m in LEARNED if m in t.index and bool(t.at[m, "beats_euclidean"])]
        lines.append(
            f"- **Learned metrics against Euclidean** ({pct} paired bootstrap over test "
            f"problems): {len(beat)} of {sum(m in t.index for m in LEARNED)} beat it"
            + (f" ({', '.join(method_label(m) for m in beat)})." if beat else ".")
        )
    if "beats_constant" in t:
        beat = [m for m in paper if bool(t.at[m, "beats_constant"])]
        lines.append(
            f"- **Against the constant choice** (one primitive for every problem): "
            f"{len(beat)} of {len(paper)} of the paper's learners beat it"
            + (f" ({', '.join(method_label(m) for m in beat)})." if beat else ".")
        )
    if "diff_vs_best_predictor" in t:
        ref = t.at[best_paper, "best_predictor"]
        diff = [t.at[best_paper, f"diff_vs_best_predictor{s}"] for s in ("", "_lo", "_hi")]
        lines.append(
            f"- **Best paper learner against the best cost predictor**: "
            f"{method_label(best_paper)} − {method_label(ref, ' *')} = {_verdict(*diff)}; "
            f"selection {ms(best_paper)} against {ms(ref)} per query."
        )
    return lines


def scaling_conclusions(scaling: pd.DataFrame, times: pd.DataFrame) -> list[str]:
    """Statements on the library-size scaling: the best paper learner against the best cost
    predictor at every size, and their selection times at the largest size.

    Parameters
    ----------
    scaling : DataFrame
        ``sweeps/library_size/table.csv`` with its interval columns.
    times : DataFrame
        ``sweeps/library_size/selection_time.csv``.

    Returns
    -------
    list of str
        Markdown bullet lines (none without the interval columns).
    """
    if "diff_vs_best_predictor" not in scaling:
        return []
    cells = []
    for size, g in scaling.groupby("size", sort=True):
        g = g.set_index("method")
        paper = _paper(g.index)
        if not paper:
            continue
        best = g.loc[paper, "test_loss"].idxmin()
        diff = [g.at[best, f"diff_vs_best_predictor{s}"] for s in ("", "_lo", "_hi")]
        cells.append(
            f"{size}: {method_label(best)} − {method_label(g.at[best, 'best_predictor'], ' *')}"
            f" = {_verdict(*diff)}"
        )
    largest = times[times["size"] == times["size"].max()].set_index("method")
    fastest = {
        kind: min(ms, key=lambda m: largest.at[m, "single_median_s"])
        for kind, ms in (
            ("paper", _paper(largest.index)),
            ("predictor", [m for m in COST_PREDICTORS if m in largest.index]),
        )
        if ms
    }
    lines = [
        "- **By library size** (best paper learner − best cost predictor): "
        + "; ".join(cells)
        + "."
    ]
    if len(fastest) == 2:
        a, b = fastest["paper"], fastest["predictor"]
        lines.append(
            f"- **Selection time at {int(times['size'].max())} primitives**: the fastest paper "
            f"learner, {method_label(a)}, {1e3 * largest.at[a, 'single_median_s']:.3f} ms per "
            f"query; the fastest cost predictor, {method_label(b, ' *')}, "
            f"{1e3 * largest.at[b, 'single_median_s']:.3f} ms."
        )
    return lines


__all__ = ["LEARNED", "motion_conclusions", "scaling_conclusions", "synthetic_conclusions"]
