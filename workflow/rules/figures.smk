# Figures: one rule fig_<name> per figure of hopperflow.figures.registry, each reading only its summary or
# study output, so restyling one reruns no simulation. A study's figures exist where the config has the study.
for FIG in registry.configured_figures(config):

    rule:
        name:
            f"fig_{FIG.name}"
        input:
            f"{RESULTS}/{FIG.reads.path}",
        output:
            pdf=report(f"{FIGDIR}/{FIG.name}.pdf", caption="../report/figure.rst", category=FIG.report_categories[0]),
            png=report(f"{FIGDIR}/{FIG.name}.png", caption="../report/figure.rst", category=FIG.report_categories[1]),
        params:
            # the loop variable must not reach the shell command: it would be read when the job runs
            figure=FIG.name,
            caption=FIG.render_caption(config),
        log:
            f"{LOGS}/figures/{FIG.name}.log",
        localrule: True
        conda:
            "../envs/hopperflow.yaml"
        shell:
            "hopperflow figure {params.figure} {input} -o {output.pdf} > {log} 2>&1"
