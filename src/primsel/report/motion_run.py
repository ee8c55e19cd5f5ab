"""What a motion run's library and cost matrices are made of, stated from their summaries."""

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


def costs_statement(train: dict, test: dict) -> str:
    """One clause on a run's cost matrices: rates, graded pairs, uncertified successes.

    Parameters
    ----------
    train, test : dict
        The ``train`` and ``test`` entries of ``costs_summary.json``
        (:func:`primsel.motion.costs.assemble_data`); ``fraction_graded_of_colliding``,
        ``successful_trials`` and ``successful_trials_uncertified`` are optional (older runs).

    Returns
    -------
    str
        E.g. "500 training problems (10000 pairs) and 500 test problems (50000 pairs); mean
        failure rate 0.300 (train), 0.310 (test); 60% of the test pairs collide at the first
        check, 70% of those have a graded rate (0 < rate < 1); test problems where no
        primitive ever adapts: 3; of 900000 successful test trials, 3000 (0.3%) end on a
        path that passes at e but is not certified over the whole motion".
    """
    text = (
        f"{train['n_problems']} training problems ({train['n_pairs']} pairs) and "
        f"{test['n_problems']} test problems ({test['n_pairs']} pairs); mean failure rate "
        f"{train['mean_rate']:.3f} (train), {test['mean_rate']:.3f} (test); "
        f"{test['colliding_fraction']:.0%} of the test pairs collide at the first check"
    )
    if "fraction_graded_of_colliding" in test:
        text += (
            f", {test['fraction_graded_of_colliding']:.0%} of those have a graded rate "
            "(0 < rate < 1)"
        )
    none = test["problems_no_primitive_adapts"]
    text += f"; test problems where no primitive ever adapts: {none}"
    if test.get("successful_trials"):
        n, u = test["successful_trials"], test["successful_trials_uncertified"]
        text += (
            f"; of {n} successful test trials, {u} ({u / n:.1%}) end on a path that passes at "
            "e but is not certified over the whole motion (docs/certification.md)"
        )
    return text
