# The paper config with the exact viscous solve (CG to tol 1e-8) instead of the lagged sweep,
# fast-forward kept: at 500 droplets this pair is within noise of exact at fixed step and costs
# about 6x less (docs/performance.md, "Fidelity and cost"), but about 3x the lagged config.  An overlay:
#   snakemake --cores all --configfile config/paper.yaml config/studies/paper_exact.yaml
# Its results go to results/paper+paper_exact/, apart from the paper config's results/paper/.
engine:
  integrator: {viscous: exact}
