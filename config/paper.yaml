# Paper fidelity with ensembles: 500 droplets, the paper's sweeps (r 1e-4 .. 1e-1, s 1e-5 .. 2e-3, w/d 1.4
# and 2.0, fixed g 2e-4 .. 0.1) and eight seeds per sweep point, so that the claims ledger
# (snakemake claims, docs/reproduction.md) can decide what the runs resolve.  Per run: 300 steady exits under
# compliance (the paper's one run: 1000), at fixed g 300 exits or 20 clogs within 5e5 time units; simpic to
# 600 steady exits (its figure's 553-exit window whole; the figure draws the first seed), intervala one run,
# gravtime six seeds (its full model costs about ten times the others; the figure draws the first).  The counts
# were sized on the ledger (docs/performance.md, "The paper config's ensemble").
# The engine below is the top level's (RK4 dt = 0.1, the lagged viscous solve, fast-forward; intervala and the
# packings run it); each scene the fidelity study measured runs its chosen model over it (scenes: ... engine,
# below).
# Before the ensembles became its default it ran one seed, 1000 exits per run (git log config/paper.yaml): the
# studies in docs/ that name an earlier commit ran that config.
engine:
  droplets: {n: 500, radius_mean: 1.0, polydispersity: 0.1}
  hopper: {channel_width: 20.0, angle_deg: 56.0, wall_force: linear}
  integrator: {method: rk4, dt: 0.1, viscous: lagged, tol: 1.0e-8}
  fastforward: {enabled: true}
  clog: {quiet_time: 100.0, v_max: 1.0e-5}
  packing: {max_time: 2.0e+5}
  run: {sample_dt: 10.0, transient_window: 50, transient_tol: 0.1, checkpoint_every_s: 300}
seeds: [1, 2, 3, 4, 5, 6, 7, 8]
compliance: {exits: 300, transient_exits: 100, max_time: 5.0e+7}
fixed: {exits: 300, transient_exits: 100, clogs: 20, max_time: 5.0e+5}
experiments: {data_dir: null, bootstrap: 50}   # data_dir: a folder of user data (config/README.md)
resources: {simulate_runtime_min: 120, pack_runtime_min: 30, mem_mb: 2000}   # longest job of the ensemble run: 232 s wall (docs/performance.md)
scenes:
  chamber: {exit_width: 1.4}
  # Each studied scene runs the model the per-scene fidelity study chose for it (docs/generated/scenes.md,
  # snakemake study_scenes, with 24 seeds at its two deciding probes): the exact solve at the adaptive step with
  # the original code's outlet for gravity's chamber runs; the adaptive step with the outlet (lagged solve) for
  # gravity's fixed-g runs, judged apart, and for simpdf; the adaptive step without the outlet for simpic; the
  # full model (exact solve, outlet, fixed steps) for alpha and gravtime, which no cheaper model matched (alpha
  # at w/d 2, r = 1e-3; gravtime: the 10th percentile of g at s = 3e-5). The engines are those models'
  # overrides of the engine above.
  simpic:
    sweeps: {run: {driving: compliance, exit_width: 1.4, rate: 1.0e-3, stiffness: 3.0e-5}}
    snapshots: {count: 1}
    compliance: {exits: 600}
    engine: {fastforward: {preconditioner: ilu, reuse_list: true}, integrator: {step: adaptive}}
  intervala:   # not studied
    seeds: 1   # the first seed only
    sweeps: {run: {driving: compliance, exit_width: 1.4, rate: 1.0e-2, stiffness: 1.0e-4}}
    snapshots: {count: 100, dt: 2.0}
  gravtime:   # simpic's s: the paper's r = 1e-3 curve is that run
    sweeps: {rates: {driving: compliance, exit_width: 1.4, rate: [1.0e-3, 3.0e-3, 1.0e-2, 3.0e-2], stiffness: 3.0e-5}}
    seeds: [1, 2, 3, 4, 5, 6]
    engine: &full {hopper: {outlet_length: 5.0, outlet_walls: true}, integrator: {viscous: exact}}
  simpdf:
    sweeps: {rates: {driving: compliance, exit_width: 1.4, rate: [1.0e-3, 1.0e-2, 3.0e-2], stiffness: 1.0e-4}}
    engine:   # adaptive_outlet
      fastforward: {preconditioner: ilu, reuse_list: true}
      hopper: {outlet_length: 5.0, outlet_walls: true}
      integrator: {step: adaptive}
  gravity:
    sweeps:
      chamber: {driving: compliance, exit_width: [1.4, 2.0], rate: [1.0e-4, 3.0e-4, 1.0e-3, 3.0e-3, 1.0e-2, 3.0e-2, 1.0e-1],
                stiffness: 1.0e-4}
      fixed: {driving: fixed, exit_width: [1.4, 2.0], g: [0.0002, 0.0005, 0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1]}
    engine: &exact_adaptive_outlet
      fastforward: {preconditioner: ilu, reuse_list: true}
      hopper: {outlet_length: 5.0, outlet_walls: true}
      integrator: {step: adaptive, viscous: exact}
    # its fixed-g runs, judged apart (scene gravity.fixed): adaptive_outlet, the lagged solve over the above
    fixed:
      engine: {integrator: {viscous: lagged}}
  alpha:
    sweeps:
      rates: {driving: compliance, exit_width: [1.4, 2.0], rate: [1.0e-4, 3.0e-4, 1.0e-3, 3.0e-3, 1.0e-2, 3.0e-2],
              stiffness: 1.0e-4}
      stiffnesses: {driving: compliance, exit_width: [1.4, 2.0], rate: 1.0e-3,
                    stiffness: [1.0e-5, 3.0e-5, 1.0e-4, 3.0e-4, 1.0e-3, 2.0e-3]}
    engine: *full
