# Analysis: each figure's runs reduced to one summary NetCDF (fits live here).
# Summaries and figures are quick: they run where snakemake runs, not on the cluster.
localrules:
    summary_chamber,
    summary,
    summary_experiments,


rule summary_chamber:
    input:
        chamber_packing,
    output:
        f"{RESULTS}/summaries/chamber.nc",
    log:
        "logs/summaries/chamber.log",
    conda:
        "../envs/hopperflow.yaml"
    shell:
        "hopperflow summarize chamber {input} -o {output} > {log} 2>&1"


rule summary:
    input:
        lambda wc: run_files(wc.figure),
    output:
        f"{RESULTS}/summaries/{{figure}}.nc",
    params:
        extra=lambda wc: (
            f"--rate {config['scenes']['alpha']['rate']} --stiffness {config['scenes']['alpha']['stiffness']}"
            if wc.figure == "alpha"
            else ""
        ),
        bootstrap=config["experiments"]["bootstrap"],
    log:
        "logs/summaries/{figure}.log",
    conda:
        "../envs/hopperflow.yaml"
    shell:
        "hopperflow summarize {wildcards.figure} {input} {params.extra} --bootstrap {params.bootstrap} "
        "-o {output} > {log} 2>&1"


rule summary_experiments:
    input:
        experiment_files,
    output:
        f"{RESULTS}/summaries/experiments.nc",
    params:
        bootstrap=config["experiments"]["bootstrap"],
    log:
        "logs/summaries/experiments.log",
    conda:
        "../envs/hopperflow.yaml"
    shell:
        "hopperflow summarize experiments {input} --bootstrap {params.bootstrap} -o {output} > {log} 2>&1"


ruleorder: summary_chamber > summary_experiments > summary
