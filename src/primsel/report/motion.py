"""Rendering of the motion study's reports and figures (adaptation report, Figure 2, speedup)."""

from __future__ import annotations

import numpy as np

from primsel.report.plots import plt, save_figure
from primsel.report.tables import markdown_table, method_label


def adaptation_report_markdown(diag: dict) -> str:
    """The adaptation report: (a) the length cap, (b) the round budget, (c) the histogram.

    Parameters
    ----------
    diag : dict
        :func:`primsel.motion.adaptation.adaptation_diagnostics`'s result, wall times
        included (the calibration paragraph quotes them). Without a ``cap`` entry (no
        sampled pair collides) only the header is written.

    Returns
    -------
    str
        The Markdown report.
    """
    p = diag["params"]
    lines = [
        "# Adaptation report",
        "",
        f"{diag['n_pairs']} sampled test pairs x {diag['n_trials']} trials; "
        f"{diag['n_colliding']} pairs ({diag['colliding_fraction']:.0%}) collide at the first "
        f"check at resolution e = {p['resolution']} rad and run trials; the others cost 0.",
        f"Parameters: sigma = {p['sigma_deg']} deg, taper = {p['taper']}, merge gap = "
        f"{p['merge_gap']}, round budget = {p['max_rounds']}, length cap = {p['length_cap']}x.",
        "",
        "A trial's random numbers do not depend on the budget or the cap, so one run to the",
        "largest budget without a cap gives the outcome under every smaller budget and cap.",
        "",
    ]
    if "cap" not in diag:
        return "\n".join(lines + ["No sampled pair collides; nothing to report.", ""])
    cap, bud, hist = diag["cap"], diag["budget"], diag["histogram"]
    lines += [
        "## (a) The dense-length cap exists and does not change the rates",
        "",
        "A trial whose dense path grows beyond the cap times its initial length fails. "
        f"At the default budget ({bud['default_budget']} rounds):",
        "",
        markdown_table(
            ["cap", "mean rate (colliding pairs)", "pairs whose rate changes vs no cap"],
            [
                [f"{c['cap']:g}x", f"{c['mean_rate']:.3f}", str(c["pairs_changed"])]
                for c in cap["per_cap"]
            ]
            + [["none", f"{cap['no_cap']['mean_rate']:.3f}", "-"]],
        ),
        f"Failed trials reach a median {cap['max_length_ratio_failed']['median']:.2f}x and a 99th "
        f"percentile {cap['max_length_ratio_failed']['p99']:.2f}x of the initial length "
        f"(max {cap['max_length_ratio_failed']['max']:.2f}x, over the largest budget).",
        "",
        "## (b) The round budget binds",
        "",
        markdown_table(
            ["budget (rounds)", "mean rate", "rate 0", "0 < rate < 1", "rate 1"],
            [
                [
                    str(b["budget"]),
                    f"{b['mean_rate']:.3f}",
                    f"{b['frac_zero']:.0%}",
                    f"{b['frac_graded']:.0%}",
                    f"{b['frac_one']:.0%}",
                ]
                for b in bud["per_budget"]
            ],
        ),
        "Calibration: the straightforward numpy implementation of the same procedure takes "
        f"{bud['reference_seconds_per_round'] * 1e3:.2f} ms per round, so the paper's 0.1 s "
        f"cutoff is about {bud['reference_rounds_in_cutoff']:.0f} rounds of it; a failure at the "
        f"default budget costs it {bud['reference_failure_seconds_at_default'] * 1e3:.1f} ms. "
        f"The compiled kernel does {bud['checks_per_round']:.0f} configuration checks per round "
        f"at {bud['kernel_seconds_per_check_one_thread'] * 1e9:.0f} ns per check and thread; the "
        f"projected cost of the full study's matrices at this budget is "
        f"{bud['projected_full_study_seconds']:.0f} s on 2 cores.",
        "Successful trials succeed by round "
        + ", ".join(
            f"{v:.0f} ({float(q):.0%} quantile)"
            for q, v in bud["success_round_quantiles"].items()
            if v is not None
        )
        + ".",
        "",
        "## (c) Failure rates over colliding pairs are graded",
        "",
        f"At the default budget: {hist['frac_zero']:.0%} of colliding pairs at rate 0, "
        f"{hist['frac_graded']:.0%} strictly between 0 and 1, {hist['frac_one']:.0%} at 1 "
        f"(mean {hist['mean_rate']:.3f}; over all sampled pairs "
        f"{diag['rates_all_pairs']['mean_rate']:.3f}). Histogram: "
        "`results/figures/adaptation_histogram.png`.",
        "",
        markdown_table(
            ["failure rate", "colliding pairs"],
            [
                [f"[{a:.1f}, {b:.1f}{']' if i == len(hist['counts']) - 1 else ')'}", str(c)]
                for i, (a, b, c) in enumerate(
                    zip(hist["bin_edges"][:-1], hist["bin_edges"][1:], hist["counts"], strict=True)
                )
            ],
        ),
    ]
    return "\n".join(lines) + "\n"


