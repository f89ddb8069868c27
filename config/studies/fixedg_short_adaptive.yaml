# config/studies/fixedg_short.yaml with adaptive steps (integrator.error_tol 1e-3), written to
# results_fixedg_adaptive/: python -m hopperflow.studies.compare results_fixedg results_fixedg_adaptive
results_dir: results_fixedg_adaptive
figures_dir: figures_fixedg_adaptive
seeds: [1, 2, 3, 4, 5, 6, 7, 8]
fixed: {exits: 500, transient_exits: 100, clogs: 30, max_time: 5.0e+5}
engine:
  integrator: {step: adaptive, error_tol: 1.0e-3}