# Speed versus accuracy at the paper's size (snakemake study_accuracy --configfile config/paper.yaml):
# the issue's reference scene, 500 droplets, tighter reference and longer statistical runs than config.yaml.
accuracy:
  exit_width: 1.4
  rates: [1.0e-2, 1.0e-3]
  stiffness: 1.0e-4
  g: 0.005
  g_start: 0.005
  seeds: [1, 2, 3, 4, 5, 6]
  reference: {method: rk4, dt: 0.025, viscous: exact, tol: 1.0e-10}
  methods: [rk4, rk2, euler]
  dts: [0.025, 0.05, 0.1, 0.2, 0.4, 0.8]
  viscous: [exact, lagged]
  tols: [1.0e-6, 1.0e-8]
  adaptive: [{viscous: lagged, error_tol: 1.0e-3}, {viscous: lagged, error_tol: 1.0e-4}]   # first step dt 0.1
  fastforward: [rk4_dt0.1_lagged, rk4_dt0.1_exact_tol1e-08, rk4_adaptive0.001_lagged, rk4_adaptive0.0001_lagged]
  window: 48.0
  warmup: 500.0
  statistical: [rk4_dt0.1_exact_tol1e-08, rk4_dt0.1_exact_tol1e-08_ff, rk4_dt0.1_lagged, rk4_dt0.1_lagged_ff,
                rk4_dt0.2_lagged, rk2_dt0.1_lagged, euler_dt0.05_lagged, rk4_adaptive0.001_lagged_ff,
                rk4_adaptive0.0001_lagged_ff]
  exits: 300
  transient_exits: 100
  clogs: 50
  max_time: 2.0e+6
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
    # the adaptive step the scenes above run, with and without the outlet
    - {name: adaptive_outlet, seeds: [1, 2, 3, 4, 5, 6, 7, 8],
       engine: {integrator: {step: adaptive, error_tol: 1.0e-3, viscous: lagged},
                fastforward: {preconditioner: ilu, reuse_list: true}}}
    - {name: adaptive, engine: {integrator: {step: adaptive, error_tol: 1.0e-3, viscous: lagged},
                                fastforward: {preconditioner: ilu, reuse_list: true},
                                hopper: {outlet_length: 0.0, outlet_walls: false}}}
    # the full model's exact solve at the adaptive step, with the outlet: between the full model and
    # adaptive_outlet (the candidate for gravtime, whose full model is a third of this config's cost)
    - {name: exact_adaptive_outlet, seeds: [1, 2, 3, 4, 5, 6, 7, 8],
       engine: {integrator: {step: adaptive, error_tol: 1.0e-3, viscous: exact},
                fastforward: {preconditioner: ilu, reuse_list: true}}}
    # the lagged solve at the full model's fixed step, with the outlet and without (this config's own engine)
    - {name: lagged_outlet, seeds: [1, 2, 3, 4, 5, 6, 7, 8], engine: {integrator: {viscous: lagged}}}
    - {name: lagged, engine: {integrator: {viscous: lagged}, hopper: {outlet_length: 0.0, outlet_walls: false}}}
    # the quick config's engine (config/config.yaml): 150 droplets in a 10 d channel; its packings as the quick
    # config settled them when the committed study ran (max_time 1e4: most stopped unsettled, now 5e4)
    - {name: quick, engine: {droplets: {n: 150}, hopper: {channel_width: 10.0, outlet_length: 0.0,
                                                          outlet_walls: false},
                             integrator: {viscous: lagged}, packing: {max_time: 1.0e+4}}}
  probes:
    # More seeds where the deciding intervals were wider than their margins at eight (gravity's g_p90 at w/d 2,
    # alpha at w/d 1.4; docs/numerics.md, "Per-scene fidelity"): 24 runs of the full model and the two
    # candidates with its outlet. The w/d 1.4 point's runs are shared by gravity and alpha.
    - {scene: gravity, exit_width: 1.4, rate: 1.0e-3, stiffness: 1.0e-4, seeds: &more_seeds {
        full: &seeds9to24 [9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24],
        adaptive_outlet: *seeds9to24, exact_adaptive_outlet: *seeds9to24}}
    - {scene: gravity, exit_width: 1.4, rate: 1.0e-2, stiffness: 1.0e-4}
    - {scene: gravity, exit_width: 2.0, rate: 1.0e-3, stiffness: 1.0e-4, seeds: *more_seeds}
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
# Calibration of the interval methods (snakemake study_calibration; docs/analysis.md, "Measured coverage";
# docs/generated/calibration.md): synthetic ensembles with a known truth shaped like this config's data (its
# seed counts, per-run skewness up to the 90th percentile of the gravity scene's, its sweeps' point counts,
# 300 intervals a run), each interval method's miss rate at the levels the ledger judges at (Holm over its 50
# tested claims: 0.95 to 0.999).
calibration:
  seed: 1
  mean: {seeds: [6, 8], skewness: [0.0, 0.5, 0.95], levels: [0.95, 0.99, 0.998, 0.999],
         methods: [Student t, percentile bootstrap, bootstrap-t, BCa], ensembles: 10000, replicates: 1000}
  # spread: also with the runs' spread even and rising 3- to 30-fold across the points (the permutation test's
  # exchangeability lost), the test alone and the ledger's rule (decided within a 5-fold spread of errors)
  rank: {points: [6, 7, 8, 9], seeds: [8], levels: [0.95, 0.99, 0.998, 0.999], ensembles: 10000, replicates: 4000,
         spread: [1, 3, 5, 10, 30]}
  # the ledger's tested claims (Holm's m: 50 before claims 14, 14b and 15; the next run of this study, after
  # the paper run whose ledger its observed row reads, takes the new count), its trend claims' points (the
  # permutation tests), the runs' skewness,
  # and as it was: 19 claims by the percentile bootstrap (4000 replicates)
  # observed: one more row with each claim's runs as skewed as its real runs (reads this config's claims.csv)
  ledger: {claims: 50, skewness: [0.0, 0.5], trends: [9, 9, 8, 7, 7, 7, 7, 6, 6, 6, 6, 6], bootstrap: 19,
           seeds: 8, level: 0.95, ensembles: 4000, replicates: 4000, observed: true}
  # claim 15: clogs per droplet at the fastest rate, 8 runs of 300 steady exits, at its band's edge; Poisson
  # counts and counts over-dispersed 2- and 4-fold (clogs in bursts)
  poisson: {seeds: 8, trials: 300, rate: 0.01, levels: [0.95, 0.99, 0.998, 0.999], ensembles: 10000,
            dispersion: [1, 2, 4]}
  ratio: {seeds: [6, 8], sigmas: [0.1, 0.3, 0.6], levels: [0.95, 0.99, 0.998, 0.999], ensembles: 10000}
  sd: {seeds: [8], skewness: [0.0, 0.5, 0.95], levels: [0.95, 0.99, 0.998, 0.999], ensembles: 10000}   # claim 1b
  alpha:   # refits are dear: fewer ensembles at a looser level (hopperflow.studies.calibration)
    seeds: [8]
    level: 0.99
    ensembles: 1000
    replicates: 300
    shapes: [{alpha: 2.0, size: 300}, {alpha: 2.0, size: 300, body: 0.5}, {alpha: 3.5, size: 300, body: 0.5}]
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
    ensembles: 4000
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
    ensembles: 2000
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
