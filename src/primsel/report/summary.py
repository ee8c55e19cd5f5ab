"""The results summary: one Markdown page built from the tables of a run.

Every number on the page is read from the run's CSV and JSON tables and the paper's published
values; nothing is computed beyond means over seeds, pivots, counts and rankings, and nothing
is typed in by hand. Links are relative to ``results/``, where the page is written.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import pandas as pd

from primsel.report.conclusions import (
    motion_conclusions,
    scaling_conclusions,
    synthetic_conclusions,
)
from primsel.report.motion_run import costs_statement, library_statement
from primsel.report.race import race_markdown
from primsel.report.sweeps import sweep_ordering_markdown
from primsel.report.tables import (
    DATASET_LABELS,
    PLANNER_LABELS,
    compare_with_paper,
    interval_cell,
    markdown_table,
    method_label,
    table_title,
)

#: Display names of the from-scratch planners of the online pipeline.


@dataclass
class SyntheticTable:
    """One synthetic table of the run (Table I or II) and where the paper has its values.

    Attributes
    ----------
    name : str
        Table name, e.g. ``"table1_synthetic"``; its files are ``tables/<name>.*``.
    table : pandas.DataFrame
        The table's CSV (``learner``, ``dataset``, ``test_loss_mean``, ``test_loss_std``,
        ``n_seeds``, ...).
    datasets : list of str
        Column order (the config's ``synthetic.tables[name]``).
    paper_table : str
        Key of the table in the paper's results (``"table1"``).
    paired : pandas.DataFrame
        ``tables/<name>_paired.csv``: the paired comparisons over seeds.
    """

    name: str
    table: pd.DataFrame
    datasets: list[str]
    paper_table: str
    paired: pd.DataFrame = field(default_factory=pd.DataFrame)


@dataclass
class Sweep:
    """One sweep of the run (``sweeps:`` or ``motion_sweeps:``).

    Attributes
    ----------
    name : str
        Sweep name; its files are ``sweeps/<name>/``.
    table : pandas.DataFrame
        ``sweeps/<name>/table.csv`` (``param``, ``learner``, ``value``, ``test_loss_mean``,
        ``test_loss_std``, ``n_seeds``, and the interval columns of
        :func:`primsel.sweeps.cells.sweep_table`).
    on : str
        What the sweep runs on (a dataset name or a description of the motion problems).
    """

    name: str
    table: pd.DataFrame
    on: str


@dataclass
class RunTables:
    """The loaded tables of one run, as the summary reads them.

    Attributes
    ----------
    synthetic : list of SyntheticTable
        Tables I and II (any configured synthetic tables), in config order.
    paper : pandas.DataFrame
        ``workflow/resources/paper_results.csv`` (table, learner, dataset, metric, value),
        read with ``value`` as text so each number is shown as the paper prints it.
    table3 : pandas.DataFrame
        ``tables/table3_motion.csv``.
    speedup : pandas.DataFrame
        ``tables/speedup.csv`` (paper formula, nominal times).
    speedup_measured : pandas.DataFrame
        ``tables/speedup_measured.csv`` (the same formula with measured times).
    topk : pandas.DataFrame
        ``tables/topk.csv`` (learner, k, failure_rate).
    topk_timing : pandas.DataFrame
        ``tables/topk_timing.csv`` (learner, k, expected_s, speedup).
    baselines : pandas.DataFrame
        ``tables/table3_baselines.csv`` (method, label, from_paper, losses, selected cost).
    baseline_times : dict
        ``tables/table3_baselines_timing.json`` (``selection_seconds_median`` per method).
    scaling : pandas.DataFrame
        ``sweeps/library_size/table.csv``.
    scaling_time : pandas.DataFrame
        ``sweeps/library_size/selection_time.csv``.
    online : pandas.DataFrame
        ``tables/online_summary.csv``.
    race : pandas.DataFrame, optional
        ``tables/online_race.csv`` (the races against RRTConnect alone).
    margin : float
        The races' practical margin (``motion.online.race.margin``).
    motion_runs : dict
        Per motion seed: ``{"planning": planning_summary.json, "costs": costs_summary.json,
        "files": their paths below results/}`` (the summary links the files).
    sweeps : list of Sweep
        The synthetic and motion sweeps, in config order.
    level : float
        Coverage of the intervals in the tables.
    """

    synthetic: list[SyntheticTable]
    paper: pd.DataFrame
    table3: pd.DataFrame
    speedup: pd.DataFrame
    speedup_measured: pd.DataFrame
    topk: pd.DataFrame
    topk_timing: pd.DataFrame
    baselines: pd.DataFrame
    baseline_times: dict
    scaling: pd.DataFrame
    scaling_time: pd.DataFrame
    online: pd.DataFrame
    race: pd.DataFrame | None = None
    margin: float = 1.05
    motion_runs: dict[int, dict] = field(default_factory=dict)
    sweeps: list[Sweep] = field(default_factory=list)
    level: float = 0.9


# --------------------------------------------------------------------------- formatting


def _num(x, digits: int = 3) -> str:
    """A number with ``digits`` decimals; ``n/a`` for a missing one."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "n/a"
    return f"{float(x):.{digits}f}"


def _mean_std(mean, std, n_seeds: int) -> str:
    """``mean ± std`` over seeds (just the mean for a single seed)."""
    if n_seeds > 1:
        return f"{_num(mean)} ± {_num(std)}"
    return _num(mean)


def _seconds(t) -> str:
    """A wall time in s, or in ms below 0.1 s."""
    if t is None or math.isnan(float(t)):
        return "n/a"
    return f"{t:.3f} s" if t >= 0.1 else f"{t * 1e3:.2f} ms"


def _times(x, lo=None, hi=None) -> str:
    """A speedup ``4.5x``, with its interval ``[lo, hi]`` when both bounds are known."""
    if x is None or math.isnan(float(x)):
        return "n/a"
    cell = f"{x:.3g}x"
    if lo is not None and hi is not None and not (math.isnan(lo) or math.isnan(hi)):
        cell += f" [{lo:.3g}, {hi:.3g}]"
    return cell


def _link(path: str) -> str:
    return f"[{path}]({path})"


def _files(*paths: str) -> str:
    return "Files: " + ", ".join(_link(p) for p in paths) + "."


def _section(heading: str, statement: str, files: list[str], body: str) -> str:
    return f"{heading}\n\n{statement}\n{_files(*files)}\n\n{body}"


# --------------------------------------------------------------------------- sections


def _pivot(df: pd.DataFrame, row: str, col: str, cell, cols=None) -> tuple[list, list]:
    """Rows ``[label, cell(record) per column]`` of ``df`` by ``row`` x ``col`` (in file order)."""
    cols = list(dict.fromkeys(df[col])) if cols is None else cols
    rows = []
    for key in dict.fromkeys(df[row]):
        sub = df[df[row] == key].set_index(col)
        rows.append(
            [
                method_label(key, " *"),
                *[cell(key, c, sub.loc[c]) if c in sub.index else "n/a" for c in cols],
            ]
        )
    return cols, rows


def _paper_value(paper: pd.DataFrame, table: str, learner: str, dataset: str, metric: str):
    hit = paper[
        (paper["table"] == table)
        & (paper["learner"] == learner)
        & (paper["dataset"] == dataset)
        & (paper["metric"] == metric)
    ]
    return str(hit["value"].iloc[0]) if len(hit) else None


def _synthetic_section(run: RunTables) -> str:
    parts = ["## Synthetic study (paper V.A)\n"]
    for t in run.synthetic:
        n = int(t.table["n_seeds"].max())

        def cell(learner, d, r, t=t, n=n):
            ours = _mean_std(r["test_loss_mean"], r["test_loss_std"], n)
            ref = _paper_value(run.paper, t.paper_table, learner, d, "test_loss")
            return ours if ref is None else f"{ours} ({ref})"

        datasets, rows = _pivot(t.table, "learner", "dataset", cell, t.datasets)
        body = markdown_table(["Learner", *[DATASET_LABELS.get(d, d) for d in datasets]], rows)
        cmp = compare_with_paper(t.table, run.paper, t.paper_table, metrics=("test_loss",))
        if len(cmp) and n > 1:
            within = int((~cmp["beyond_2std"].astype(bool)).sum())
            body += (
                f"\n{within} of {len(cmp)} cells with a published value lie within 2 std of it.\n"
            )
        parts.append(
            _section(
                f"### {table_title(t.name)}",
                f"Average test loss (eq. 4), mean ± std over {n} seed(s); in brackets the "
                "paper's value (a single run), where it has one.",
                [
                    f"tables/{t.name}.csv",
                    f"tables/{t.name}_vs_paper.md",
                    "figures/synthetic_losses.png",
                ],
                body,
            )
        )
    parts.append(
        "Figure 1 (the plane of the relevant dimensions coloured by the selected primitive): "
        f"{_link('figures/figure1.png')}.\n"
    )
    return "\n".join(parts)


def _runs_statement(motion_runs: dict) -> str:
    lines, files = [], []
    for seed, r in sorted(motion_runs.items()):
        costs = costs_statement(r["costs"]["train"], r["costs"]["test"])
        lines.append(f"- Seed {seed}: {library_statement(r['planning'])}; {costs}.")
        files += r.get("files", [])
    return "\n".join(lines) + "\n" + _files(*files) + "\n"


def _table3(run: RunTables) -> str:
    n = int(run.table3["n_seeds"].max())
    first = run.baselines.set_index("method")["test_loss"]
    seed0 = min(run.motion_runs) if run.motion_runs else 0
    rows = []
    for r in run.table3.to_dict("records"):
        row = [
            method_label(r["learner"], " *"),
            _mean_std(r["train_loss_mean"], r["train_loss_std"], n),
            _mean_std(r["test_loss_mean"], r["test_loss_std"], n),
        ]
        if n > 1:
            row.append(_num(first.get(r["learner"], math.nan)))
        row.append(interval_cell(r["test_loss_mean"], r["test_loss_lo"], r["test_loss_hi"]))
        row += ["yes" if r.get(f"beats_{ref}") is True else "" for ref in ("euclidean", "constant")]
        row += [
            _paper_value(run.paper, "table3", r["learner"], r["dataset"], m) or "n/a"
            for m in ("train_loss", "test_loss")
        ]
        rows.append(row)
    header = ["Learner", "train loss", "test loss"]
    header += [f"test loss, seed {seed0} alone"] if n > 1 else []
    header += [f"test loss [{100 * run.level:g} % interval]", "beats Euclidean"]
    header += ["beats constant", "paper train", "paper test"]
    return _section(
        "### Table III: motion primitives",
        "Average train and test loss (eq. 4, failure rate above the best primitive's), mean "
        f"± std over {n} library seed(s), with a paired bootstrap interval over the test "
        "problems (pooled over seeds) and whether the whole interval of the difference "
        "against Euclidean and against the constant choice is below zero; beside the "
        "paper's values (* = not from the paper).",
        ["tables/table3_motion.csv", "tables/table3_motion_vs_paper.md", "figures/figure2.png"],
        markdown_table(header, rows),
    )


def _speedup(run: RunTables) -> str:
    df = run.speedup.merge(run.speedup_measured, on="learner", how="left", sort=False)
    rows = [
        [
            method_label(r.learner, " *"),
            _num(r.failure_rate),
            f"{r.expected_s_nominal:.3f} s",
            _times(r.speedup_nominal),
            _seconds(r.expected_s_measured),
            _times(r.speedup_measured),
        ]
        for r in df.itertuples()
    ]
    header = "Learner|failure rate f|T, nominal|speedup, nominal|T, measured|speedup, measured"
    return _section(
        "### Speedup with fallback to planning",
        "Expected time per query T = (1 - f) t_adapt + f t_plan, f the failure rate of the "
        "selected primitive: with the paper's nominal times (`motion.speedup`) and with the "
        "adaptation and planning times measured in this run (a measurement).",
        ["tables/speedup.csv", "tables/speedup_measured.csv", "figures/speedup.png"],
        markdown_table(header.split("|"), rows),
    )


def _topk(run: RunTables) -> str:
    timing = run.topk_timing.set_index(["learner", "k"])

    def cell(learner, k, r):
        if (learner, k) not in timing.index:
            return _num(r["failure_rate"])
        return f"{_num(r['failure_rate'])} ({_seconds(timing.at[(learner, k), 'expected_s'])})"

    ks, rows = _pivot(run.topk, "learner", "k", cell, sorted(run.topk["k"].unique()))
    return _section(
        "### Top-k retrieval with fallback (not from the paper)",
        "Probability that the k nearest primitives all fail their one adaptation attempt; in "
        "brackets the expected online time with measured times (a measurement).",
        ["tables/topk.csv", "tables/topk_timing.csv", "figures/topk.png"],
        markdown_table(["Learner", *[f"k = {k}" for k in ks]], rows),
    )


def _baselines(run: RunTables) -> str:
    times = run.baseline_times.get("selection_seconds_median", {})
    rows = [
        [
            r.label if bool(r.from_paper) else f"{r.label} *",
            _num(r.train_loss),
            interval_cell(r.test_loss, r.test_loss_lo, r.test_loss_hi),
            "yes" if r.beats_euclidean is True else "",
            "yes" if r.beats_constant is True else "",
            _num(r.test_selected_cost),
            f"{times[r.method] * 1e6:.0f}" if r.method in times else "n/a",
        ]
        for r in run.baselines.itertuples()
    ]
    header = (
        "Method|train loss|test loss [interval]|beats Euclidean|beats constant|"
        "failure rate of selection|selection time (µs)"
    )
    return _section(
        "### Baselines beside Table III (* = not from the paper)",
        "Every selector on the first library seed: the paper's learners, the cost "
        "predictors, scikit-learn NCA, Lightning-style retrieval and the full collision "
        f"scan of every library path; {100 * run.level:g} % paired bootstrap intervals over "
        "test problems; selection time is the median of single queries (a measurement).",
        ["tables/table3_baselines.csv", "tables/table3_baselines.md"],
        markdown_table(header.split("|"), rows),
    )


def _motion_section(run: RunTables) -> str:
    return "\n".join(
        [
            "## Motion study (paper V.B)\n",
            _runs_statement(run.motion_runs),
            _table3(run),
            _speedup(run),
            _topk(run),
            _baselines(run),
        ]
    )


def _scaling_section(run: RunTables) -> str:
    sizes, rows = _pivot(run.scaling, "method", "size", lambda _m, _s, r: _num(r["test_loss"]))
    best = run.scaling.groupby("size", sort=False)["best_cost"].first()
    rows.append(["best primitive (mean min cost)", *[_num(best[s]) for s in sizes]])
    t_sizes, t_rows = _pivot(
        run.scaling_time, "method", "size", lambda _m, _s, r: f"{r['single_median_s'] * 1e6:.0f}"
    )
    d = "sweeps/library_size"
    return _section(
        "## Library-size scaling (not from the paper)",
        "Test loss and selection time against the library size; a size-s library is the "
        "first s primitives of one planned pool, with its own training edges.",
        [
            f"{d}/table.csv",
            f"{d}/selection_time.csv",
            f"{d}/scaling_summary.md",
            f"{d}/scaling.png",
        ],
        "Average test loss:\n\n"
        + markdown_table(["Method", *[str(s) for s in sizes]], rows)
        + "\nSelection time per single query (µs, median; a measurement):\n\n"
        + markdown_table(["Method", *[str(s) for s in t_sizes]], t_rows),
    )


def _online_rows(df: pd.DataFrame) -> list[list[str]]:
    def versus(r, ref: str) -> str:
        if r.method == ref:
            return "reference"
        key = f"speedup_vs_{ref}"
        return _times(getattr(r, key), getattr(r, f"{key}_lo"), getattr(r, f"{key}_hi"))

    return [
        [
            method_label(r.method, " *"),
            _num(r.success_rate, 2),
            "-" if r.method in PLANNER_LABELS else _num(r.fallback_rate, 2),
            _seconds(r.mean_s),
            _seconds(r.median_s),
            versus(r, "prmstar"),
            versus(r, "rrtconnect"),
            _num(r.path_ratio_median, 2),
        ]
        for r in df.itertuples()
    ]


def _online_section(run: RunTables) -> str:
    header = (
        "Method|success|fallback rate|mean time|median time|x PRM* [90 %]|x RRTConnect [90 %]"
        "|path / PRM* (median)"
    ).split("|")
    everything = run.online[run.online["problems"] == "all"]
    solved = run.online[run.online["problems"] == "prmstar_solved"]
    n_all = int(everything["n_problems"].max())
    body = markdown_table(header, _online_rows(everything))
    if len(solved) and int(solved["n_problems"].max()) < n_all:
        body += (
            f"\nOn the {int(solved['n_problems'].max())} problems PRM* solved:\n\n"
            + markdown_table(header, _online_rows(solved))
        )
    else:
        body += f"\nPRM* solved all {n_all} problems.\n"
    if run.race is not None and len(run.race):
        race = run.race[run.race["problems"] == "any_solved"].assign(study="main study")
        body += "\n" + race_markdown(race, "study", run.level, run.margin) + "\n"
    return _section(
        "## The measured online pipeline (not from the paper)",
        f"Wall time per problem on {n_all} test problems (a measurement): each selector picks "
        "one primitive, adapts it once and plans with PRM* on failure; PRM* and RRTConnect "
        "plan from scratch. Speedup: ratio of mean times, in brackets a 90 % paired bootstrap "
        "interval over problems.",
        [
            "tables/online_summary.csv",
            "tables/online.csv",
            "tables/online_race.csv",
            "tables/online.md",
            "figures/online.png",
        ],
        body,
    )


def _sweeps_section(run: RunTables) -> str:
    parts = ["## Sweeps\n"]
    for s in run.sweeps:
        param = str(s.table["param"].iloc[0]) if len(s.table) else s.name
        n = int(s.table["n_seeds"].max()) if len(s.table) else 0
        t = s.table
        cells = (t["test_loss_mean"], t["test_loss_lo"], t["test_loss_hi"])
        t = t.assign(cell=[interval_cell(*c) for c in zip(*cells, strict=True)])
        values, rows = _pivot(t, "learner", "value", lambda _lr, _v, r: r["cell"])
        over = "test problems (paired bootstrap)" if n == 1 else f"{n} seeds (Student t)"
        parts.append(
            _section(
                f"### `{s.name}`: {param} on {s.on}",
                f"Average test loss as {param} varies, with its {100 * run.level:g} % interval "
                f"over {over}; `sweeps/{s.name}/table.md` has each selector's paired "
                "difference against the reference.",
                [f"sweeps/{s.name}/table.csv", f"sweeps/{s.name}/plot.png"],
                markdown_table(["Learner", *[f"{param} = {v:g}" for v in values]], rows)
                + "\nThe same selectors ranked at each value:\n\n"
                + sweep_ordering_markdown(s.table),
            )
        )
    if not run.sweeps:
        parts.append("No sweeps are configured.\n")
    return "\n".join(parts)


def _conclusions_section(run: RunTables) -> str:
    body, wins = synthetic_conclusions([(t.table, t.paired, t.datasets) for t in run.synthetic])
    times = run.baseline_times.get("selection_seconds_median", {})
    lines = motion_conclusions(run.baselines, times, run.level)
    lines += scaling_conclusions(run.scaling, run.scaling_time)
    where = ", ".join(wins) if wins else "none"
    return (
        "## Which selector to pick\n\n"
        'Read from the tables below (* = not from the paper). "Better" / "worse": '
        f"the whole {100 * run.level:g} % interval of the paired difference is below / "
        "above zero (synthetic: Student-t over seeds; motion: bootstrap over test "
        "problems).\n\n### Synthetic study\n\n"
        + body
        + f"\nDatasets where the best paper learner beats the best cost predictor: {where}."
        "\n\n### Motion study (first library seed)\n\n" + "\n".join(lines) + "\n"
    )


def summary_markdown(run: RunTables) -> str:
    """The results summary of one run as Markdown.

    Parameters
    ----------
    run : RunTables
        The run's loaded tables and the paper's published values.

    Returns
    -------
    str
        The page: the synthetic study (Tables I and II beside the paper), the motion study
        (Table III, speedup, top-k, baselines including the full scan), the library-size
        scaling, the online pipeline and the sweeps, each section with a one-line statement
        of what its table is and links to its files (relative to ``results/``).
    """
    head = (
        "# Results summary\n\n"
        "Generated by the workflow (rule `summary`) from the tables of this run: every number "
        "below is read from the files linked in its section. Times are measurements on the "
        "machine that ran the study and differ between runs; the losses and failure rates "
        "are determined by the config (with `motion.planning.termination: time` the library "
        "depends on machine speed). The paper's values come from "
        "`workflow/resources/paper_results.csv`; deviations and their reasons are in "
        "`docs/reading.md`.\n"
    )
    return "\n".join(
        [
            head,
            _conclusions_section(run),
            _synthetic_section(run),
            _motion_section(run),
            _scaling_section(run),
            _online_section(run),
            _sweeps_section(run),
        ]
    )


__all__ = ["RunTables", "Sweep", "SyntheticTable", "summary_markdown"]
