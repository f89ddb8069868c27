# seeds8.yaml with adaptive steps (integrator.error_tol 1e-3), written to results_adaptive/: the candidate
# side of the adaptive-against-fixed check (docs/numerics.md, "Adaptive steps"), compared run for run with
#   python -m hopperflow.studies.compare results results_adaptive
results_dir: results_adaptive
figures_dir: figures_adaptive
seeds: [1, 2, 3, 4, 5, 6, 7, 8]
engine:
  integrator: {step: adaptive, error_tol: 1.0e-3}
