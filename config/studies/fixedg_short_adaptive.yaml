# config/studies/fixedg_short.yaml with adaptive steps (integrator.error_tol 1e-3); over config/paper.yaml:
#   python -m hopperflow.studies.compare results/paper+fixedg_short results/paper+fixedg_short_adaptive
seeds: [1, 2, 3, 4, 5, 6, 7, 8]
fixed: {exits: 500, transient_exits: 100, clogs: 30, max_time: 5.0e+5}
engine:
  integrator: {step: adaptive, error_tol: 1.0e-3}
