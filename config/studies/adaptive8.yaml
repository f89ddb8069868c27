# seeds8.yaml with adaptive steps (integrator.error_tol 1e-3): the candidate side of the adaptive-against-fixed
# check (docs/numerics.md, "Adaptive steps"). Over config/paper.yaml its results go to results/paper+adaptive8/,
# compared run for run with
#   python -m hopperflow.studies.compare results/paper+seeds8 results/paper+adaptive8
seeds: [1, 2, 3, 4, 5, 6, 7, 8]
engine:
  integrator: {step: adaptive, error_tol: 1.0e-3}
