# Numerical studies: not part of `all`; run by name (snakemake --cores all study_stability).


rule stability_table:
    output:
        nc=f"{RESULTS}/studies/stability.nc",
        csv=f"{RESULTS}/studies/stability.csv",
    log:
        f"{LOGS}/studies/stability.log",
    benchmark:
        f"{BENCH}/studies/stability.tsv"
    conda:
        "../envs/hopperflow.yaml"
    shell:
        "hopperflow study stability -o {output.nc} --csv {output.csv} > {log} 2>&1"


# ---- speed versus accuracy (hopperflow.studies.accuracy) ---------------------------
if config.get("accuracy"):
    import os

    ACC = config["accuracy"]
    ACC_DIR = f"{RESULTS}/studies/accuracy"
    ACC_SCENES = ACCURACY.scenes(config)
    ACC_REF = ACCURACY.candidate_name(ACCURACY.candidates(config)[0])
    ACC_STAT = [ACC_REF] + [n for n in ACC["statistical"] if n != ACC_REF]

    localrules:
        accuracy_study_config,
        accuracy_run_config,

    wildcard_constraints:
        scene="(r|g)[0-9.e+-]+",
        candidate="[A-Za-z0-9_.+-]+",

    rule accuracy_study_config:
        output:
            f"{ACC_DIR}/config.yaml",
        params:
            cfg={k: config[k] for k in ("engine", "seeds", "compliance", "fixed", "scenes", "accuracy")},
        log:
            f"{LOGS}/studies/accuracy/config.log",
        conda:
            "../envs/hopperflow.yaml"
        script:
            "../scripts/write_config.py"

    rule accuracy_window:
        input:
            cfg=f"{ACC_DIR}/config.yaml",
            packing=lambda w: accuracy_packing(ACC["seeds"][0]),
        output:
            f"{ACC_DIR}/window_{{scene}}.nc",
        params:
            seed=ACC["seeds"][0],
        log:
            f"{LOGS}/studies/accuracy/window_{{scene}}.log",
        conda:
            "../envs/hopperflow.yaml"
        shell:
            "hopperflow study accuracy-window -o {output} --config {input.cfg} --scene {wildcards.scene} "
            "--seed {params.seed} --packing {input.packing} > {log} 2>&1"

    rule accuracy_run_config:
        output:
            f"{ACC_DIR}/configs/{{scene}}/{{candidate}}_seed{{seed}}.yaml",
        params:
            cfg=lambda w: ACCURACY.run_config(config, w.scene, w.candidate, int(w.seed)),
        log:
            f"{LOGS}/studies/accuracy/configs/{{scene}}/{{candidate}}_seed{{seed}}.log",
        conda:
            "../envs/hopperflow.yaml"
        script:
            "../scripts/write_config.py"

    rule accuracy_run:
        input:
            cfg=f"{ACC_DIR}/configs/{{scene}}/{{candidate}}_seed{{seed}}.yaml",
            packing=lambda w: accuracy_packing(w.seed),
        output:
            f"{ACC_DIR}/runs/{{scene}}/{{candidate}}_seed{{seed}}.nc",
        log:
            f"{LOGS}/studies/accuracy/runs/{{scene}}/{{candidate}}_seed{{seed}}.log",
        benchmark:
            f"{BENCH}/studies/accuracy/runs/{{scene}}/{{candidate}}_seed{{seed}}.tsv"
        threads: 1
        resources:
            runtime=config["resources"]["simulate_runtime_min"],
            mem_mb=config["resources"]["mem_mb"],
        conda:
            "../envs/hopperflow.yaml"
        shell:
            "hopperflow simulate {input.cfg} --packing {input.packing} -o {output} --quiet > {log} 2>&1"

    rule accuracy_table:
        input:
            cfg=f"{ACC_DIR}/config.yaml",
            windows=expand(f"{ACC_DIR}/window_{{scene}}.nc", scene=ACC_SCENES),
            runs=expand(f"{ACC_DIR}/runs/{{scene}}/{{candidate}}_seed{{seed}}.nc",
                        scene=ACC_SCENES, candidate=ACC_STAT, seed=ACC["seeds"]),
        output:
            nc=f"{RESULTS}/studies/accuracy.nc",
            csv=f"{RESULTS}/studies/accuracy.csv",
        params:
            # the results directory, from where the study's config lies in it
            results=lambda w, input: os.path.dirname(os.path.dirname(os.path.dirname(input.cfg))),
            bench=BENCH,
        log:
            f"{LOGS}/studies/accuracy/table.log",
        conda:
            "../envs/hopperflow.yaml"
        shell:
            "hopperflow study accuracy-table -o {output.nc} --csv {output.csv} --config {input.cfg} "
            "--windows {input.windows} --results {params.results} --benchmarks {params.bench} > {log} 2>&1"


