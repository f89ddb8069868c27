# Default (quick) configuration: every figure with the paper's trends in minutes.
# Smaller than the paper (150 droplets in a 10 d channel, 150 steady exits per
# compliance run, 2 seeds); config/paper.yaml has the paper's fidelity.
# Numbers in exponent form need a sign in YAML (1.0e+4, not 1.0e4).
engine:
  droplets: {n: 150, radius_mean: 1.0, polydispersity: 0.1}
  hopper: {channel_width: 10.0, angle_deg: 56.0, wall_force: linear}
  integrator: {method: rk4, dt: 0.1, viscous: lagged}
  fastforward: {enabled: true}   # implicit steps through slow stretches (docs/numerics.md, "Speed versus accuracy")
  clog: {quiet_time: 100.0, v_max: 1.0e-5}
  # every packing settles (largest speed below packing.v_settle, 1e-4): at 1e4 three of the four did not; they
  # settle at t = 7.9e3 to 1.4e4, a few CPU seconds each (docs/performance.md, "Packings")
  packing: {max_time: 5.0e+4}
  run: {sample_dt: 10.0, transient_window: 30, transient_tol: 0.25, checkpoint_every_s: 60}
seeds: [1, 2]
compliance: {exits: 150, transient_exits: 50, max_time: 1.0e+6}
fixed: {exits: 300, transient_exits: 20, clogs: 25, max_time: 5.0e+4}
experiments: {data_dir: null, bootstrap: 50}   # data_dir: a folder of user data (config/README.md)
resources: {simulate_runtime_min: 30, pack_runtime_min: 10, mem_mb: 1000}
# How far this config's engine (150 droplets, 10 d channel, lagged, no outlet) is from the full model at the
# paper's size, per scene (snakemake study_scenes --configfile config/paper.yaml, model `quick`,
# docs/generated/scenes.md): the worst |difference| over its margin, either end of the 90% interval, at the
# probes, with 300-exit runs: gravity 11.3 (<g> +44% at r = 1e-3), alpha 10.2, simpdf 10.2, simpic 1.87,
# gravtime 35.9; it passes none. Its figures show the paper's trends, not its numbers.
scenes:   # each scene's runs as sweeps (docs/workflow.md, "Scenes"): a driving and its axes, one value or a list
  chamber: {exit_width: 1.4}
  simpic:
    sweeps: {run: {driving: compliance, exit_width: 1.4, rate: 1.0e-3, stiffness: 3.0e-5}}
    snapshots: {count: 1}
  intervala:
    seeds: 1   # the first seed only
    sweeps: {run: {driving: compliance, exit_width: 1.4, rate: 1.0e-2, stiffness: 1.0e-4}}
    snapshots: {count: 60, dt: 5.0}
  gravtime:   # simpic's s: the paper's r = 1e-3 curve is that run
    sweeps: {rates: {driving: compliance, exit_width: 1.4, rate: [1.0e-3, 1.0e-2, 3.0e-2], stiffness: 3.0e-5}}
  simpdf:
    sweeps: {rates: {driving: compliance, exit_width: 1.4, rate: [1.0e-3, 1.0e-2, 3.0e-2], stiffness: 1.0e-4}}
  gravity:
    sweeps:
      chamber: {driving: compliance, exit_width: [1.4, 2.0], rate: [1.0e-3, 3.0e-3, 1.0e-2, 3.0e-2],
                stiffness: 1.0e-4}
      fixed: {driving: fixed, exit_width: [1.4, 2.0], g: [0.003, 0.005, 0.01, 0.02, 0.04]}
  alpha:
    sweeps:
      rates: {driving: compliance, exit_width: [1.4, 2.0], rate: [1.0e-3, 3.0e-3, 1.0e-2, 3.0e-2],
              stiffness: 1.0e-4}
      stiffnesses: {driving: compliance, exit_width: [1.4, 2.0], rate: 1.0e-3, stiffness: [3.0e-5, 1.0e-4, 1.0e-3]}
