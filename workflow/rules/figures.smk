# Figures: one rule each, reading only that figure's summary. Restyling reruns no simulation.


rule fig_chamber:
    input:
        f"{RESULTS}/summaries/chamber.nc",
    output:
        pdf=report(f"{FIGDIR}/chamber.pdf", caption="../report/fig_chamber.rst", category="Figures"),
        png=report(f"{FIGDIR}/chamber.png", caption="../report/fig_chamber.rst", category="Figures (PNG)"),
    log:
        "logs/figures/chamber.log",
    conda:
        "../envs/hopperflow.yaml"
    shell:
        "hopperflow figure chamber {input} -o {output.pdf} > {log} 2>&1"


rule fig_simpic:
    input:
        f"{RESULTS}/summaries/simpic.nc",
    output:
        pdf=report(f"{FIGDIR}/simpic.pdf", caption="../report/fig_simpic.rst", category="Figures"),
        png=report(f"{FIGDIR}/simpic.png", caption="../report/fig_simpic.rst", category="Figures (PNG)"),
    log:
        "logs/figures/simpic.log",
    conda:
        "../envs/hopperflow.yaml"
    shell:
        "hopperflow figure simpic {input} -o {output.pdf} > {log} 2>&1"


rule fig_intervala:
    input:
        f"{RESULTS}/summaries/intervala.nc",
    output:
        pdf=report(f"{FIGDIR}/intervala.pdf", caption="../report/fig_intervala.rst", category="Figures"),
        png=report(f"{FIGDIR}/intervala.png", caption="../report/fig_intervala.rst", category="Figures (PNG)"),
    log:
        "logs/figures/intervala.log",
    conda:
        "../envs/hopperflow.yaml"
    shell:
        "hopperflow figure intervala {input} -o {output.pdf} > {log} 2>&1"


rule fig_gravtime:
    input:
        f"{RESULTS}/summaries/gravtime.nc",
    output:
        pdf=report(f"{FIGDIR}/gravtime.pdf", caption="../report/fig_gravtime.rst", category="Figures"),
        png=report(f"{FIGDIR}/gravtime.png", caption="../report/fig_gravtime.rst", category="Figures (PNG)"),
    log:
        "logs/figures/gravtime.log",
    conda:
        "../envs/hopperflow.yaml"
    shell:
        "hopperflow figure gravtime {input} -o {output.pdf} > {log} 2>&1"


rule fig_simpdf:
    input:
        f"{RESULTS}/summaries/simpdf.nc",
    output:
        pdf=report(f"{FIGDIR}/simpdf.pdf", caption="../report/fig_simpdf.rst", category="Figures"),
        png=report(f"{FIGDIR}/simpdf.png", caption="../report/fig_simpdf.rst", category="Figures (PNG)"),
    log:
        "logs/figures/simpdf.log",
    conda:
        "../envs/hopperflow.yaml"
    shell:
        "hopperflow figure simpdf {input} -o {output.pdf} > {log} 2>&1"


rule fig_gravity:
    input:
        f"{RESULTS}/summaries/gravity.nc",
    output:
        pdf=report(f"{FIGDIR}/gravity.pdf", caption="../report/fig_gravity.rst", category="Figures"),
        png=report(f"{FIGDIR}/gravity.png", caption="../report/fig_gravity.rst", category="Figures (PNG)"),
    log:
        "logs/figures/gravity.log",
    conda:
        "../envs/hopperflow.yaml"
    shell:
        "hopperflow figure gravity {input} -o {output.pdf} > {log} 2>&1"


rule fig_alpha:
    input:
        f"{RESULTS}/summaries/alpha.nc",
    output:
        pdf=report(f"{FIGDIR}/alpha.pdf", caption="../report/fig_alpha.rst", category="Figures"),
        png=report(f"{FIGDIR}/alpha.png", caption="../report/fig_alpha.rst", category="Figures (PNG)"),
    log:
        "logs/figures/alpha.log",
    conda:
        "../envs/hopperflow.yaml"
    shell:
        "hopperflow figure alpha {input} -o {output.pdf} > {log} 2>&1"