def plot_rate_histogram(diag: dict, png, pdf=None) -> None:
    """Histogram of the colliding pairs' failure rates and the rates against the budget.

    Parameters
    ----------
    diag : dict
        :func:`primsel.motion.adaptation.adaptation_diagnostics`'s result; without a
        ``histogram`` entry the two panels stay empty.
    png : str or path-like
        PNG file.
    pdf : str or path-like, optional
        PDF file.
    """
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    if "histogram" in diag:
        h = diag["histogram"]
        axes[0].hist(h["rates"], bins=h["bin_edges"], color="tab:blue", edgecolor="k")
        axes[0].set_xlabel("failure rate over trials")
        axes[0].set_ylabel("colliding pairs")
        axes[0].set_title(f"default budget ({diag['budget']['default_budget']} rounds)")
        per = diag["budget"]["per_budget"]
        b = [x["budget"] for x in per]
        axes[1].plot(b, [x["mean_rate"] for x in per], "o-", label="mean failure rate")
        axes[1].plot(b, [x["frac_graded"] for x in per], "s-", label="fraction 0 < rate < 1")
        axes[1].set_xscale("log")
        axes[1].set_xlabel("round budget")
        axes[1].legend()
        axes[1].set_title("the budget binds")
        axes[1].grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, png, pdf)


def _draw_arm(ax, arm, q, **kw):
    pts = arm.joint_positions(np.asarray(q, dtype=float)[None, :])[0]
    ax.plot(pts[:, 0], pts[:, 1], "-o", ms=3, **kw)


def plot_problem_figure(arm, centres, radii, path, grid, feats, box, png, pdf=None, n_along=6):
    """Figure 2: the problem (obstacles, arm at start/goal and along the path) and its
    feature grid as a heat map.

    The keyword arguments are what a domain's ``figure_data`` returns.

    Parameters
    ----------
    arm : object
        The drawn robot: ``start_q``, ``goal_q`` and ``joint_positions(q)`` ((n, b, 2)
        body points for (n, dof) states).
    centres : (m, 2) array_like
        Obstacle centres.
    radii : (m,) array_like
        Obstacle radii.
    path : (p, dof) ndarray
        The library path; the robot is drawn at ``n_along`` interior waypoints.
    grid : (g * g, 2) ndarray
        Feature grid points, a square grid spanning [-box, box]^2.
    feats : (g * g,) ndarray
        The problem's features at the grid points (distance to the nearest obstacle).
    box : float
        Half width of the drawn square workspace.
    png : str or path-like
        PNG file.
    pdf : str or path-like, optional
        PDF file.
    n_along : int
        Number of intermediate poses drawn.
    """
    from matplotlib.patches import Circle

    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4.6))
    for a in (ax, bx):
        for c, r in zip(centres, radii, strict=True):
            a.add_patch(
                Circle(c, r, color="0.2" if a is ax else "w", fill=a is ax, lw=1 if a is bx else 0)
            )
        a.set_xlim(-box, box)
        a.set_ylim(-box, box)
        a.set_aspect("equal")
    for q in path[np.linspace(1, len(path) - 2, n_along).round().astype(int)]:
        _draw_arm(ax, arm, q, color="0.6", lw=1)
    _draw_arm(ax, arm, arm.start_q, color="tab:blue", lw=2.5, label="start")
    _draw_arm(ax, arm, arm.goal_q, color="darkred", lw=2.5, label="goal")
    ax.legend(loc="lower right", fontsize=8)
    ax.set_title("problem, start (blue), goal (dark red), library path (grey)", fontsize=9)
    n = int(round(np.sqrt(grid.shape[0])))
    half = box / (n - 1)  # pixels centred on the grid vertices
    im = bx.imshow(
        feats.reshape(n, n),
        origin="lower",
        extent=(-box - half, box + half, -box - half, box + half),
        cmap="viridis",
        interpolation="nearest",
    )
    bx.scatter(grid[:, 0], grid[:, 1], s=6, c="k")
    fig.colorbar(im, ax=bx, label="distance to nearest obstacle")
    bx.set_title(f"features: {n}x{n} grid of distances (0 inside)", fontsize=9)
    fig.tight_layout()
    save_figure(fig, png, pdf)


