# Four seeds per sweep point: the fewest from which the claims' bootstrap over whole runs gives an interval
# (hopperflow.analysis.ensemble.MIN_RUNS_BOOTSTRAP; docs/reproduction.md). An overlay:
#   snakemake --cores all claims --configfile config/config.yaml config/studies/seeds4.yaml
# simpic, intervala and gravtime still draw the first seed only.
seeds: [1, 2, 3, 4]
