# The default config's runs on the paper config's per-scene models (config/paper.yaml, scenes: ... engine): the
# calibration runs of its cost estimate (docs/performance.md, "Estimating a config's cost"), 150 droplets in a
# 10 d channel at the default config's sweeps and stop rules, so that every engine kind the paper config runs is
# measured at the small size:
#   snakemake --cores 2 --configfile config/config.yaml config/studies/paper_kinds.yaml
#   hopperflow estimate-cost config/paper.yaml --results results/config+paper_kinds --by-group
# Keep it in step with config/paper.yaml's scene engines (tests/test_cost.py checks that they are the same).
scenes:
  simpic:   # adaptive, no outlet
    engine: {fastforward: {preconditioner: ilu, reuse_list: true}, integrator: {step: adaptive}}
  gravtime:   # the full model
    engine: &full {hopper: {outlet_length: 5.0, outlet_walls: true}, integrator: {viscous: exact}}
  simpdf:   # adaptive_outlet
    engine:
      fastforward: {preconditioner: ilu, reuse_list: true}
      hopper: {outlet_length: 5.0, outlet_walls: true}
      integrator: {step: adaptive}
  gravity:   # exact_adaptive_outlet; its fixed-g runs adaptive_outlet
    engine:
      fastforward: {preconditioner: ilu, reuse_list: true}
      hopper: {outlet_length: 5.0, outlet_walls: true}
      integrator: {step: adaptive, viscous: exact}
    fixed:
      engine: {integrator: {viscous: lagged}}
  alpha:   # the full model
    engine: *full
