# The claims ledger: the paper's claims judged from the stored figure summaries (hopperflow claims; rules and
# thresholds in hopperflow.analysis.claims; the family beyond the paper in analysis.claims_beyond). Not part of
# `all`: snakemake --cores all claims.
CLAIMS_COMMAND = _invocation("claims")


if LEDGER:

    rule claims:
        input:  # the clogging scene's summary too where the config has it: the family beyond the paper
            [f"{RESULTS}/summaries/{s}.nc" for s in CLAIM_SUMMARIES + BEYOND_SUMMARIES],
        output:
            csv=f"{RESULTS}/claims.csv",
            md=f"{FIGDIR}/claims.md",
            pdf=f"{FIGDIR}/claims.pdf",
            png=f"{FIGDIR}/claims.png",
        params:
            command=CLAIMS_COMMAND,
        log:
            f"{LOGS}/claims.log",
        localrule: True
        conda:
            "../envs/hopperflow.yaml"
        shell:
            "hopperflow claims {input} -o {output.csv} --markdown {output.md} --figure {output.pdf} "
            "--command {params.command:q} > {log} 2>&1"


elif BEYOND_SUMMARIES:  # a config with the clogging scene and not the paper's five: its own family alone

    rule claims:
        input:
            [f"{RESULTS}/summaries/{s}.nc" for s in BEYOND_SUMMARIES],
        output:
            csv=f"{RESULTS}/claims.csv",
            md=f"{FIGDIR}/claims.md",
        params:
            command=CLAIMS_COMMAND,
        log:
            f"{LOGS}/claims.log",
        localrule: True
        conda:
            "../envs/hopperflow.yaml"
        shell:
            "hopperflow claims {input} -o {output.csv} --markdown {output.md} --command {params.command:q} > {log} 2>&1"
