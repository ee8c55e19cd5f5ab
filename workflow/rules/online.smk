# Stage: the measured online pipeline of the motion study (not from the paper; docs/online.md).
# On the first n_problems test problems of the first motion seed, every learner and every
# collision-count baseline of motion.online.baselines runs select -> adapt once -> PRM*
# fallback; PRM* and RRTConnect plan the same problems from scratch. One job per method,
# then the tables (data) and the report (Markdown, figure) from them.
# Every output holds wall times: not byte-reproducible.

ONLINE = MOTION["online"]
ONLINE_SEED = MOTION_SEEDS[0]
ONLINE_DATA = setting_file(FIRST, "data", "data.npz")
ONLINE_RUN = "results/motion/online/{method}_online.npz"
ONLINE_RACE = "results/motion/online/race.npz"
# method -> kind, in table order: learners, collision-count baselines (planar_arm only:
# they count the arm's collisions), planners
ONLINE_KIND = {
    **{m: "learner" for m in FITTED},
    **{m: "baseline" for m in ONLINE["baselines"] if MOTION_HAS_ARM},
    "prmstar": "planner",
    "rrtconnect": "planner",
}
ONLINE_METHODS = list(ONLINE_KIND)
# the saved model, for a learner only
ONLINE_MODEL = {
    m: (
        {"model": setting_file(FIRST, "data", f"{m}/model.npz")}
        if kind == "learner"
        else {}
    )
    for m, kind in ONLINE_KIND.items()
}
# the package code a job runs: the run loop, the selector registry, and a learner or a
# collision-count baseline its own module (the registry imports a baseline's by name)
ONLINE_LOOP = (*MOTION_CODE, "online.study", "selection.registry")
ONLINE_BASELINE_MODULE = {
    m: (selector_entry(m).module.removeprefix("primsel."),)
    for m, kind in ONLINE_KIND.items()
    if kind == "baseline"
}
ONLINE_CODE = {
    m: (
        learner_code(m, extra=ONLINE_LOOP)
        if kind == "learner"
        else pkg(*ONLINE_LOOP, *ONLINE_BASELINE_MODULE.get(m, ()))
    )
    for m, kind in ONLINE_KIND.items()
}
ONLINE_ADAPT = {
    k: v for k, v in MOTION["adapt"].items() if k not in ("shards", "n_trials")
}


rule motion_online_run:
    input:
        unpack(lambda wc: ONLINE_MODEL[wc.method]),
        data=ONLINE_DATA,
        code=lambda wc: ONLINE_CODE[wc.method],
    output:
        run=ONLINE_RUN,
    log:
        "results/logs/motion/online/{method}.log",
    benchmark:
        "results/benchmarks/motion/online/{method}.tsv"
    wildcard_constraints:
        method="|".join(ONLINE_METHODS),
    # long jobs first, so short ones fill the cores at the end
    priority: 10
    conda:
        ENV_FILE
    threads: 1
    params:
        kind=lambda wc: ONLINE_KIND[wc.method],
        seed=ONLINE_SEED,
        n_problems=ONLINE["n_problems"],
        # selectors: the PRM* fallback's budget; prmstar: its time; rrtconnect: its cap
        plan_time_s=lambda wc: ONLINE[
            "rrtconnect_cap_s" if wc.method == "rrtconnect" else "plan_time_s"
        ],
        domain=MOTION_ROBOT,
        # the adaptation matters to the selectors only; planners check at its resolution
        adapt=lambda wc: None if ONLINE_KIND[wc.method] == "planner" else ONLINE_ADAPT,
        resolution=MOTION["adapt"]["resolution"],
        baseline=lambda wc: (
            MOTION["baselines"][wc.method]
            if ONLINE_KIND[wc.method] == "baseline"
            else None
        ),
        log_every=10,
    script:
        "../scripts/motion_online_run.py"


rule motion_online_race:
    input:
        data=ONLINE_DATA,
        baselines=setting_file(FIRST, "data", "table3_baselines.csv"),
        models=[setting_file(FIRST, "data", f"{m}/model.npz") for m in FITTED],
        code=learner_code(
            *FITTED,
            extra=(
                "online.comparison",
                "online.study",
                "selection.registry",
                *MOTION_CODE,
            ),
        ),
    output:
        run=ONLINE_RACE,
        roles="results/motion/online/race_roles.json",
    log:
        "results/logs/motion/online/race.log",
    benchmark:
        "results/benchmarks/motion/online/race.tsv"
    priority: 10
    conda:
        ENV_FILE
    # the library side and planning from scratch race on two cores (a child process plans from scratch)
    threads: 2
    params:
        seed=ONLINE_SEED,
        n_problems=ONLINE["n_problems"],
        rrtconnect_cap_s=ONLINE["rrtconnect_cap_s"],
        race=ONLINE["race"],
        domain=MOTION_ROBOT,
        adapt=ONLINE_ADAPT,
        learners=config["learners"],
        fitted=FITTED,
        # the full scan races only where the domain counts collisions
        require_fullscan=MOTION_HAS_ARM,
        fullscan=MOTION["baselines"].get("fullscan", {}),
    script:
        "../scripts/motion_online_race.py"


rule motion_online_table:
    input:
        runs=expand(ONLINE_RUN, method=ONLINE_METHODS),
        race=ONLINE_RACE,
        race_roles="results/motion/online/race_roles.json",
        code=pkg("online.stats", "online.fair_speedup"),
    output:
        csv="results/tables/online.csv",
        summary="results/tables/online_summary.csv",
        race="results/tables/online_race.csv",
    log:
        "results/logs/tables/online.log",
    benchmark:
        "results/benchmarks/tables/online.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        methods=ONLINE_METHODS,
        nominal_adapt_s=MOTION["speedup"]["nominal_adapt_s"],
        nominal_plan_s=MOTION["speedup"]["nominal_plan_s"],
        race=ONLINE["race"],
        level=INTERVALS["level"],
        n_resamples=INTERVALS["n_resamples"],
        interval_seed=INTERVALS["seed"],
    script:
        "../scripts/motion_online_table.py"


rule motion_online_report:
    input:
        data=ONLINE_DATA,
        summary="results/tables/online_summary.csv",
        race="results/tables/online_race.csv",
        runs=expand(ONLINE_RUN, method=ONLINE_METHODS),
        code=pkg("report.online", "report.race"),
    output:
        md="results/tables/online.md",
        png=report(
            "results/figures/online.png",
            caption="../report/online.rst",
            category="Motion study",
        ),
        pdf="results/figures/online.pdf",
    log:
        "results/logs/tables/online_report.log",
    benchmark:
        "results/benchmarks/tables/online_report.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        methods=ONLINE_METHODS,
        learners=FITTED,
        seed=ONLINE_SEED,
        plan_time_s=ONLINE["plan_time_s"],
        rrtconnect_cap_s=ONLINE["rrtconnect_cap_s"],
        nominal_adapt_s=MOTION["speedup"]["nominal_adapt_s"],
        nominal_plan_s=MOTION["speedup"]["nominal_plan_s"],
        level=INTERVALS["level"],
        margin=ONLINE["race"]["margin"],
    script:
        "../scripts/motion_online_report.py"


# rule all takes these; a lambda, since functions beside rules trip `snakemake --lint`
online_targets = lambda: [
    "results/tables/online.csv",
    "results/tables/online_summary.csv",
    "results/tables/online_race.csv",
    "results/tables/online.md",
    "results/figures/online.png",
    "results/figures/online.pdf",
]
