# Second pilot of the clogging scene (docs/clogging.md, "Where the sweeps must lie"): below one diameter at
# g = 1e-2, and g = 3e-3 between the first pilot's forces; as config/studies/clogging_pilot.yaml otherwise.
#   snakemake --cores 1 --configfile config/paper.yaml config/studies/clogging_pilot2.yaml -- scene_clogging
scenes:
  clogging:
    seeds: [1]
    sweeps:
      g3e-3: {driving: fixed, exit_width: [1.0, 1.4, 1.8], g: 3.0e-3}
      g1e-2: {driving: fixed, exit_width: [0.7, 0.8, 0.9], g: 1.0e-2}
    engine:
      fastforward: {preconditioner: ilu, reuse_list: true}
      hopper: {outlet_length: 5.0, outlet_walls: true}
      integrator: {step: adaptive}
    fixed: {exits: 3000, transient_exits: 100, clogs: 10, max_time: 5.0e+5}