# ---- per-scene fidelity (hopperflow.studies.scenes) --------------------------------------
if config.get("scenes_study"):
    import os

    SC_DIR = f"{RESULTS}/studies/scenes"

    localrules:
        scenes_study_config,
        scenes_run_config,

    wildcard_constraints:
        sc_model="[A-Za-z0-9_.+-]+",
        sc_run="(r|g)[A-Za-z0-9_.+-]+",

    rule scenes_study_config:
        output:
            f"{SC_DIR}/config.yaml",
        params:
            cfg={k: config[k] for k in ("engine", "seeds", "compliance", "fixed", "scenes", "scenes_study")},
        log:
            f"{LOGS}/studies/scenes/config.log",
        conda:
            "../envs/hopperflow.yaml"
        script:
            "../scripts/write_config.py"

    rule scenes_run_config:
        output:
            f"{SC_DIR}/configs/{{sc_model}}/{{sc_run}}_seed{{seed}}.yaml",
        params:
            cfg=lambda w: SCENES_STUDY.run_config(config, w.sc_model, w.sc_run, int(w.seed)),
        log:
            f"{LOGS}/studies/scenes/configs/{{sc_model}}/{{sc_run}}_seed{{seed}}.log",
        conda:
            "../envs/hopperflow.yaml"
        script:
            "../scripts/write_config.py"

    rule scenes_run:  # one run per model, point, stop rules and seed, whichever scenes read it
        input:
            cfg=f"{SC_DIR}/configs/{{sc_model}}/{{sc_run}}_seed{{seed}}.yaml",
            packing=lambda w: packing_file(SCENES_STUDY.run_packing(config, w.sc_model, w.sc_run, int(w.seed))),
        output:
            f"{SC_DIR}/runs/{{sc_model}}/{{sc_run}}_seed{{seed}}.nc",
        params:
            engine=ENGINE_VERSION,
        log:
            f"{LOGS}/studies/scenes/runs/{{sc_model}}/{{sc_run}}_seed{{seed}}.log",
        benchmark:
            f"{BENCH}/studies/scenes/runs/{{sc_model}}/{{sc_run}}_seed{{seed}}.tsv"
        threads: 1
        resources:
            runtime=config["resources"]["simulate_runtime_min"],
            mem_mb=config["resources"]["mem_mb"],
        conda:
            "../envs/hopperflow.yaml"
        shell:
            "hopperflow simulate {input.cfg} --packing {input.packing} -o {output} --quiet > {log} 2>&1"

    rule scenes_table:
        input:
            cfg=f"{SC_DIR}/config.yaml",
            runs=[f"{SC_DIR}/runs/{stem}.nc" for stem in SCENES_STUDY.run_stems(config)],
        output:
            nc=f"{RESULTS}/studies/scenes.nc",
            csv=f"{RESULTS}/studies/scenes.csv",
        params:
            # the results directory, from where the study's config lies in it
            results=lambda w, input: os.path.dirname(os.path.dirname(os.path.dirname(input.cfg))),
            bench=BENCH,
        log:
            f"{LOGS}/studies/scenes/table.log",
        conda:
            "../envs/hopperflow.yaml"
        shell:
            "python -m hopperflow.studies.scenes --config {input.cfg} --results {params.results} "
            "--benchmarks {params.bench} -o {output.nc} --csv {output.csv} > {log} 2>&1"


# Each configured study's target: its table and its figures (hopperflow.figures.registry).
for STUDY in registry.configured_studies(config):

    rule:
        name:
            f"study_{STUDY.name}"
        input:
            f"{RESULTS}/studies/{STUDY.name}.csv",
            figure_files(registry.figures_of(f"study_{STUDY.name}", config)),


# ---- calibration of the interval methods (hopperflow.studies.calibration) ------------------------
if config.get("calibration"):
    CAL_DIR = f"{RESULTS}/studies/calibration"

    localrules:
        calibration_config,

    rule calibration_config:
        output:
            f"{CAL_DIR}/config.yaml",
        params:
            cfg={"calibration": config["calibration"]},
        log:
            f"{LOGS}/studies/calibration/config.log",
        conda:
            "../envs/hopperflow.yaml"
        script:
            "../scripts/write_config.py"

    # the surrogate ledger at the observed skewness reads the real ledger: then the study follows the runs
    CAL_CLAIMS = ([f"{RESULTS}/claims.csv"] if LEDGER and config["calibration"].get("ledger", {}).get("observed")
                  else [])

    rule study_calibration:
        input:
            cfg=f"{CAL_DIR}/config.yaml",
            claims=CAL_CLAIMS,
        output:
            csv=f"{CAL_DIR}/calibration.csv",
            md=f"{CAL_DIR}/calibration.md",
        params:
            command=lambda wc: "snakemake study_calibration --configfile "
            + " ".join(os.path.relpath(f) for f in (workflow.overwrite_configfiles or workflow.configfiles)),
        log:
            f"{LOGS}/studies/calibration/study.log",
        benchmark:
            f"{BENCH}/studies/calibration.tsv"
        conda:
            "../envs/hopperflow.yaml"
        shell:
            "hopperflow study calibration --config {input.cfg} -o {output.csv} --markdown {output.md} "
            + ("--claims {input.claims} " if CAL_CLAIMS else "")
            + "--command {params.command:q} > {log} 2>&1"