def plot_speedup(rows: list[dict], png, pdf=None) -> None:
    """Bars of the nominal and the measured speedup per learner.

    Parameters
    ----------
    rows : list of dict
        :func:`primsel.motion.speedup.speedup_rows` (``learner``, ``speedup_nominal``,
        ``speedup_measured``).
    png : str or path-like
        PNG file.
    pdf : str or path-like, optional
        PDF file.
    """
    fig, ax = plt.subplots(figsize=(8, 3.8))
    x = np.arange(len(rows))
    ax.bar(
        x - 0.2,
        [r["speedup_nominal"] for r in rows],
        0.4,
        label="paper's formula, nominal 0.1 s / 1 s",
    )
    ax.bar(
        x + 0.2,
        [r["speedup_measured"] for r in rows],
        0.4,
        label="measured adaptation and planning times",
    )
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set_xticks(
        x,
        [method_label(r["learner"], " *") for r in rows],
        rotation=30,
        ha="right",
        fontsize=8,
    )
    ax.set_ylabel("speedup over planning from scratch")
    ax.legend(fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    save_figure(fig, png, pdf)


def speedup_markdown(rows: list[dict], nominal_adapt_s: float, nominal_plan_s: float) -> str:
    """The paper's speedup formula beside the same formula with measured times.

    Parameters
    ----------
    rows : list of dict
        :func:`primsel.motion.speedup.speedup_rows`.
    nominal_adapt_s, nominal_plan_s : float
        The paper's nominal times.

    Returns
    -------
    str
    """
    md = markdown_table(
        [
            "Learner",
            "failure rate f",
            "T paper formula (s)",
            "speedup",
            "t_adapt measured (ms)",
            "t_plan measured (s)",
            "T measured (s)",
            "speedup measured",
        ],
        [
            [
                method_label(r["learner"], " *"),
                f"{r['failure_rate']:.3f}",
                f"{r['expected_s_nominal']:.3f}",
                f"{r['speedup_nominal']:.2f}x",
                f"{r['adapt_s_measured'] * 1e3:.3f}",
                f"{r['plan_s_measured']:.3f}",
                f"{r['expected_s_measured']:.3f}",
                f"{r['speedup_measured']:.2f}x",
            ]
            for r in rows
        ],
    )
    return (
        "## Speedup of retrieval + adaptation with fallback to planning\n\n"
        f"Paper formula T = (1 - f) {nominal_adapt_s} s + f {nominal_plan_s} s (the paper: "
        "0.89 x 0.1 + 0.11 x 1 = 0.199 s, five-fold); measured T = mean over test problems of "
        "the measured adaptation time of the selected primitive + f x the measured PRM* "
        "planning time. f is the mean failure rate of the selected primitive over the test "
        "problems.\n\n" + md
    )
