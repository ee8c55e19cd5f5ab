"""Semantic checks of the study config, beyond what the JSON schema can say.

The workflow runs these right after schema validation, so a bad config fails before any
job starts, with a message naming the key and what is allowed.
"""

from __future__ import annotations

import inspect


class ConfigError(ValueError):
    """An invalid configuration value (the message names the key)."""


def _allowed_params(learner: str) -> list[str]:
    from primsel.learners import LEARNERS

    sig = inspect.signature(LEARNERS[learner].__init__)
    return [p for p in sig.parameters if p != "self"]


def check_learner_params(learner_params: dict) -> None:
    from primsel.learners import LEARNERS

    for name, params in learner_params.items():
        if name not in LEARNERS:
            raise ConfigError(
                f"learner_params.{name}: unknown learner; allowed: {', '.join(LEARNERS)}"
            )
        allowed = _allowed_params(name)
        for key in params or {}:
            if key not in allowed:
                raise ConfigError(
                    f"learner_params.{name}.{key}: unknown parameter; "
                    f"allowed: {', '.join(allowed) or '(none)'}"
                )


def check_config(config: dict) -> None:
    """Raise :class:`ConfigError` for the first semantic problem found."""
    check_learner_params(config.get("learner_params", {}))
    for name, sweep in (config.get("sweeps") or {}).items():
        datasets = set((config.get("synthetic") or {}).get("datasets", {}))
        if sweep["dataset"] not in datasets:
            raise ConfigError(
                f"sweeps.{name}.dataset: unknown dataset {sweep['dataset']!r}; defined in "
                f"synthetic.datasets: {', '.join(sorted(datasets))}"
            )
    motion = config.get("motion")
    if motion:
        check_motion(motion)
    syn = config.get("synthetic")
    if syn:
        defined = set(syn["datasets"])
        for table, names in syn["tables"].items():
            for name in names:
                if name not in defined:
                    raise ConfigError(
                        f"synthetic.tables.{table}: unknown dataset {name!r}; "
                        f"defined in synthetic.datasets: {', '.join(sorted(defined))}"
                    )


def describe_schema_errors(config: dict, schema: dict) -> str:
    """One line per schema violation: the config key, the bad value, what is allowed."""
    import jsonschema

    validator = jsonschema.Draft202012Validator(schema)
    lines = []
    for err in sorted(validator.iter_errors(config), key=lambda e: list(map(str, e.path))):
        key = ".".join(str(p) for p in err.absolute_path) or "(top level)"
        lines.append(f"  {key}: {err.message}")
    return "invalid config (workflow/schemas/config.schema.yaml):\n" + "\n".join(lines)


def check_motion(m: dict) -> None:
    pools, probs = m["pools"], m["problems"]
    if pools["library_candidates"] < pools["library"]:
        raise ConfigError(
            f"motion.pools.library_candidates ({pools['library_candidates']}) must be >= "
            f"motion.pools.library ({pools['library']})"
        )
    if m["edges_per_problem"] > pools["library"]:
        raise ConfigError(
            f"motion.edges_per_problem ({m['edges_per_problem']}) must be <= "
            f"motion.pools.library ({pools['library']})"
        )
    if m["topk_max"] > pools["library"]:
        raise ConfigError(
            f"motion.topk_max ({m['topk_max']}) must be <= motion.pools.library "
            f"({pools['library']})"
        )
    if probs["min_obstacles"] > probs["max_obstacles"]:
        raise ConfigError("motion.problems.min_obstacles must be <= motion.problems.max_obstacles")
    if probs["min_radius"] > probs["max_radius"]:
        raise ConfigError("motion.problems.min_radius must be <= motion.problems.max_radius")
    if not 0 <= m["figure2"]["problem"] < pools["library"]:
        raise ConfigError(
            f"motion.figure2.problem must be a library index in [0, {pools['library']})"
        )