# Speed versus accuracy (snakemake study_accuracy; docs/numerics.md, "Speed versus accuracy").
# The reference scene at this config's size (150 droplets); config/paper.yaml runs it at 500.
accuracy:
  exit_width: 1.4
  rates: [1.0e-2, 1.0e-3]
  stiffness: 1.0e-4
  g: 0.005            # fixed-g scene, where P_clog changes fastest
  g_start: 0.005      # deterministic window: compliance starts warm, so the hopper flows at once
  seeds: [1, 2, 3, 4, 5, 6, 7, 8]
  reference: {method: rk4, dt: 0.05, viscous: exact, tol: 1.0e-10}
  methods: [rk4, rk2, euler]
  dts: [0.025, 0.05, 0.1, 0.2, 0.4, 0.8]   # cut at each method's stability bound
  viscous: [exact, lagged]
  tols: [1.0e-6, 1.0e-8]
  adaptive: [{viscous: lagged, error_tol: 1.0e-3}, {viscous: lagged, error_tol: 1.0e-4}]   # first step dt 0.1
  fastforward: [rk4_dt0.1_lagged, rk4_adaptive0.001_lagged]
  window: 48.0       # time units; a multiple of the sampling interval common to every dt (4.0 here)
  warmup: 200.0
  statistical: [rk4_dt0.1_exact_tol1e-08, rk4_dt0.1_lagged, rk4_dt0.2_lagged, rk2_dt0.1_lagged,
                euler_dt0.05_lagged, rk4_dt0.1_lagged_ff, rk4_adaptive0.001_lagged_ff]
  exits: 60
  transient_exits: 30
  clogs: 10
  max_time: 1.0e+5
# Per-scene fidelity (snakemake study_scenes; docs/numerics.md, "Per-scene fidelity"): each scene's
# observables under the full model (500 droplets, 20 d channel, RK4 dt 0.1 with the exact solve, fast-forward,
# the original code's outlet) against cheaper models at probe points spanning the scene. Margins are stated
# before running: relative to the full model's value, absolute for alpha and n_cycles (clog cycles per run).
# The study's runs are the ensemble's length (compliance, fixed); scenes probing one point share its runs.
scenes_study:
  seeds: [1, 2, 3, 4]
  compliance: {exits: 300, transient_exits: 100}
  fixed: {exits: 300, transient_exits: 100, clogs: 20, max_time: 5.0e+5}
  models:   # the first is the full model (over the engine above); each later one an override of it.
    # Per-model seeds: more runs for the full model and the candidates with its outlet, which the check
    # of the outlet left in the running (docs/numerics.md); the models without it or with 150 droplets 4.
    - name: full
      seeds: [1, 2, 3, 4, 5, 6, 7, 8]
      engine:
        droplets: {n: 500}
        hopper: {channel_width: 20.0, outlet_length: 5.0, outlet_walls: true}
        integrator: {method: rk4, step: fixed, dt: 0.1, viscous: exact, tol: 1.0e-8}
        fastforward: {enabled: true, preconditioner: jacobi, reuse_list: false}
    # the adaptive step of the paper config's scenes, with and without the outlet
    - {name: adaptive_outlet, seeds: [1, 2, 3, 4, 5, 6, 7, 8],
       engine: {integrator: {step: adaptive, error_tol: 1.0e-3, viscous: lagged},
                fastforward: {preconditioner: ilu, reuse_list: true}}}
    - {name: adaptive, engine: {integrator: {step: adaptive, error_tol: 1.0e-3, viscous: lagged},
                                fastforward: {preconditioner: ilu, reuse_list: true},
                                hopper: {outlet_length: 0.0, outlet_walls: false}}}
    # the lagged solve at the full model's fixed step, with the outlet and without (the paper config's engine)
    - {name: lagged_outlet, seeds: [1, 2, 3, 4, 5, 6, 7, 8], engine: {integrator: {viscous: lagged}}}
    - {name: lagged, engine: {integrator: {viscous: lagged}, hopper: {outlet_length: 0.0, outlet_walls: false}}}
    # this config's own engine: 150 droplets in a 10 d channel
    - {name: quick, engine: {droplets: {n: 150}, hopper: {channel_width: 10.0, outlet_length: 0.0,
                                                          outlet_walls: false},
                             integrator: {viscous: lagged}, packing: {max_time: 5.0e+4}}}
  probes:
    - {scene: gravity, exit_width: 1.4, rate: 1.0e-3, stiffness: 1.0e-4}
    - {scene: gravity, exit_width: 1.4, rate: 1.0e-2, stiffness: 1.0e-4}
    - {scene: gravity, exit_width: 2.0, rate: 1.0e-3, stiffness: 1.0e-4}
    - {scene: gravity, exit_width: 1.4, g: 0.005}
    - {scene: gravity, exit_width: 1.4, g: 0.02}
    - {scene: alpha, exit_width: 1.4, rate: 1.0e-3, stiffness: 1.0e-4}
    - {scene: alpha, exit_width: 1.4, rate: 1.0e-2, stiffness: 1.0e-4}
    - {scene: alpha, exit_width: 2.0, rate: 1.0e-3, stiffness: 1.0e-4}
    - {scene: simpic, exit_width: 1.4, rate: 1.0e-3, stiffness: 3.0e-5}
    - {scene: gravtime, exit_width: 1.4, rate: 1.0e-3, stiffness: 3.0e-5}
    - {scene: simpdf, exit_width: 1.4, rate: 1.0e-3, stiffness: 1.0e-4}
    - {scene: simpdf, exit_width: 1.4, rate: 1.0e-2, stiffness: 1.0e-4}
    - {scene: simpdf, exit_width: 1.4, rate: 3.0e-2, stiffness: 1.0e-4}
  margins: {mean_g: 0.05, g_p10: 0.10, g_p90: 0.10, g_max: 0.10, n_cycles: 2.0, flux: 0.05, p_clog: 0.25,
            alpha: 0.15}
