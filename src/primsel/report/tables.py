"""Result tables: aggregate per-seed evaluations, render Markdown, compare with the paper."""

from __future__ import annotations

import numpy as np
import pandas as pd

from primsel.selection.registry import LABELS, PAPER_LEARNERS, SELECTORS

#: Row order and labels of the paper's tables.
LEARNER_LABELS = {name: LABELS[name] for name in PAPER_LEARNERS}

#: The planners that tables show beside the selectors (planning from scratch).
PLANNER_LABELS = {"prmstar": "PRM* from scratch", "rrtconnect": "RRTConnect from scratch"}


def method_label(name: str, mark: str = "") -> str:
    """Table label of any method: a selector (from the registry) or a planner.

    Parameters
    ----------
    name : str
        A selector's registry name or a key of :data:`PLANNER_LABELS`.
    mark : str
        Appended to the label of a selector that is not from the paper (e.g. ``" *"``).

    Returns
    -------
    str
        The label; ``name`` itself for anything unknown.
    """
    if name in PLANNER_LABELS:
        return PLANNER_LABELS[name]
    entry = SELECTORS.get(name)
    if entry is None:
        return name
    return entry.label + ("" if entry.in_paper else mark)


TABLE_TITLES = {
    "table1_synthetic": "Table I: synthetic datasets",
    "table2_ablation": "Table II: data-size and edge ablations on Noisy",
    "table3_motion": "Table III: motion primitives",
}


def table_title(name: str) -> str:
    """Display title of a result table.

    Parameters
    ----------
    name : str
        The table's file stem (``"table1_synthetic"``, ...).

    Returns
    -------
    str
        Its entry in :data:`TABLE_TITLES`, else ``name`` with underscores as spaces.
    """
    return TABLE_TITLES.get(name, name.replace("_", " "))


DATASET_LABELS = {
    "basic": "Basic",
    "high_warp": "High Warp",
    "noisy": "Noisy",
    "x10": "×10",
    "baseline": "baseline",
    "div10": "/10",
    "edges20": "20%",
    "edges5": "5%",
    "motion": "motion",
}


def summarise(
    records: list[dict], metrics=("train_loss", "test_loss", "test_accuracy")
) -> pd.DataFrame:
    """Mean and sample std over seeds per (learner, dataset).

    Parameters
    ----------
    records : list of dict
        Evaluation records (``eval.json``) with at least learner, dataset, seed and the
        metrics.
    metrics : sequence of str
        Columns to aggregate; NaN values are left out.

    Returns
    -------
    pandas.DataFrame
        Columns learner, dataset, <metric>_mean (NaN if no value), <metric>_std (ddof=1;
        0.0 with fewer than two values), n_seeds (distinct seeds); rows in the paper's
        learner order, then dataset order (:data:`DATASET_LABELS`), unknown names last.

    Raises
    ------
    ValueError
        If ``records`` is empty.
    """
    df = pd.DataFrame.from_records(records)
    if df.empty:
        raise ValueError("no evaluation records to summarise")
    rows = []
    for (learner, dataset), g in df.groupby(["learner", "dataset"], sort=False):
        row = {"learner": learner, "dataset": dataset}
        for m in metrics:
            vals = g[m].to_numpy(dtype=float)
            vals = vals[~np.isnan(vals)]
            row[f"{m}_mean"] = float(vals.mean()) if vals.size else float("nan")
            row[f"{m}_std"] = float(vals.std(ddof=1)) if vals.size > 1 else 0.0
        row["n_seeds"] = int(g["seed"].nunique())
        rows.append(row)
    out = pd.DataFrame(rows)
    return _order(out)


def _order(df: pd.DataFrame) -> pd.DataFrame:
    lorder = {name: i for i, name in enumerate(LEARNER_LABELS)}
    dorder = {name: i for i, name in enumerate(DATASET_LABELS)}
    key = df["learner"].map(lambda x: lorder.get(x, len(lorder))) * 1000 + df["dataset"].map(
        lambda x: dorder.get(x, len(dorder))
    )
    return df.iloc[np.argsort(key.to_numpy(), kind="stable")].reset_index(drop=True)


def fmt(mean: float, std: float | None = None, digits: int = 3) -> str:
    """A table cell: ``"mean ± std"`` with fixed decimals.

    Parameters
    ----------
    mean : float or None
        The value; ``None`` or NaN gives ``"n/a"``.
    std : float, optional
        Its spread; left out when ``None``.
    digits : int
        Decimal places of both numbers.

    Returns
    -------
    str
    """
    if mean is None or np.isnan(mean):
        return "n/a"
    if std is None:
        return f"{mean:.{digits}f}"
    return f"{mean:.{digits}f} ± {std:.{digits}f}"


def markdown_table(header: list[str], rows: list[list[str]]) -> str:
    """A GitHub-flavoured Markdown table.

    Parameters
    ----------
    header : list of str
        Column titles.
    rows : list of list
        Cells, one list per row, converted with ``str``.

    Returns
    -------
    str
        The table, one line per row, with a final newline.
    """
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


#: How a metric is named in a table heading.
METRIC_TITLES = {
    "test_loss": "average test loss",
    "train_loss": "average train loss",
    "test_accuracy": "test accuracy",
}


