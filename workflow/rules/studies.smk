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


rule fig_stability:
    input:
        f"{RESULTS}/studies/stability.nc",
    output:
        pdf=report(f"{FIGDIR}/stability.pdf", caption="../report/fig_stability.rst", category="Studies"),
        png=report(f"{FIGDIR}/stability.png", caption="../report/fig_stability.rst", category="Studies"),
    log:
        "logs/figures/stability.log",
    conda:
        "../envs/hopperflow.yaml"
    shell:
        "hopperflow figure stability {input} -o {output.pdf} > {log} 2>&1"


rule study_stability:
    input:
        f"{RESULTS}/studies/stability.csv",
        f"{FIGDIR}/stability.pdf",
        f"{FIGDIR}/stability.png",
