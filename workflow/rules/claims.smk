# The claims ledger: the paper's claims judged from the stored figure summaries (hopperflow claims; rules and
# thresholds in hopperflow.analysis.claims). Not part of `all`: snakemake --cores all claims.
import os
import shlex
import sys

from hopperflow.analysis.claims import SUMMARIES as CLAIM_SUMMARIES


def _invocation(target):
    """The snakemake command line this run was started with, as typed (what the ledger's files say made
    them); where the workflow was not started from that command line, the target and its config files."""
    exe = os.path.basename(sys.argv[0]) if sys.argv else ""
    if exe == "snakemake" or sys.argv[0].endswith(os.path.join("snakemake", "__main__.py")):
        return shlex.join(["snakemake", *sys.argv[1:]])
    files = workflow.overwrite_configfiles or workflow.configfiles
    return f"snakemake {target} --configfile " + " ".join(os.path.relpath(f) for f in files)


CLAIMS_COMMAND = _invocation("claims")


rule claims:
    input:
        [f"{RESULTS}/summaries/{s}.nc" for s in CLAIM_SUMMARIES],
    output:
        csv=f"{RESULTS}/claims.csv",
        md=f"{FIGDIR}/claims.md",
        pdf=f"{FIGDIR}/claims.pdf",
        png=f"{FIGDIR}/claims.png",
    params:
        command=CLAIMS_COMMAND,
    log:
        "logs/claims.log",
    localrule: True
    conda:
        "../envs/hopperflow.yaml"
    shell:
        "hopperflow claims {input} -o {output.csv} --markdown {output.md} --figure {output.pdf} "
        "--command {params.command:q} > {log} 2>&1"
