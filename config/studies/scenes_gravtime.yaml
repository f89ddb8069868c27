# The per-scene fidelity study at the paper's size, on the probe the gravtime and simpic scenes share (w/d 1.4,
# r = 1e-3, s = 3e-5; their runs are one set), with the candidate the first study lacked: the full model's exact
# solve at the adaptive step (exact_adaptive_outlet), beside the full model and the two adaptive models the
# scenes run today. Over config/paper.yaml, written to results/paper+scenes_gravtime/:
#   snakemake --cores 2 --configfile config/paper.yaml config/studies/scenes_gravtime.yaml -- study_scenes
scenes_study:
  models:
    - name: full
      seeds: [1, 2, 3, 4, 5, 6, 7, 8]
      engine:
        droplets: {n: 500}
        hopper: {channel_width: 20.0, outlet_length: 5.0, outlet_walls: true}
        integrator: {method: rk4, step: fixed, dt: 0.1, viscous: exact, tol: 1.0e-8}
        fastforward: {enabled: true, preconditioner: jacobi, reuse_list: false}
    - {name: exact_adaptive_outlet, seeds: [1, 2, 3, 4, 5, 6, 7, 8],
       engine: {integrator: {step: adaptive, error_tol: 1.0e-3, viscous: exact},
                fastforward: {preconditioner: ilu, reuse_list: true}}}
    - {name: adaptive_outlet, seeds: [1, 2, 3, 4, 5, 6, 7, 8],
       engine: {integrator: {step: adaptive, error_tol: 1.0e-3, viscous: lagged},
                fastforward: {preconditioner: ilu, reuse_list: true}}}
    - {name: adaptive, seeds: [1, 2, 3, 4, 5, 6, 7, 8],
       engine: {integrator: {step: adaptive, error_tol: 1.0e-3, viscous: lagged},
                fastforward: {preconditioner: ilu, reuse_list: true},
                hopper: {outlet_length: 0.0, outlet_walls: false}}}
  probes:
    - {scene: simpic, exit_width: 1.4, rate: 1.0e-3, stiffness: 3.0e-5}
    - {scene: gravtime, exit_width: 1.4, rate: 1.0e-3, stiffness: 3.0e-5}
