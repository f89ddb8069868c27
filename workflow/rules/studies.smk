# Numerical studies: not part of `all`; run by name (snakemake --cores all study_stability).


rule stability_table:
    output:
        nc=f"{RESULTS}/studies/stability.nc",
        csv=f"{RESULTS}/studies/stability.csv",
    log:
        "logs/studies/stability.log",
    benchmark:
        "benchmarks/studies/stability.tsv"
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
            "logs/studies/accuracy/config.log",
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
            "logs/studies/accuracy/window_{scene}.log",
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
            "logs/studies/accuracy/configs/{scene}/{candidate}_seed{seed}.log",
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
            "logs/studies/accuracy/runs/{scene}/{candidate}_seed{seed}.log",
        benchmark:
            f"benchmarks/studies/accuracy/runs/{{scene}}/{{candidate}}_seed{{seed}}.tsv"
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
        log:
            "logs/studies/accuracy/table.log",
        conda:
            "../envs/hopperflow.yaml"
        shell:
            "hopperflow study accuracy-table -o {output.nc} --csv {output.csv} --config {input.cfg} "
            "--windows {input.windows} --results {params.results} --benchmarks benchmarks > {log} 2>&1"


# Each configured study's target: its table and its figures (hopperflow.figures.registry).
for STUDY in registry.configured_studies(config):

    rule:
        name:
            f"study_{STUDY.name}"
        input:
            f"{RESULTS}/studies/{STUDY.name}.csv",
            figure_files(registry.figures_of(f"study_{STUDY.name}")),
