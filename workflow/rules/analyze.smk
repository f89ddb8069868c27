# Analysis: each summary in hopperflow.figures.registry (runs, a packing or data reduced to one NetCDF;
# fits live here) from one rule. Summaries are quick: they run where snakemake runs, not on the cluster.


rule summary:
    input:
        lambda wc: registry.SUMMARIES[wc.summary].inputs(config, RESULTS),
    output:
        f"{RESULTS}/summaries/{{summary}}.nc",
    params:
        options=lambda wc: registry.SUMMARIES[wc.summary].command_options(config),
    wildcard_constraints:  # the summaries of this config's scenes only (an absent scene has no runs to read)
        summary="|".join(s.name for s in registry.SUMMARIES.values() if s.configured(config)) or "(?!)",
    log:
        f"{LOGS}/summaries/{{summary}}.log",
    localrule: True
    conda:
        "../envs/hopperflow.yaml"
    shell:
        "hopperflow summarize {wildcards.summary} {input} {params.options} -o {output} > {log} 2>&1"
