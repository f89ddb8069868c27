# Fast-forward against fixed step at the lowest rate of the paper's sweeps, r = 1e-4 (docs/numerics.md,
# "Fast-forward through slow stretches"): the accuracy study narrowed to rk4 dt 0.1 lagged, with
# and without fast-forward, 8 seeds, 60 steady exits per run, 150 droplets.  An overlay:
#   snakemake --cores all study_accuracy --configfile config/config.yaml config/studies/ff_low_rate.yaml
# The fixed-g scene (accuracy.g) always runs; its clog count is cut to keep it cheap.
accuracy:
  rates: [1.0e-4]
  seeds: [1, 2, 3, 4, 5, 6, 7, 8]
  reference: {method: rk4, dt: 0.1, viscous: lagged, tol: 1.0e-8}
  methods: [rk4]
  dts: [0.1]
  viscous: [lagged]
  tols: [1.0e-8]
  fastforward: [rk4_dt0.1_lagged]
  statistical: [rk4_dt0.1_lagged_ff]
  exits: 60
  transient_exits: 30
  clogs: 3
  max_time: 5.0e+6
