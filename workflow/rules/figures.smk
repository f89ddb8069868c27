# Figures: one rule each, reading only its summary. Restyling one reruns no simulation.

localrules:
    fig_chamber,
    fig_simpic,
    fig_intervala,
    fig_gravtime,
    fig_simpdf,
    fig_gravity,
    fig_alpha,
    fig_ava,
    fig_intervalhist,
    fig_phase,
    fig_intervalfitting,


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


rule fig_ava:
    input:
        f"{RESULTS}/summaries/experiments.nc",
    output:
        pdf=report(f"{FIGDIR}/ava.pdf", caption="../report/fig_ava.rst", category="Figures"),
        png=report(f"{FIGDIR}/ava.png", caption="../report/fig_ava.rst", category="Figures (PNG)"),
    log:
        "logs/figures/ava.log",
    conda:
        "../envs/hopperflow.yaml"
    shell:
        "hopperflow figure ava {input} -o {output.pdf} > {log} 2>&1"


rule fig_intervalhist:
    input:
        f"{RESULTS}/summaries/experiments.nc",
    output:
        pdf=report(f"{FIGDIR}/intervalhist.pdf", caption="../report/fig_intervalhist.rst", category="Figures"),
        png=report(f"{FIGDIR}/intervalhist.png", caption="../report/fig_intervalhist.rst", category="Figures (PNG)"),
    log:
        "logs/figures/intervalhist.log",
    conda:
        "../envs/hopperflow.yaml"
    shell:
        "hopperflow figure intervalhist {input} -o {output.pdf} > {log} 2>&1"


rule fig_phase:
    input:
        f"{RESULTS}/summaries/experiments.nc",
    output:
        pdf=report(f"{FIGDIR}/phase.pdf", caption="../report/fig_phase.rst", category="Figures"),
        png=report(f"{FIGDIR}/phase.png", caption="../report/fig_phase.rst", category="Figures (PNG)"),
    log:
        "logs/figures/phase.log",
    conda:
        "../envs/hopperflow.yaml"
    shell:
        "hopperflow figure phase {input} -o {output.pdf} > {log} 2>&1"


rule fig_intervalfitting:
    input:
        f"{RESULTS}/summaries/experiments.nc",
    output:
        pdf=report(f"{FIGDIR}/intervalfitting.pdf", caption="../report/fig_intervalfitting.rst", category="Figures"),
        png=report(f"{FIGDIR}/intervalfitting.png", caption="../report/fig_intervalfitting.rst", category="Figures (PNG)"),
    log:
        "logs/figures/intervalfitting.log",
    conda:
        "../envs/hopperflow.yaml"
    shell:
        "hopperflow figure intervalfitting {input} -o {output.pdf} > {log} 2>&1"
