# The paper config at the default config's size (150 droplets in a 10 d channel, its packings' settling time) with
# two seeds: the cheap runs its cost estimate is calibrated on (docs/performance.md, "Estimating a config's
# cost"). Every sweep point, stop rule and per-scene model of config/paper.yaml, so that the estimate reads the
# flow at the drivings it plans rather than extrapolating beyond them:
#   snakemake --cores 2 --configfile config/paper.yaml config/studies/paper_small.yaml
#   hopperflow estimate-cost config/paper.yaml --results results/paper+paper_small --by-group
seeds: [1, 2]
engine:
  droplets: {n: 150}
  hopper: {channel_width: 10.0}
  packing: {max_time: 5.0e+4}
scenes:
  gravtime: {seeds: [1, 2]}
