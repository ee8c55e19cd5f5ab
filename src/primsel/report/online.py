"""Markdown and figure of the measured online pipeline (not from the paper).

Rendered from the online data files: the per-method summary rows of
:func:`primsel.online.stats.online_summary` (``online_summary.csv``) and the
per-problem runs of :mod:`primsel.online.pipeline` (``{method}_online.npz``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from primsel.report.plots import plt, save_figure
from primsel.report.tables import interval_cell, markdown_table, method_label


def _fmt_s(t: float) -> str:
    """A time per problem: milliseconds below 10 ms, else seconds."""
    if t != t:
        return "n/a"
    if t < 0.01:
        return f"{t * 1e3:.2f} ms"
    return f"{t:.3f} s"


def _fmt_x(x: float, lo: float | None = None, hi: float | None = None) -> str:
    """A speedup, with its interval when given."""
    if x != x:
        return "n/a"
    if lo is None or hi is None:
        return f"{x:.3g}x"
    return f"{x:.3g}x [{lo:.3g}, {hi:.3g}]"


def _is_pipeline(row: dict) -> bool:
    """True for a summary row of a select-adapt-fallback run (a planner's has no stages)."""
    return not math.isnan(row["select_median_s"])


def _speedup_cell(row: dict, reference: str) -> str:
    if row["method"] == reference:
        return "reference"
    key = f"speedup_vs_{reference}"
    return _fmt_x(row.get(key, math.nan), row.get(key + "_lo"), row.get(key + "_hi"))


def _uncertified_cell(r: dict) -> str:
    """The count of adapted paths that passed at e but were not certified; ``-`` for a
    planner or a summary without the column."""
    value = r.get("n_uncertified")
    if not _is_pipeline(r) or value is None or value != value:
        return "-"
    return str(int(float(value)))


def _vs_cell(r: dict, prefix: str, ref: str) -> str:
    """A paired difference against ``ref`` with its interval; ``-`` where there is none."""
    key = f"{prefix}diff_vs_{ref}"
    value = r.get(key, math.nan)
    if value is None or value != value:
        return "-"
    cell = interval_cell(value, r[f"{key}_lo"], r[f"{key}_hi"], digits=2, sign="+")
    beats = r.get(f"{prefix}beats_{ref}")
    return cell + (" **beats**" if beats is True or beats == "True" else "")


def online_markdown(
    summary: list[dict],
    *,
    n_primitives: int,
    seed: int,
    plan_time_s: float,
    rrtconnect_cap_s: float,
    nominal_adapt_s: float,
    nominal_plan_s: float,
    learners: Sequence[str] = (),
    level: float = 0.9,
) -> str:
    """The Markdown summary of the online pipeline.

    Parameters
    ----------
    summary : list of dict
        The rows of :func:`primsel.online.stats.online_summary` (as read back
        from ``online_summary.csv``).
    n_primitives : int
        The library size.
    seed : int
        The motion seed of the problems.
    plan_time_s : float
        PRM*'s time (from scratch and as the fallback).
    rrtconnect_cap_s : float
        RRTConnect's cap.
    nominal_adapt_s, nominal_plan_s : float
        The paper's nominal adaptation and planning times.
    learners : sequence of str
        The methods that are learners (the best of them is named).
    level : float
        The coverage of the bootstrap intervals in ``summary``.

    Returns
    -------
    str
        The measurement over all problems and over those PRM* solved, the best learner,
        and the paper's formula with nominal and with measured times beside the measured
        mean.
    """
    by_set: dict[str, list[dict]] = {}
    for row in summary:
        by_set.setdefault(row["problems"], []).append(row)
    every = by_set["all"]
    n = every[0]["n_problems"]
    pct = f"{level * 100:.0f} %"
    header = [
        "Method",
        "success",
        "fallback rate",
        "uncertified",
        f"fallback − Euclidean [{pct}]",
        f"fallback − constant [{pct}]",
        "selection (median)",
        "mean",
        "median",
        "p10",
        "p90",
        f"x PRM* {plan_time_s:g} s [{pct}]",
        f"x RRTConnect [{pct}]",
        "path / PRM* (median)",
    ]

    def measured(rows):
        return markdown_table(
            header,
            [
                [
                    method_label(r["method"], " *"),
                    f"{r['success_rate']:.2f}",
                    f"{r['fallback_rate']:.2f}" if _is_pipeline(r) else "-",
                    _uncertified_cell(r),
                    _vs_cell(r, "fallback_", "euclidean"),
                    _vs_cell(r, "fallback_", "constant"),
                    _fmt_s(r["select_median_s"]) if _is_pipeline(r) else "-",
                    _fmt_s(r["mean_s"]),
                    _fmt_s(r["median_s"]),
                    _fmt_s(r["p10_s"]),
                    _fmt_s(r["p90_s"]),
                    _speedup_cell(r, "prmstar"),
                    _speedup_cell(r, "rrtconnect"),
                    f"{r['path_ratio_median']:.2f}"
                    if r["path_ratio_median"] == r["path_ratio_median"]
                    else "n/a",
                ]
                for r in rows
            ],
        )

    text = [
        "## The measured online pipeline (not from the paper)\n",
        f"The first {n} test problems of motion seed {seed}, library of {n_primitives} "
        "primitives. Each selector picks one primitive (one query), it is adapted once "
        f"(the study's round budget), and on failure PRM* plans from scratch for "
        f"{plan_time_s:g} s. Beside it, from scratch on the same problems: PRM* for "
        f"{plan_time_s:g} s (the paper's baseline) and RRTConnect to its first solution "
        f"(capped at {rrtconnect_cap_s:g} s). Times are wall clock per problem on this "
        "machine (a measurement: reruns differ). Fallback − Euclidean / constant: the "
        "paired difference of fallback rates with that selector's pipeline, **beats** where "
        "the whole interval is below zero. Speedup: ratio of mean times, in brackets "
        f"a {pct} paired bootstrap interval over problems. Path / PRM*: median over the "
        "problems both solved of the path length over PRM*'s. Uncertified: adapted paths "
        "that passed the adaptation's checks at resolution e but whose motions could not "
        "be certified collision-free; they fell back to PRM* (counted in the fallback "
        "rate).\n",
        f"### All {n} problems\n",
        measured(every),
    ]
    best = [r for r in every if r["method"] in set(learners)]
    if best:
        b = max(best, key=lambda r: r["speedup_vs_prmstar"])
        text.append(
            f"Best learner by mean time: {method_label(b['method'])}, "
            f"{_speedup_cell(b, 'prmstar')} over PRM* and "
            f"{_speedup_cell(b, 'rrtconnect')} over RRTConnect.\n"
        )
    solved = by_set.get("prmstar_solved")
    if not solved:
        text.append(f"PRM* solved none of the {n} problems.\n")
    elif solved[0]["n_problems"] == n:
        text.append(f"PRM* solved all {n} problems (so no separate table for those).\n")
    else:
        m = solved[0]["n_problems"]
        text += [
            f"### The {m} problems PRM* solved\n",
            "On the problems PRM* did not solve, the planners from scratch and every "
            f"fallback usually run to their limit (PRM* {plan_time_s:g} s, RRTConnect its "
            f"{rrtconnect_cap_s:g} s cap), which can dominate a mean.\n",
            measured(solved),
        ]
    pipe = [r for r in every if r["formula_nominal_s"] == r["formula_nominal_s"]]
    if pipe:
        text += [
            "### The paper's formula beside the measurement (all problems)\n",
            f"f = the measured fallback rate. Paper: T = (1 - f) {nominal_adapt_s:g} s + "
            f"f {nominal_plan_s:g} s, speedup {nominal_plan_s:g} s / T (nominal times). "
            "Same formula with measured times: T = t_sel+adapt + f t_PRM*, with the measured "
            "mean selection + adaptation time per problem (a failed attempt is paid too, "
            "hence no 1 - f) and the measured mean PRM* time, speedup t_PRM* / T. Measured: "
            "the mean time per problem and the speedup of the table above.\n",
            markdown_table(
                [
                    "Method",
                    "f",
                    "T paper formula",
                    "speedup (formula)",
                    "t_sel+adapt",
                    "t_PRM*",
                    "T formula, measured times",
                    "speedup (formula, measured times)",
                    "T measured",
                    "speedup measured",
                ],
                [
                    [
                        method_label(r["method"], " *"),
                        f"{r['fallback_rate']:.2f}",
                        _fmt_s(r["formula_nominal_s"]),
                        _fmt_x(r["formula_nominal_speedup"]),
                        _fmt_s(r["formula_adapt_s"]),
                        _fmt_s(r["formula_plan_s"]),
                        _fmt_s(r["formula_measured_s"]),
                        _fmt_x(r["formula_measured_speedup"]),
                        _fmt_s(r["mean_s"]),
                        _fmt_x(r["speedup_vs_prmstar"]),
                    ]
                    for r in pipe
                ],
            ),
        ]
    return "\n".join(text)


# --------------------------------------------------------------------------- figure

#: Outcome of a problem -> (colour, marker, legend label).
OUTCOMES = {
    "adapted": ("tab:green", "o", "adapted (no fallback)"),
    "fallback": ("tab:orange", "o", "adaptation failed, PRM* fallback solved"),
    "planned": ("tab:blue", "o", "planned from scratch"),
    "failed": ("tab:red", "x", "no path"),
}


def outcomes(run: dict) -> np.ndarray:
    """Per-problem outcome names of a run.

    Parameters
    ----------
    run : dict of (n,) arrays
        A run of :func:`~primsel.online.pipeline.run_online` or
        :func:`~primsel.online.pipeline.run_planner_baseline`.

    Returns
    -------
    (n,) str array
        Keys of :data:`OUTCOMES`.
    """
    success = np.asarray(run["success"], dtype=bool)
    if "adapt_success" in run:
        adapted = np.asarray(run["adapt_success"], dtype=bool)
        if "adapt_certified" in run:  # an uncertified adaptation fell back
            adapted = adapted & np.asarray(run["adapt_certified"], dtype=bool)
        ok = np.where(adapted, "adapted", "fallback")
    else:
        ok = np.full(success.shape, "planned")
    return np.where(success, ok, "failed")


def plot_online_times(
    runs: dict[str, dict[str, np.ndarray]],
    png,
    pdf=None,
    *,
    marks: dict[str, float] | None = None,
) -> None:
    """Time per problem of every method, one row each (first method on top), log time axis.

    Points: one per problem, jittered vertically, coloured by outcome; black diamond: mean
    (the number at the right), black bar: median.

    Parameters
    ----------
    runs : dict
        Method name -> its run (the arrays of a ``{method}_online.npz``).
    png, pdf : path
        Where to save the figure (``pdf`` optional).
    marks : dict, optional
        Label -> a time drawn as a dashed vertical line (e.g. the paper's nominal 0.1 s
        adaptation and 1 s plan).

    Returns
    -------
    None
    """
    names = list(runs)
    if not names:
        raise ValueError("no runs to plot")
    n_rows = len(names)
    marks = dict(marks or {})
    fig, ax = plt.subplots(figsize=(9, 0.4 * n_rows + 1.6), layout="constrained")
    jitter = np.random.default_rng(0)
    t_all = np.concatenate([np.asarray(runs[m]["total_s"], dtype=np.float64) for m in names])
    t_all = np.concatenate([t_all, list(marks.values())])
    lo = max(float(t_all.min()), 1e-6) / 2
    hi = float(t_all.max()) * 2
    seen = set()
    for row, name in enumerate(names):
        y = n_rows - 1 - row
        t = np.asarray(runs[name]["total_s"], dtype=np.float64)
        kind = outcomes(runs[name])
        dy = jitter.uniform(-0.28, 0.28, size=t.shape)
        for key, (colour, marker, label) in OUTCOMES.items():
            sel = kind == key
            if not sel.any():
                continue
            ax.scatter(
                t[sel],
                y + dy[sel],
                s=14,
                c=colour,
                marker=marker,
                alpha=0.6,
                linewidths=0.8 if marker == "x" else 0,
                label=label if key not in seen else None,
                zorder=2,
            )
            seen.add(key)
        mean, median = float(t.mean()), float(np.median(t))
        ax.plot([median, median], [y - 0.38, y + 0.38], color="k", lw=1.6, zorder=3)
        ax.scatter([mean], [y], marker="D", s=28, c="k", zorder=4)
        ax.annotate(
            f"{mean:.3f} s" if mean >= 0.01 else f"{mean * 1e3:.2f} ms",
            xy=(1.0, y),
            xycoords=("axes fraction", "data"),
            xytext=(4, 0),
            textcoords="offset points",
            va="center",
            fontsize=8,
        )
    for label, value in marks.items():
        ax.axvline(value, color="0.35", ls="--", lw=0.9, zorder=1)
        ax.annotate(
            label,
            xy=(value, 1.0),
            xycoords=("data", "axes fraction"),
            xytext=(0, 3),
            textcoords="offset points",
            ha="center",
            va="bottom",
            fontsize=7,
            color="0.25",
        )
    ax.set_xscale("log")
    ax.set_xlim(lo, hi)
    ax.set_ylim(-0.6, n_rows - 0.4)
    ax.set_yticks(range(n_rows), [method_label(m) for m in reversed(names)], fontsize=8)
    ax.set_xlabel("wall time per problem (s, log scale): select + adapt + fallback, or plan")
    ax.scatter([], [], marker="D", s=28, c="k", label="mean (value at right)")
    ax.plot([], [], color="k", lw=1.6, label="median")
    fig.legend(fontsize=7, loc="outside lower center", ncol=3, frameon=False)
    ax.grid(axis="x", which="major", alpha=0.3)
    save_figure(fig, png, pdf)


__all__ = [
    "OUTCOMES",
    "online_markdown",
    "outcomes",
    "plot_online_times",
]
