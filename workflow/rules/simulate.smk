# Simulation jobs: one settled packing per (exit width, seed), one run per sweep point.


# bookkeeping rules run where snakemake runs, never as cluster jobs
localrules:
    point_config,
    packing_config,


rule point_config:
    output:
        f"{RESULTS}/configs/{{point}}.yaml",
    params:
        cfg=point_config,
    log:
        f"{LOGS}/configs/{{point}}.log",
    conda:
        "../envs/hopperflow.yaml"
    script:
        "../scripts/write_config.py"


rule packing_config:
    output:
        f"{RESULTS}/configs/packings/{{packing}}.yaml",
    params:
        cfg=packing_config,
    log:
        f"{LOGS}/configs/packings/{{packing}}.log",
    conda:
        "../envs/hopperflow.yaml"
    script:
        "../scripts/write_config.py"


rule pack:
    input:
        cfg=f"{RESULTS}/configs/packings/{{packing}}.yaml",
    output:
        f"{RESULTS}/packings/{{packing}}.nc",
    params:
        engine=ENGINE_VERSION,
    log:
        f"{LOGS}/pack/{{packing}}.log",
    benchmark:
        f"{BENCH}/pack/{{packing}}.tsv"
    threads: 1
    resources:
        runtime=config["resources"]["pack_runtime_min"],
        mem_mb=config["resources"]["mem_mb"],
    conda:
        "../envs/hopperflow.yaml"
    shell:
        "hopperflow pack {input.cfg} -o {output} > {log} 2>&1"


rule simulate:
    input:
        cfg=f"{RESULTS}/configs/{{point}}.yaml",
        packing=point_packing,
    output:
        f"{RESULTS}/runs/{{point}}.nc",
    params:
        engine=ENGINE_VERSION,
    log:
        f"{LOGS}/simulate/{{point}}.log",
    benchmark:
        f"{BENCH}/simulate/{{point}}.tsv"
    threads: 1
    resources:
        runtime=config["resources"]["simulate_runtime_min"],
        mem_mb=config["resources"]["mem_mb"],
    conda:
        "../envs/hopperflow.yaml"
    shell:
        "hopperflow simulate {input.cfg} --packing {input.packing} -o {output} --quiet > {log} 2>&1"


# scene_<name>: every run of one scene, and nothing else (a pilot's runs, a scene of the user's own)
for SCENE in sweeps.run_scenes(config):

    rule:
        name:
            f"scene_{SCENE}"
        input:
            [sweeps.run_file(RESULTS, p) for p in sweeps.scene_points(config, SCENE)],
        localrule: True
