# hopperflow: every simulation figure of the study from one command.
#   snakemake --cores all                 # all figures, default (quick) config: results/config/, figures/config/
#   snakemake --cores all fig_alpha       # one figure
#   snakemake --cores all --configfile config/paper.yaml   # results/paper/, figures/paper/
#   snakemake --cores all claims          # the paper's claims judged: results/config/claims.csv, figures/config/claims.md
#   snakemake --cores all docs            # the studies' tables and the claims in docs/generated/
from snakemake.utils import min_version

min_version("8.0")


# the default config, under any given with --configfile (Snakemake merges them over it, mapping by mapping; a
# scene set to null is dropped: hopperflow.workflow_config.prepare)
configfile: "config/config.yaml"


include: "workflow/rules/common.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/analyze.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/studies.smk"
include: "workflow/rules/claims.smk"
include: "workflow/rules/docs.smk"


rule all:
    default_target: True
    input:
        figure_files(registry.figures_of("all", config)),
        # the runs of a scene that no figure reads (a scene of the user's own): `all` makes every scene's work
        [sweeps.run_file(RESULTS, p) for sc in registry.scenes_without_figure(config)
         for p in sweeps.scene_points(config, sc)],


onsuccess:
    # a packing that did not settle says so here, at the end, not only in RESULTS/logs/pack/*.log
    for line in workflow_config.unsettled_warnings(f"{RESULTS}/packings"):
        print(line, file=sys.stderr)
