# Smoke configuration: tiny hoppers and few exits, for the tests (minutes on 2 cores).
# Trends are not expected to be right at this size; files and figures are.
engine:
  droplets: {n: 40}
  hopper: {channel_width: 5.0}
  integrator: {method: rk4, dt: 0.1, viscous: lagged}
  packing: {max_time: 1000.0}
  run: {sample_dt: 10.0, transient_window: 10, transient_tol: 0.3, checkpoint_every_s: 60}
seeds: [1]
compliance: {exits: 25, transient_exits: 10, max_time: 2.0e+4}
fixed: {exits: 40, transient_exits: 5, clogs: 3, max_time: 4000.0}
experiments: {data_dir: null, bootstrap: 50}   # data_dir: a folder of user data (config/README.md)
resources: {simulate_runtime_min: 10, pack_runtime_min: 5, mem_mb: 500}
scenes:   # each scene's runs as sweeps (docs/workflow.md, "Scenes"): a driving and its axes, one value or a list
  chamber: {exit_width: 1.4}
  simpic:
    sweeps: {run: {driving: compliance, exit_width: 1.4, rate: 1.0e-2, stiffness: 1.0e-3}}
    snapshots: {count: 1}
  intervala:
    seeds: 1   # the first seed only
    sweeps: {run: {driving: compliance, exit_width: 1.4, rate: 3.0e-2, stiffness: 1.0e-3}}
    snapshots: {count: 40, dt: 5.0}
  gravtime:
    sweeps: {rates: {driving: compliance, exit_width: 1.4, rate: [1.0e-2, 3.0e-2], stiffness: 1.0e-3}}
  simpdf:
    sweeps: {rates: {driving: compliance, exit_width: 1.4, rate: [1.0e-2, 3.0e-2], stiffness: 1.0e-3}}
  gravity:
    sweeps:
      chamber: {driving: compliance, exit_width: [1.4, 2.0], rate: [1.0e-2, 3.0e-2], stiffness: 1.0e-3}
      fixed: {driving: fixed, exit_width: [1.4, 2.0], g: [0.01, 0.05]}
  alpha:
    sweeps:
      rates: {driving: compliance, exit_width: [1.4, 2.0], rate: [1.0e-2, 3.0e-2], stiffness: 1.0e-3}
      stiffnesses: {driving: compliance, exit_width: [1.4, 2.0], rate: 1.0e-2, stiffness: [1.0e-3, 3.0e-3]}
  clogging:   # beyond the paper, tiny: its files and figures, not its physics (clogs told within 20 time units)
    sweeps:
      g_low: {driving: fixed, exit_width: [0.9, 1.0, 1.1, 1.2], g: 0.005}
      g_high: {driving: fixed, exit_width: [0.9, 1.0, 1.1, 1.2], g: 0.01}
    engine: {clog: {quiet_time: 20.0, v_max: 1.0e-3}}
    fixed: {exits: 40, transient_exits: 5, clogs: 4, max_time: 3000.0}
# speed/accuracy study (snakemake study_accuracy): a tiny grid, for the tests
accuracy:
  exit_width: 1.4
  rates: [3.0e-2]
  stiffness: 1.0e-3
  g: 0.02
  g_start: 0.01
  seeds: [1, 2]
  reference: {method: rk4, dt: 0.05, viscous: exact, tol: 1.0e-10}
  methods: [rk4, euler]
  dts: [0.1, 0.2]
  viscous: [exact, lagged]
  tols: [1.0e-6]
  adaptive: [{viscous: lagged, error_tol: 1.0e-3}]   # adaptive steps (first step dt 0.1)
  fastforward: [rk4_dt0.1_lagged]
  window: 20.0
  warmup: 50.0
  statistical: [rk4_dt0.1_lagged, rk4_dt0.1_lagged_ff, rk4_adaptive0.001_lagged]
  exits: 12
  transient_exits: 3
  clogs: 2
  max_time: 3000.0
# per-scene fidelity study (snakemake study_scenes): one scene, two probes, a tiny grid, for the tests
scenes_study:
  seeds: [1, 2, 3, 4]   # the pooled g percentiles need 4 runs for a bootstrap standard error
  models:   # the first is the full model; each later one an override of it
    - {name: full, engine: {integrator: {viscous: exact}, hopper: {outlet_length: 5.0, outlet_walls: true}}}
    - {name: lagged_no_outlet, engine: {integrator: {viscous: lagged}, hopper: {outlet_length: 0.0, outlet_walls: false}}}
  probes:
    - {scene: gravity, exit_width: 1.4, rate: 3.0e-2, stiffness: 1.0e-3}
    - {scene: gravity, exit_width: 1.4, g: 0.05}
  margins: {mean_g: 0.05, g_p10: 0.10, g_p90: 0.10, g_max: 0.10, n_cycles: 2.0, flux: 0.05, p_clog: 0.25,
            alpha: 0.15}