def metric_tables_markdown(summary: pd.DataFrame, metrics, datasets: list[str], title: str) -> str:
    """One :func:`paper_layout_markdown` section per metric, headed ``title: <metric>``.

    Parameters
    ----------
    summary : pandas.DataFrame
        A :func:`summarise` table.
    metrics : sequence of str
        Metrics shown, one section each, in order.
    datasets : list of str
        Columns, in order.
    title : str
        The table's title (e.g. ``"Table I: synthetic datasets"``).

    Returns
    -------
    str
    """
    return "\n".join(
        paper_layout_markdown(summary, m, datasets, f"{title}: {METRIC_TITLES.get(m, m)}")
        for m in metrics
    )


def paper_layout_markdown(
    summary: pd.DataFrame, metric: str, datasets: list[str], title: str
) -> str:
    """Learners as rows, datasets as columns, cells 'mean ± std' (the paper's layout).

    Parameters
    ----------
    summary : pandas.DataFrame
        A :func:`summarise` table.
    metric : str
        The metric shown (``<metric>_mean`` and ``<metric>_std`` columns).
    datasets : list of str
        Columns, in order; a dataset the learner lacks shows ``n/a``.
    title : str
        Section heading.

    Returns
    -------
    str
        A Markdown section: heading, the metric and seed count, the table.
    """
    header = ["Learner"] + [DATASET_LABELS.get(d, d) for d in datasets]
    rows = []
    for learner in summary["learner"].unique():
        sub = summary[summary["learner"] == learner].set_index("dataset")
        cells = [
            fmt(sub.at[d, f"{metric}_mean"], sub.at[d, f"{metric}_std"])
            if d in sub.index
            else "n/a"
            for d in datasets
        ]
        rows.append([LEARNER_LABELS.get(learner, learner)] + cells)
    n = int(summary["n_seeds"].max())
    return (
        f"## {title}\n\n{metric.replace('_', ' ')}, mean ± std over {n} seed(s)\n\n"
        + markdown_table(header, rows)
    )


def compare_with_paper(
    summary: pd.DataFrame, paper: pd.DataFrame, table: str, metrics=("test_loss",)
) -> pd.DataFrame:
    """Join our mean ± std with the paper's number; flag misses by more than 2 std.

    Parameters
    ----------
    summary : pandas.DataFrame
        A :func:`summarise` table.
    paper : pandas.DataFrame
        The paper's values (``workflow/resources/paper_results.csv``): columns table,
        learner, dataset, metric, value.
    table : str
        Which paper table to compare with (``"table1"``, ...).
    metrics : sequence of str
        Metrics compared; paper rows of other metrics, or without a matching
        (learner, dataset) in ``summary``, are skipped.

    Returns
    -------
    pandas.DataFrame
        Columns learner, dataset, metric, ours_mean, ours_std, paper, ratio (ours /
        paper, NaN for a paper value 0) and beyond_2std (None with a single seed); empty
        when nothing matched.
    """
    ref = paper[paper["table"] == table]
    rows = []
    for _, r in ref.iterrows():
        if r["metric"] not in metrics:
            continue
        hit = summary[(summary["learner"] == r["learner"]) & (summary["dataset"] == r["dataset"])]
        if hit.empty:
            continue
        mean = float(hit[f"{r['metric']}_mean"].iloc[0])
        std = float(hit[f"{r['metric']}_std"].iloc[0])
        paper_value = float(r["value"])
        rows.append(
            {
                "learner": r["learner"],
                "dataset": r["dataset"],
                "metric": r["metric"],
                "ours_mean": mean,
                "ours_std": std,
                "paper": paper_value,
                "ratio": mean / paper_value if paper_value else float("nan"),
                # one seed has no spread to compare against
                "beyond_2std": bool(abs(mean - paper_value) > 2 * std)
                if int(hit["n_seeds"].iloc[0]) > 1
                else None,
            }
        )
    return _order(pd.DataFrame(rows)) if rows else pd.DataFrame(rows)


def comparison_markdown(cmp: pd.DataFrame, title: str) -> str:
    """Markdown section of a :func:`compare_with_paper` table.

    Parameters
    ----------
    cmp : pandas.DataFrame
        The comparison.
    title : str
        Section heading.

    Returns
    -------
    str
        Heading and a table with labels, our mean ± std, the paper's value, the ratio and
        whether we are more than 2 std off.
    """
    header = [
        "Learner",
        "Dataset",
        "Metric",
        "Ours (mean ± std)",
        "Paper",
        "Ours / paper",
        "> 2 std off",
    ]
    rows = [
        [
            LEARNER_LABELS.get(r.learner, r.learner),
            DATASET_LABELS.get(r.dataset, r.dataset),
            r.metric.replace("_", " "),
            fmt(r.ours_mean, r.ours_std),
            f"{r.paper:g}",
            f"{r.ratio:.2f}",
            "n/a (1 seed)" if r.beyond_2std is None else ("yes" if r.beyond_2std else ""),
        ]
        for r in cmp.itertuples()
    ]
    return f"## {title}\n\n" + markdown_table(header, rows)
