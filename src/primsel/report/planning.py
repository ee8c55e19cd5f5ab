"""What the planned library of a motion run is made of, stated from its planning summary."""

from __future__ import annotations


def library_statement(planning: dict) -> str:
    """One clause on a run's library: its size, the planning outcome and what was skipped.

    Parameters
    ----------
    planning : dict
        ``planning_summary.json`` of a motion seed (:func:`primsel.motion.study.build_library`
        and the library job): ``library_size``, ``n_solved``, ``n_candidates_planned``,
        ``n_candidates_considered``, ``n_unsolved_discarded``, ``vertices_mean``,
        ``path_cost_mean``; optional ``pool_size``, ``distinct_paths`` and ``n_duplicates``.

    Returns
    -------
    str
        E.g. "a library of 100 primitives, the first of a pool of 200 (PRM* solved 330 of
        340 planned candidates; the pool took the first 310 candidates, skipping 8 unsolved
        and 102 whose path repeats one already in it; 2000 roadmap vertices and path length
        3.100 on average)".
    """
    p = planning
    pool = p.get("pool_size", p["library_size"])
    distinct = p.get("distinct_paths", False)
    text = f"a library of {p['library_size']} primitives"
    if pool != p["library_size"]:
        text += f", the first of a pool of {pool}"
    text += (
        f" (PRM* solved {p['n_solved']} of {p['n_candidates_planned']} planned candidates; "
        f"the pool took the first {p['n_candidates_considered']} candidates, skipping "
        f"{p['n_unsolved_discarded']} unsolved"
    )
    if "n_duplicates" in p and distinct:
        text += f" and {p['n_duplicates']} whose path repeats one already in it"
    elif "n_duplicates" in p:
        text += (
            f", and keeping {p['n_duplicates']} whose path repeats an earlier one "
            "(motion.pools.distinct_paths: false)"
        )
    return text + (
        f"; {p['vertices_mean']:.0f} roadmap vertices and path length "
        f"{p['path_cost_mean']:.3f} on average)"
    )
