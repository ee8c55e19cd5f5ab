"""Figures of the study (matplotlib, headless, byte-stable: no timestamps)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402

from primsel.io import atomic_path  # noqa: E402
from primsel.report.tables import DATASET_LABELS, method_label  # noqa: E402
from primsel.selection.registry import SELECTORS  # noqa: E402


def save_figure(fig, png_path, pdf_path=None) -> None:
    """Write PNG (and PDF) atomically, without creation dates so reruns give identical files.

    The figure is closed afterwards.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    png_path : str or path-like
        PNG file (150 dpi); its folder is created.
    pdf_path : str or path-like, optional
        PDF file, if wanted.
    """
    Path(png_path).parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(png_path) as tmp:
        fig.savefig(tmp, dpi=150, format="png", metadata={"Software": None})
    if pdf_path is not None:
        with atomic_path(pdf_path) as tmp:
            fig.savefig(
                tmp,
                format="pdf",
                metadata={"CreationDate": None, "ModDate": None, "Producer": None},
            )
    plt.close(fig)


def plot_selection_panels(panels: list[dict], primitives_xy: np.ndarray, extent, png, pdf=None):
    """Figure 1: one panel per selector, the relevant plane coloured by the selected primitive.

    Parameters
    ----------
    panels : list of dict
        ``title`` and ``labels`` (an (ny, nx) image of primitive indices, row 0 at the
        bottom), as :func:`primsel.synthetic.figure1.figure1_panels` makes them; three
        per row.
    primitives_xy : (k, 2) ndarray
        The primitives in the plotted plane (k <= 10: one tab10 colour each).
    extent : tuple of float
        ``(left, right, bottom, top)`` of the images in plane coordinates.
    png : str or path-like
        PNG file.
    pdf : str or path-like, optional
        PDF file.
    """
    k = primitives_xy.shape[0]
    cmap = ListedColormap(plt.get_cmap("tab10").colors[:k])
    ncols = 3
    nrows = int(np.ceil(len(panels) / ncols))
    fig, axes = plt.subplots(nrows, ncols, figsize=(3.2 * ncols, 3.2 * nrows), squeeze=False)
    for ax, panel in zip(axes.flat, panels, strict=False):
        ax.imshow(
            panel["labels"],
            origin="lower",
            extent=extent,
            cmap=cmap,
            vmin=-0.5,
            vmax=k - 0.5,
            interpolation="nearest",
        )
        ax.scatter(primitives_xy[:, 0], primitives_xy[:, 1], c="k", marker="*", s=80)
        ax.scatter(
            primitives_xy[:, 0], primitives_xy[:, 1], c=range(k), cmap=cmap, marker="*", s=25
        )
        ax.set_title(panel["title"], fontsize=9)
        ax.set_xticks([])
        ax.set_yticks([])
    for ax in list(axes.flat)[len(panels) :]:
        ax.axis("off")
    fig.tight_layout()
    save_figure(fig, png, pdf)


def plot_loss_bars(tables: dict[str, pd.DataFrame], png, pdf=None, metric="test_loss"):
    """Grouped bars (learners within datasets) with ±std error bars, one panel per table.

    Parameters
    ----------
    tables : dict of str to pandas.DataFrame
        Panel title -> a :func:`~primsel.report.tables.summarise` table.
    png : str or path-like
        PNG file.
    pdf : str or path-like, optional
        PDF file.
    metric : str
        Metric plotted (``<metric>_mean`` bars, ``<metric>_std`` error bars; log scale).
    """
    fig, axes = plt.subplots(
        1, len(tables), figsize=(6.5 * len(tables), 4.0), squeeze=False, sharey=False
    )
    for ax, (title, df) in zip(axes.flat, tables.items(), strict=True):
        datasets = list(dict.fromkeys(df["dataset"]))
        learners = list(dict.fromkeys(df["learner"]))
        width = 0.8 / max(len(learners), 1)
        x = np.arange(len(datasets))
        for i, learner in enumerate(learners):
            sub = df[df["learner"] == learner].set_index("dataset").reindex(datasets)
            ax.bar(
                x + (i - (len(learners) - 1) / 2) * width,
                sub[f"{metric}_mean"],
                width,
                yerr=sub[f"{metric}_std"],
                capsize=2,
                label=method_label(learner, " *"),
                color=plt.get_cmap("tab20")(i % 20),
                # the selectors that are not from the paper are hatched
                hatch="" if learner not in SELECTORS or SELECTORS[learner].in_paper else "//",
            )
        ax.set_xticks(x, [DATASET_LABELS.get(d, d) for d in datasets])
        ax.set_yscale("log")
        ax.set_ylabel(metric.replace("_", " ") + " (log scale)")
        ax.set_title(title)
        ax.grid(axis="y", alpha=0.3, which="both")
    axes.flat[-1].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    fig.tight_layout()
    save_figure(fig, png, pdf)


def plot_sweep(table: pd.DataFrame, param: str, title: str, png, pdf=None) -> None:
    """Test loss against the swept value, one line per learner, with its interval.

    Parameters
    ----------
    table : pandas.DataFrame
        Columns learner, value, test_loss_mean, test_loss_std, and optionally
        test_loss_lo, test_loss_hi (error bars span the interval where given, else ± std).
    param : str
        The swept parameter (x-axis label).
    title : str
        Figure title.
    png : str or path-like
        PNG file.
    pdf : str or path-like, optional
        PDF file.
    """
    fig, ax = plt.subplots(figsize=(6.5, 4.0))
    for i, learner in enumerate(dict.fromkeys(table["learner"])):
        sub = table[table["learner"] == learner].sort_values("value")
        mean = sub["test_loss_mean"].to_numpy(dtype=float)
        if "test_loss_lo" in sub and sub["test_loss_lo"].notna().all():
            yerr = [mean - sub["test_loss_lo"].to_numpy(), sub["test_loss_hi"].to_numpy() - mean]
        else:
            yerr = sub["test_loss_std"]
        ax.errorbar(
            sub["value"],
            mean,
            yerr=yerr,
            marker="o",
            capsize=3,
            label=method_label(learner, " *"),
            color=plt.get_cmap("tab10")(i % 10),
        )
    ax.set_xlabel(param)
    ax.set_ylabel("test loss")
    ax.set_yscale("log")
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, png, pdf)


def plot_topk(df: pd.DataFrame, png, pdf=None) -> None:
    """Failure rate and expected online time against k, one line per learner.

    Parameters
    ----------
    df : pandas.DataFrame
        :func:`primsel.selection.topk.topk_rows` rows: learner, k, failure_rate,
        expected_s (s).
    png : str or path-like
        PNG file.
    pdf : str or path-like, optional
        PDF file.
    """
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.8))
    for i, learner in enumerate(dict.fromkeys(df["learner"])):
        sub = df[df["learner"] == learner]
        kw = {
            "marker": "o",
            "color": plt.get_cmap("tab10")(i % 10),
            "label": method_label(learner, " *"),
        }
        a.plot(sub["k"], sub["failure_rate"], **kw)
        b.plot(sub["k"], sub["expected_s"], **kw)
    a.set_xlabel("k (primitives tried)")
    a.set_ylabel("P(all k fail)")
    b.set_xlabel("k (primitives tried)")
    b.set_ylabel("expected online time (s)")
    for ax in (a, b):
        ax.grid(alpha=0.3)
    b.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, png, pdf)


def plot_library_scaling(losses: pd.DataFrame, times: pd.DataFrame, png, pdf=None) -> None:
    """Test loss (left) and selection time per query (right) against the library size.

    One line per method; the full collision scan dashed; log-2 size axis.

    Parameters
    ----------
    losses : pandas.DataFrame
        Columns size, method, test_loss and optionally best_cost (drawn dotted: the mean
        cost of the best primitive).
    times : pandas.DataFrame
        Columns size, method, single_median_s (s; plotted in µs on a log scale).
    png : str or path-like
        PNG file.
    pdf : str or path-like, optional
        PDF file.
    """
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.9))
    for i, method in enumerate(dict.fromkeys(losses["method"])):
        kw = {
            "marker": "o",
            "color": plt.get_cmap("tab10")(i % 10),
            "label": method_label(method, " (not a learner)"),
            "linestyle": "--" if method == "fullscan" else "-",
        }
        sub = losses[losses["method"] == method].sort_values("size")
        a.plot(sub["size"], sub["test_loss"], **kw)
        sub = times[times["method"] == method].sort_values("size")
        b.plot(sub["size"], sub["single_median_s"] * 1e6, **kw)
    if "best_cost" in losses:
        best = losses.groupby("size")["best_cost"].first().sort_index()
        # not a loss: the mean cost of the best primitive, which a loss is measured from
        a.plot(best.index, best.to_numpy(), ":", color="black", label="best primitive's cost")
        a.legend(fontsize=7, loc="upper left", handles=a.get_lines()[-1:])
    a.set_xlabel("library size (primitives)")
    a.set_ylabel("average test loss")
    b.set_xlabel("library size (primitives)")
    b.set_ylabel("selection time per query (µs)")
    b.set_yscale("log")
    for ax in (a, b):
        ax.set_xscale("log", base=2)
        sizes = sorted(losses["size"].unique())
        ax.set_xticks(sizes, [str(s) for s in sizes])
        ax.grid(alpha=0.3)
    b.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, png, pdf)


def plot_difficulty(
    methods: pd.DataFrame,
    losses: pd.DataFrame,
    level: float,
    png,
    pdf=None,
    group: str = "level",
):
    """Mean time per problem per setting, and the selectors' losses (the difficulty study's
    levels, or the MotionBenchMaker study's scenarios).

    Parameters
    ----------
    methods : pandas.DataFrame
        ``results/difficulty/table.csv``: level, method, role, fallback, success, mean_s,
        mean_s_lo, mean_s_hi.
    losses : pandas.DataFrame
        ``results/difficulty/losses.csv``: level, method, test_loss, test_loss_lo,
        test_loss_hi.
    level : float
        Coverage of the intervals (for the axis labels).
    png, pdf : path-like
        Output files.
    group : str
        The column naming the settings (``"level"``, ``"scenario"``).
    """
    methods = methods.rename(columns={group: "level"})
    losses = losses.rename(columns={group: "level"})
    levels = list(dict.fromkeys(methods["level"]))
    x = np.arange(len(levels))
    fig, (ax_time, ax_loss) = plt.subplots(1, 2, figsize=(12.0, 4.6))
    lines = [
        ("RRTConnect from scratch", methods["method"] == "rrtconnect"),
        ("PRM* to the learned pipeline's length", methods["method"] == "prmstar_equal_length"),
    ]
    for role, label in (
        ("fullscan", "full scan"),
        ("metric", "best learned metric"),
        ("predictor", "best cost predictor"),
    ):
        pick = (methods["role"] == role) & (methods["fallback"] == "rrtconnect")
        if pick.any():  # a domain without collision counting has no full scan
            lines.append((f"{label} + adapt + RRTConnect", pick))
    for i, (label, pick) in enumerate(lines):
        sub = methods[pick].set_index("level").reindex(levels)
        mean = sub["mean_s"].to_numpy(dtype=float)
        yerr = [mean - sub["mean_s_lo"].to_numpy(), sub["mean_s_hi"].to_numpy() - mean]
        color = plt.get_cmap("tab10")(i)
        # dodged sideways: the pipelines often share RRTConnect's time, and would hide it
        xs = x + 0.04 * (i - (len(lines) - 1) / 2)
        ax_time.errorbar(xs, mean, yerr=yerr, marker="o", capsize=3, label=label, color=color)
        for xi, yi, ok in zip(xs, mean, sub["success"], strict=True):
            if yi == yi:
                ax_time.annotate(
                    f"{ok:.0%}",
                    (xi, yi),
                    fontsize=6,
                    color=color,
                    # stacked by line, so that equal times keep readable labels
                    xytext=(5, 7 * (i - (len(lines) - 1) / 2)),
                    textcoords="offset points",
                )
    ax_time.set_yscale("log")
    ax_time.set_xticks(x, levels)
    ax_time.set_ylabel(f"mean wall time per problem, s ({100 * level:g} % interval)")
    ax_time.set_title("Time per problem (labels: success rate)")
    ax_time.legend(fontsize=7)
    for i, method in enumerate(dict.fromkeys(losses["method"])):
        sub = losses[losses["method"] == method].set_index("level").reindex(levels)
        mean = sub["test_loss"].to_numpy(dtype=float)
        yerr = [mean - sub["test_loss_lo"].to_numpy(), sub["test_loss_hi"].to_numpy() - mean]
        ax_loss.errorbar(
            x + 0.015 * (i - 7),
            mean,
            yerr=yerr,
            marker=".",
            capsize=2,
            label=method_label(method, " *"),
            color=plt.get_cmap("tab20")(i % 20),
        )
    ax_loss.set_xticks(x, levels)
    ax_loss.set_ylabel(f"test loss ({100 * level:g} % interval)")
    ax_loss.set_title("Selection: adaptation loss")
    ax_loss.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    save_figure(fig, png, pdf)
