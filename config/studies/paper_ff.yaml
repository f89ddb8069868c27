# Lagged with fast-forward against the paper's own settings (rk4, dt 0.1, exact, tol 1e-8, fixed step)
# at 500 droplets: the check config/paper.yaml needs before it can use the faster settings
# (README, "Known limitations").  An overlay on the paper config:
#   snakemake --cores all --configfile config/paper.yaml config/studies/paper_ff.yaml study_accuracy
# Scenes: compliance at r = 1e-3 and fixed g = 0.005 (accuracy.g of paper.yaml); the exact runs
# dominate the cost (10-15 core-minutes each at r = 1e-3: 1e4 steps per exit at 240 us, plus the ramp).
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
