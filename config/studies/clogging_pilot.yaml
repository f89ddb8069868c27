# Pilot of the clogging scene at the paper's size (docs/clogging.md, "Where the sweeps must lie"): one seed per
# point, the paper config's fixed-g model (adaptive steps, the outlet), stopped at 10 clogs, 3000 exits or 5e5
# time units. Over config/paper.yaml (results/paper+clogging_pilot/), its runs alone:
#   snakemake --cores 1 --configfile config/paper.yaml config/studies/clogging_pilot.yaml -- scene_clogging
scenes:
  clogging:
    seeds: [1]
    sweeps:
      g1e-3: {driving: fixed, exit_width: [1.2, 1.6, 2.0, 2.4], g: 1.0e-3}
      g1e-2: {driving: fixed, exit_width: [1.0, 1.2, 1.4], g: 1.0e-2}
    engine:
      fastforward: {preconditioner: ilu, reuse_list: true}
      hopper: {outlet_length: 5.0, outlet_walls: true}
      integrator: {step: adaptive}
    fixed: {exits: 3000, transient_exits: 100, clogs: 10, max_time: 5.0e+5}
