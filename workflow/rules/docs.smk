# The configured studies' tables and the claims ledger as Markdown in docs/generated/ (snakemake --cores all docs;
# hopperflow table, hopperflow claims). Not part of `all`: it runs the studies and simulations it needs.
import os

# how this run was invoked, stated in every generated file
DOCS_COMMAND = "snakemake docs --configfile " + " ".join(
    os.path.relpath(f) for f in (workflow.overwrite_configfiles or workflow.configfiles)
)


rule docs_table:
    input:
        table=lambda wc: f"{RESULTS}/{registry.STUDIES[wc.study].path}",
        config=lambda wc: [f"{RESULTS}/{c}" for c in [registry.STUDIES[wc.study].config_file] if c],
    output:
        "docs/generated/{study}.md",
    params:
        config=lambda wc, input: f"--config {input.config}" if input.config else "",
        command=DOCS_COMMAND,
    wildcard_constraints:
        study="|".join(registry.STUDIES),
    log:
        f"{LOGS}/docs/{{study}}.log",
    localrule: True
    conda:
        "../envs/hopperflow.yaml"
    shell:
        "hopperflow table {wildcards.study} {input.table} {params.config} --command {params.command:q} "
        "-o {output} > {log} 2>&1"


if LEDGER:  # the ledger

    rule docs_claims:
        input:
            [f"{RESULTS}/summaries/{s}.nc" for s in CLAIM_SUMMARIES + BEYOND_SUMMARIES],
        output:
            "docs/generated/claims.md",
        params:
            command=_invocation("docs"),  # the command line that ran, as typed (common.smk)
        log:
            f"{LOGS}/docs/claims.log",
        localrule: True
        conda:
            "../envs/hopperflow.yaml"
        shell:
            "hopperflow claims {input} --markdown {output} --command {params.command:q} > {log} 2>&1"


if "gravity" in config["scenes"]:  # P_clog's estimates side by side, from the gravity scene

    rule docs_p_clog:
        input:
            f"{RESULTS}/summaries/gravity.nc",
        output:
            "docs/generated/p_clog.md",
        params:
            command=_invocation("docs"),
        log:
            f"{LOGS}/docs/p_clog.log",
        localrule: True
        conda:
            "../envs/hopperflow.yaml"
        shell:
            "hopperflow observables --p-clog {input} -o {output} --command {params.command:q} > {log} 2>&1"


rule docs_observables:
    output:
        "docs/generated/observables.md",
    log:
        f"{LOGS}/docs/observables.log",
    localrule: True
    conda:
        "../envs/hopperflow.yaml"
    shell:
        "hopperflow observables -o {output} > {log} 2>&1"


if config.get("calibration"):

    rule docs_calibration:
        input:
            f"{RESULTS}/studies/calibration/calibration.md",
        output:
            "docs/generated/calibration.md",
        log:
            f"{LOGS}/docs/calibration.log",
        localrule: True
        conda:
            "../envs/hopperflow.yaml"
        shell:
            "cp {input} {output} > {log} 2>&1"


rule docs:
    input:
        [f"docs/generated/{s.name}.md" for s in registry.configured_studies(config)],
        ["docs/generated/calibration.md"] if config.get("calibration") else [],
        ["docs/generated/claims.md"] if LEDGER else [],
        ["docs/generated/p_clog.md"] if "gravity" in config["scenes"] else [],
        "docs/generated/observables.md",
