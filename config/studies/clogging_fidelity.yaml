# The per-scene fidelity study for the clogging scene (docs/clogging.md, "Its model"): which model the scene
# needs, by the equivalence test of hopperflow.studies.scenes on P_clog and the mean arch size, at two narrow
# points where 20 clogs come within a few hundred droplets (the full model's fixed step is dear at small g:
# ~5e5 steps a run here, against ~3e6 at g = 1e-3, w/d 1.6). The candidates: the model the scene runs (the
# paper's fixed-g model: adaptive steps, lagged solve, the outlet), the same without the outlet, the lagged
# solve at the full model's fixed step, and 150 droplets in a 10 d channel (the quick config's size). Over
# config/clogging.yaml, written to results/clogging+clogging_fidelity/:
#   snakemake --cores 2 --configfile config/clogging.yaml config/studies/clogging_fidelity.yaml -- study_scenes
scenes_study:
  seeds: [1, 2, 3, 4, 5, 6, 7, 8]
  fixed: {exits: 3000, transient_exits: 100, clogs: 20, max_time: 5.0e+5}
  models:
    - name: full
      engine:
        hopper: {outlet_length: 5.0, outlet_walls: true}
        integrator: {method: rk4, step: fixed, dt: 0.1, viscous: exact, tol: 1.0e-8}
        fastforward: {enabled: true, preconditioner: jacobi, reuse_list: false}
    - {name: adaptive_outlet, engine: {integrator: {step: adaptive, error_tol: 1.0e-3, viscous: lagged},
                                       fastforward: {preconditioner: ilu, reuse_list: true}}}
    - {name: adaptive, engine: {integrator: {step: adaptive, error_tol: 1.0e-3, viscous: lagged},
                                fastforward: {preconditioner: ilu, reuse_list: true},
                                hopper: {outlet_length: 0.0, outlet_walls: false}}}
    - {name: lagged_outlet, engine: {integrator: {viscous: lagged}}}
    - {name: quick, engine: {droplets: {n: 150}, hopper: {channel_width: 10.0}, integrator: {viscous: lagged}}}
  probes:
    - {scene: clogging, exit_width: 0.75, g: 1.0e-2}
    - {scene: clogging, exit_width: 1.0, g: 3.0e-3}
  margins: {p_clog: 0.25, arch_size: 0.15}
