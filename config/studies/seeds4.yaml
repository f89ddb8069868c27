# Four seeds per sweep point: the fewest from which a bootstrap over whole runs can resolve one claim at 95%
# (hopperflow.analysis.ensemble.MIN_RUNS_BOOTSTRAP); the ledger's first Holm step needs 6 (docs/reproduction.md).
# An overlay:
#   snakemake --cores all claims --configfile config/config.yaml config/studies/seeds4.yaml
# intervala runs the first seed only; gravtime and simpic run every seed and draw the first.
seeds: [1, 2, 3, 4]
