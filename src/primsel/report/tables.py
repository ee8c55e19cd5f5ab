"""Result tables: aggregate per-seed evaluations, render Markdown, compare with the paper."""

from __future__ import annotations

import numpy as np
import pandas as pd

from primsel.selection.registry import LABELS, PAPER_LEARNERS, SELECTORS

#: Row order and labels of the paper's tables.
LEARNER_LABELS = {name: LABELS[name] for name in PAPER_LEARNERS}

#: Short names of the references of the paired comparisons, for column headings.
REFERENCE_LABELS = {
    "euclidean": "Euclidean",
    "constant": "constant",
    "best_predictor": "best cost predictor",
}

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
    lorder = {name: i for i, name in enumerate(LABELS)}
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
        rows.append([method_label(learner, " *")] + cells)
    n = int(summary["n_seeds"].max())
    return (
        f"## {title}\n\n{metric.replace('_', ' ')}, mean ± std over {n} seed(s)\n\n"
        + markdown_table(header, rows)
        + not_from_paper_note(summary["learner"])
    )


def not_from_paper_note(names) -> str:
    """The footnote of a table whose rows include selectors that are not from the paper.

    Parameters
    ----------
    names : iterable of str
        The table's method names.

    Returns
    -------
    str
        ``"\n\\* not from the paper ...\n"`` when any name is a registered selector
        outside the paper, else ``""``.
    """
    if any(n in SELECTORS and not SELECTORS[n].in_paper for n in names):
        return "\n\\* not from the paper (primsel.selection.registry marks these rows)\n"
    return ""


def interval_cell(mean: float, lo: float, hi: float, digits: int = 3, sign: str = "") -> str:
    """A table cell ``"mean [lo, hi]"`` (``"n/a"`` for a missing mean, no brackets
    without an interval).

    Parameters
    ----------
    mean, lo, hi : float
        The estimate and its interval.
    digits : int
        Decimal places.
    sign : str
        ``"+"`` to print the sign of positive numbers (differences).

    Returns
    -------
    str
    """
    if mean is None or np.isnan(mean):
        return "n/a"
    if np.isnan(lo) or np.isnan(hi):
        return f"{mean:{sign}.{digits}f}"
    return f"{mean:{sign}.{digits}f} [{lo:{sign}.{digits}f}, {hi:{sign}.{digits}f}]"


def seed_comparison_markdown(rows: pd.DataFrame, datasets: list[str], level: float) -> str:
    """Markdown of the paired comparisons over seeds (``seed_comparison_rows``).

    Parameters
    ----------
    rows : pandas.DataFrame
        Columns dataset, reference_kind, reference, learner, diff, diff_lo, diff_hi, beats.
    datasets : list of str
        Columns, in order.
    level : float
        Coverage of the intervals (for the heading).

    Returns
    -------
    str
        One section per reference kind: learners as rows, datasets as columns, cells
        "difference [interval]", marked "**better**" where the interval is below zero and
        "worse" where it is above.
    """
    if rows.empty:
        return ""
    pct = f"{100 * level:g} %"
    out = []
    for kind, g in rows.groupby("reference_kind", sort=False):
        refs = g.drop_duplicates("dataset").set_index("dataset")["reference"]
        header = ["Learner"] + [
            f"{DATASET_LABELS.get(d, d)} (vs {method_label(refs[d])})" if d in refs else d
            for d in datasets
        ]
        body = []
        for learner in _order(g).learner.unique():
            sub = g[g["learner"] == learner].set_index("dataset")
            cells = []
            for d in datasets:
                if d not in sub.index:
                    cells.append("")
                    continue
                r = sub.loc[d]
                cell = interval_cell(r["diff"], r["diff_lo"], r["diff_hi"], sign="+")
                if bool(r["beats"]):
                    cell += " **better**"
                elif r["diff_lo"] > 0:
                    cell += " worse"
                cells.append(cell)
            body.append([method_label(learner, " *")] + cells)
        out.append(
            f"## Test loss minus {'Euclidean' if kind == 'euclidean' else 'the ' + kind}'s, "
            "paired over seeds\n\n"
            f"mean difference [{pct} Student-t interval over seeds]; **better**: the whole "
            "interval below zero\n\n" + markdown_table(header, body)
        )
    return "\n".join(out)


def timing_markdown(times: pd.DataFrame, datasets: list[str]) -> str:
    """Fit time and selection time per single query, learners as rows, datasets as columns.

    Parameters
    ----------
    times : pandas.DataFrame
        A :func:`summarise` table of ``fit_seconds`` and ``select_seconds``.
    datasets : list of str
        Columns, in order.

    Returns
    -------
    str
        A Markdown section (measurements of this run, not reproducible to the digit).
    """
    header = ["Learner"] + [DATASET_LABELS.get(d, d) for d in datasets]
    rows = []
    for learner in times["learner"].unique():
        sub = times[times["learner"] == learner].set_index("dataset")
        cells = [
            f"{sub.at[d, 'fit_seconds_mean']:.2f} s / "
            f"{1e3 * sub.at[d, 'select_seconds_mean']:.3f} ms"
            if d in sub.index
            else "n/a"
            for d in datasets
        ]
        rows.append([method_label(learner, " *")] + cells)
    return (
        "## Fit time / selection time per single query\n\n"
        "mean over seeds of the fit's wall time and of the median time of one "
        "`select` call on one problem (measured on this machine)\n\n"
        + markdown_table(header, rows)
        + not_from_paper_note(times["learner"])
    )


def interval_markdown(table: pd.DataFrame, title: str, level: float, key: str = "method") -> str:
    """Markdown of a motion table with paired bootstrap intervals over test problems.

    Parameters
    ----------
    table : pandas.DataFrame
        One row per method: ``key``, test_loss, test_loss_lo/_hi and, per reference r
        present, diff_vs_r, diff_vs_r_lo/_hi, beats_r; optional fit_seconds and
        select_seconds.
    title : str
        Section heading.
    level : float
        Coverage of the intervals (for the caption).
    key : str
        The column naming the method.

    Returns
    -------
    str
    """
    refs = [r for r in ("euclidean", "constant") if f"beats_{r}" in table.columns]
    header = ["Method", "Test loss [interval]"]
    for r in refs:
        header += [f"− {REFERENCE_LABELS[r]} [interval]", f"beats {REFERENCE_LABELS[r]}"]
    has_times = {"fit_seconds", "select_seconds"} <= set(table.columns)
    if has_times:
        header += ["Fit (s)", "Selection per query (ms)"]
    body = []
    for r in table.to_dict("records"):
        row = [
            method_label(r[key], " *"),
            interval_cell(r["test_loss"], r["test_loss_lo"], r["test_loss_hi"]),
        ]
        for ref in refs:
            row += [
                interval_cell(
                    r[f"diff_vs_{ref}"], r[f"diff_vs_{ref}_lo"], r[f"diff_vs_{ref}_hi"], sign="+"
                ),
                "yes" if r[f"beats_{ref}"] else "",
            ]
        if has_times:
            fit = r["fit_seconds"]
            row += ["" if pd.isna(fit) else f"{fit:.2f}", f"{1e3 * r['select_seconds']:.3f}"]
        body.append(row)
    pct = f"{100 * level:g} %"
    return (
        f"## {title}\n\n{pct} paired bootstrap intervals over test problems (percentile, "
        'the same resampled problems for every method); "beats": the whole interval of '
        "the difference below zero\n\n"
        + markdown_table(header, body)
        + not_from_paper_note(table[key])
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
            method_label(r.learner, " *"),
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
