# The check behind config/paper.yaml's integrator, at the paper's size (500 droplets): lagged and
# exact, each with and without fast-forward, against exact at fixed step (rk4, dt 0.1, tol 1e-8).
# An overlay on the paper config:
#   snakemake --cores all study_accuracy --configfile config/paper.yaml config/studies/paper_ff.yaml
# Scenes: compliance at r = 1e-3 and fixed g = 0.005 (accuracy.g of paper.yaml); the exact runs at
# fixed step dominate the cost (about 4.5 core-minutes each at r = 1e-3: 1e4 steps per exit, plus the
# ramp).  The compliance scene alone (32 runs, packings included) took 33 min wall here (docs/performance.md,
# "Fidelity and cost"); the fixed-g scene was checked with 4 seeds and lagged + fast-forward only.
accuracy:
  rates: [1.0e-3]
  seeds: [1, 2, 3, 4, 5, 6, 7, 8]
  reference: {method: rk4, dt: 0.1, viscous: exact, tol: 1.0e-8}
  methods: [rk4]
  dts: [0.1]
  viscous: [lagged]
  tols: [1.0e-8]
  fastforward: [rk4_dt0.1_lagged, rk4_dt0.1_exact_tol1e-08]
  statistical: [rk4_dt0.1_lagged_ff, rk4_dt0.1_lagged, rk4_dt0.1_exact_tol1e-08_ff]
  exits: 60
  transient_exits: 100
  clogs: 20
  max_time: 2.0e+6
