# Eight seeds per sweep point, the base config's settings otherwise (the paper config's ensembles of
# docs/reproduction.md and docs/numerics.md, "Adaptive steps", were run with it, point by point):
#   snakemake --cores all --configfile config/paper.yaml config/studies/seeds8.yaml -- results/paper+seeds8/runs/compliance/w1.4_r0.0001_s0.0001_seed{1..8}.nc
seeds: [1, 2, 3, 4, 5, 6, 7, 8]
