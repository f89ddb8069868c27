# Fast-forward against fixed step at fixed g (docs/numerics.md, "Fast-forward through slow stretches"):
# the accuracy study narrowed to rk4 dt 0.1 lagged, with and without fast-forward, 16 seeds,
# 400 steady exits per run.  An overlay: Snakemake merges it into the config given before it,
#   snakemake --cores all study_accuracy --configfile config/config.yaml config/studies/ff_fixed_g.yaml
# The fixed-g scene (accuracy.g, 0.005) is the point; r = 0.1 is the cheapest compliance scene
# the study needs.
accuracy:
  rates: [1.0e-1]
  seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16]
  reference: {method: rk4, dt: 0.1, viscous: lagged, tol: 1.0e-8}
  methods: [rk4]
  dts: [0.1]
  viscous: [lagged]
  tols: [1.0e-8]
  fastforward: [rk4_dt0.1_lagged]
  statistical: [rk4_dt0.1_lagged_ff]
  exits: 400
  clogs: 15
  max_time: 1.0e+6
