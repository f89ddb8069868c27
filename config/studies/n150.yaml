# The paper config at 150 droplets in a 10 d channel (the default config's size), eight seeds: the system-size
# side of the low-rate alpha check (docs/reproduction.md, "The low-rate alpha"):
#   snakemake --cores all --configfile config/paper.yaml config/studies/n150.yaml -- results/paper+n150/runs/compliance/w1.4_r0.0001_s0.0001_seed{1..8}.nc
seeds: [1, 2, 3, 4, 5, 6, 7, 8]
engine:
  droplets: {n: 150}
  hopper: {channel_width: 10.0}
