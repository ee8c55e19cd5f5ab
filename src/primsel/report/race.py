"""The race of the library against RRTConnect, in Markdown (difficulty levels, scenarios)."""

from __future__ import annotations

import pandas as pd

from primsel.report.tables import markdown_table, method_label


def _ratio(r, key: str) -> str:
    if r[key] != r[key]:
        return "n/a"
    return f"{r[key]:.2f}x [{r[key + '_lo']:.2f}, {r[key + '_hi']:.2f}]"


def race_markdown(verdicts: pd.DataFrame, group: str, level: float, margin: float) -> str:
    """A table of every setting's races against RRTConnect alone, and one verdict each.

    Parameters
    ----------
    verdicts : pandas.DataFrame
        :func:`primsel.online.comparison.race_verdicts`' rows.
    group : str
        The setting's column (``level``, ``scenario``).
    level : float
        The intervals' coverage.
    margin : float
        The practical margin of a win (the whole interval of the ratio of means above it).

    Returns
    -------
    str
        Markdown: the table, then per setting which races beat RRTConnect at the margin
        and the best ratio of medians.
    """
    pct = f"{round(100 * level)} %"
    lines = [
        f"Races of the library (its k best primitives, adapted and/or repaired) against "
        f"RRTConnect from scratch in a second process, against RRTConnect alone: wall time "
        f"from the request until both sides have returned with the first certified path, "
        f"every overhead in, over the problems some method solved "
        f"({pct} paired intervals; a race beats RRTConnect at the margin when the whole "
        f"interval of its ratio of means lies above {margin:.2f}). The overhead is the "
        f"race's time over RRTConnect's alone (ratio of medians) on the problems both solved "
        f"and the library side lost: the price of racing where the library never wins.",
        "",
    ]
    rows = []
    for r in verdicts.to_dict("records"):
        rows.append(
            [
                str(r[group]),
                method_label(str(r["method"]).removesuffix("+race")),
                f"{int(r['n_problems'])} ({int(r['n_left_out'])})",
                _ratio(r, "speedup"),
                _ratio(r, "median_speedup"),
                _ratio(r, "geomean_speedup"),
                f"{r['library_win_share']:.2f}",
                "yes" if r["beats_at_margin"] in (True, "True") else "no",
                f"{_ratio(r, 'overhead_median')} ({int(r['n_library_lost'])})",
            ]
        )
    header = [
        group,
        "race",
        "problems (left out)",
        "ratio of means",
        "ratio of medians",
        "geometric mean",
        "library won",
        f"beats at {margin:.2f}",
        "overhead where the library lost (problems)",
    ]
    lines += [markdown_table(header, rows), ""]
    for name, g in verdicts.groupby(group, sort=False):
        wins = g[g["beats_at_margin"].isin((True, "True"))]
        best = g.loc[g["median_speedup"].idxmax()] if g["median_speedup"].notna().any() else None
        said = (
            "no race beats RRTConnect at the margin"
            if wins.empty
            else "beats RRTConnect at the margin: "
            + ", ".join(method_label(m.removesuffix("+race")) for m in wins["method"])
        )
        if best is not None:
            label = method_label(best["method"].removesuffix("+race"))
            said += f"; the best ratio of medians is {label}'s, {_ratio(best, 'median_speedup')}"
        over = g["overhead_median"].dropna()
        if len(over):
            said += (
                f"; where the library side lost, a race took {over.min():.2f}x to "
                f"{over.max():.2f}x RRTConnect's time alone (medians)"
            )
        lines.append(f"- **{name}**: {said}.")
    return "\n".join(lines)


__all__ = ["race_markdown"]