# Calibration of the interval methods at a smaller size than config/paper.yaml's (snakemake study_calibration)
calibration:
  seed: 1
  mean: {seeds: [2, 8], skewness: [0.0, 0.95], levels: [0.95, 0.998],
         methods: [Student t, percentile bootstrap, bootstrap-t], ensembles: 4000, replicates: 500}
  rank: {points: [4, 7], seeds: [2, 8], levels: [0.95, 0.998], ensembles: 2000, replicates: 300}
  ledger: {claims: 50, skewness: [0.0, 0.5], trends: [9, 9, 8, 7, 7, 7, 7, 6, 6, 6, 6, 6], bootstrap: 19,
           seeds: 8, level: 0.95, ensembles: 300, replicates: 4000}
  ratio: {seeds: [8], sigmas: [0.3], levels: [0.95, 0.998], ensembles: 1000}
  sd: {seeds: [8], skewness: [0.0, 0.5, 0.95], levels: [0.95, 0.99, 0.998], ensembles: 2000}   # claim 1b
  alpha: {seeds: [8], level: 0.99, ensembles: 20, replicates: 50, shapes: [{alpha: 2.0, size: 150}]}
  # the clogging family's tail tests (B4, B4s): geometric sizes at <s> of config/clogging.yaml's 23 points (by g:
  # 1e-3 at w/d 1.0 to 2.4, 3e-3 at 0.9 to 2.2, 1e-2 at 0.7 to 1.1), with each point's flowing flux and time a
  # clog holds the exit, all three from its pilots (docs/clogging.md; interpolated between the pilots' widths),
  # and its stop rules: 8 runs of 20 clogs, 3100 droplets (100 of transient) or 5e5 time units
  tails:
    means: [2.0, 4.6, 7.7, 14, 31, 74, 206, 663, 2.5, 4.1, 9.7, 23, 47, 96, 200, 420,
            1.3, 13, 135, 220, 356, 855, 1700]
    flux: [5.5e-4, 6.4e-4, 7.0e-4, 7.6e-4, 1.0e-3, 1.25e-3, 1.4e-3, 1.53e-3, 1.5e-3, 1.73e-3, 2.0e-3, 2.27e-3,
           2.7e-3, 3.2e-3, 3.5e-3, 3.8e-3, 2.0e-3, 3.7e-3, 5.3e-3, 5.8e-3, 6.2e-3, 6.8e-3, 7.5e-3]
    clog_time: [3.0e+4, 3.4e+4, 4.3e+4, 5.2e+4, 5.8e+4, 6.4e+4, 6.0e+4, 5.8e+4, 1.6e+4, 1.75e+4, 2.0e+4, 2.3e+4,
                2.45e+4, 2.6e+4, 2.6e+4, 2.6e+4, 6.9e+3, 1.3e+4, 1.9e+4, 2.2e+4, 2.6e+4, 4.0e+4, 3.7e+4]
    seeds: 8
    clogs: 20
    exits: 3100
    max_time: 5.0e+5
    levels: [0.95, 0.99, 0.9975]
    ensembles: 200
    power_points: [16, 12, 7, 22]   # B4 agreeing with one point a power law: <s> 1.3, 47, 663, 1700
    ratio: true   # B2's P_clog ratio at equal <s>
  # its law choice (B5), one pair of cases a g at the scene's widths and stop rules: <s>(w/d) from a law and from
  # the other law nearest it. g = 1e-3: each law fitted to the pilots (w/d 1.2 to 2.4); g = 3e-3: the a = 2 law
  # fitted to its three pilot widths; g = 1e-2, where neither law follows the pilots (1.3 at w/d 0.7, 135 at
  # 0.8, 855 at 1.0): an a = 2 law through the sweep's ends (1.3 and about 3000)
  laws:
    seeds: 8
    clogs: 20
    exits: 3100
    max_time: 5.0e+5
    levels: [0.95, 0.99, 0.9975]
    ensembles: 100
    cases:
      - {law: thomas_durian, params: {ln_s1: 1.12, C: 0.72, a: 2.44},
         widths: &w3 [1.0, 1.2, 1.4, 1.6, 1.8, 2.0, 2.2, 2.4],
         flux: &q3 [5.5e-4, 6.4e-4, 7.0e-4, 7.6e-4, 1.0e-3, 1.25e-3, 1.4e-3, 1.53e-3],
         clog_time: &c3 [3.0e+4, 3.4e+4, 4.3e+4, 5.2e+4, 5.8e+4, 6.4e+4, 6.0e+4, 5.8e+4]}
      - {law: critical, params: {ln_A: 4.89, w_c: 3.13, gamma: 5.17}, widths: *w3, flux: *q3, clog_time: *c3}
      - {law: thomas_durian_a2, params: {ln_s1: 1.59, C: 1.38}, widths: &w33 [0.9, 1.0, 1.2, 1.4, 1.6, 1.8, 2.0, 2.2],
         flux: &q33 [1.5e-3, 1.73e-3, 2.0e-3, 2.27e-3, 2.7e-3, 3.2e-3, 3.5e-3, 3.8e-3],
         clog_time: &c33 [1.6e+4, 1.75e+4, 2.0e+4, 2.3e+4, 2.45e+4, 2.6e+4, 2.6e+4, 2.6e+4]}
      - {law: critical, params: {ln_A: 5.35, w_c: 2.93, gamma: 5.69}, widths: *w33, flux: *q33, clog_time: *c33}
      - {law: thomas_durian_a2, params: {ln_s1: 5.74, C: 10.75}, widths: &w2 [0.7, 0.75, 0.8, 0.85, 0.9, 1.0, 1.1],
         flux: &q2 [2.0e-3, 3.7e-3, 5.3e-3, 5.8e-3, 6.2e-3, 6.8e-3, 7.5e-3],
         clog_time: &c2 [6.9e+3, 1.3e+4, 1.9e+4, 2.2e+4, 2.6e+4, 4.0e+4, 3.7e+4]}
      - {law: critical, params: {ln_A: -0.038, w_c: 1.68, gamma: 15.0}, widths: *w2, flux: *q2, clog_time: *c2}
