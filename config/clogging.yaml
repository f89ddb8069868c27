# Beyond the paper: clogging against exit width and force (docs/clogging.md), at the paper's size, its fixed-g
# model, and eight seeds. Its own config (results/clogging/, figures/clogging/): the default config's scenes
# and studies are set to null here, since Snakemake merges every config over config/config.yaml.
#   snakemake --cores all --configfile config/clogging.yaml            # the runs, the four figures
#   snakemake --cores all --configfile config/clogging.yaml -- claims   # the family beyond the paper
# The widths at each g come from the two pilots (config/studies/clogging_pilot*.yaml: one seed a point), from
# where runs clog within a few droplets to <s> of several hundred; seven or eight widths a g, so that the
# permutation test of a trend over them can decide at the family's Holm levels (its least p is 2/7! = 4e-4), and
# widths that neighbouring forces share (1.0 for all three, 1.2 to 2.2 for the two weaker), where B2 compares them.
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
# counted stops, reproducible: 20 clogs (<s> to about 1/sqrt(20) = 22%), or 3000 droplets, or 5e5 time units
# (at g = 1e-3 about a droplet per thousand time units: the cap ends the widest runs, docs/clogging.md)
fixed: {exits: 3000, transient_exits: 100, clogs: 20, max_time: 5.0e+5}
experiments: {data_dir: null, bootstrap: 50}
resources: {simulate_runtime_min: 120, pack_runtime_min: 30, mem_mb: 2000}
accuracy: null
scenes_study: null
calibration: null
scenes:
  chamber: null
  simpic: null
  intervala: null
  gravtime: null
  simpdf: null
  gravity: null
  alpha: null
  clogging:
    sweeps:
      g1e-3: {driving: fixed, exit_width: [1.0, 1.2, 1.4, 1.6, 1.8, 2.0, 2.2, 2.4], g: 1.0e-3}
      g3e-3: {driving: fixed, exit_width: [0.9, 1.0, 1.2, 1.4, 1.6, 1.8, 2.0, 2.2], g: 3.0e-3}
      g1e-2: {driving: fixed, exit_width: [0.7, 0.75, 0.8, 0.85, 0.9, 1.0, 1.1], g: 1.0e-2}
    # the paper config's fixed-g model (gravity.fixed: the adaptive step with the outlet, the lagged solve)
    engine:
      fastforward: {preconditioner: ilu, reuse_list: true}
      hopper: {outlet_length: 5.0, outlet_walls: true}
      integrator: {step: adaptive}
