"""Figure of the measured online pipeline: time per problem per method (not from the paper)."""

from __future__ import annotations

import numpy as np

from primsel.motion.online import method_label
from primsel.plots import plt, save_figure

#: Outcome of a problem -> (colour, marker, legend label).
OUTCOMES = {
    "adapted": ("tab:green", "o", "adapted (no fallback)"),
    "fallback": ("tab:orange", "o", "adaptation failed, PRM* fallback solved"),
    "planned": ("tab:blue", "o", "planned from scratch"),
    "failed": ("tab:red", "x", "no path"),
}


def outcomes(run: dict) -> np.ndarray:
    """Per-problem outcome names (keys of :data:`OUTCOMES`) of a run."""
    success = np.asarray(run["success"], dtype=bool)
    if "adapt_success" in run:
        ok = np.where(np.asarray(run["adapt_success"], dtype=bool), "adapted", "fallback")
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
    (the number at the right), black bar: median.  ``marks`` maps a label to a time drawn as
    a dashed vertical line (e.g. the paper's nominal 0.1 s adaptation and 1 s plan).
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


__all__ = ["OUTCOMES", "outcomes", "plot_online_times"]
