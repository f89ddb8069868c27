# The paper config with the exact viscous solve (CG to tol 1e-8) instead of the lagged sweep,
# fast-forward kept: at 500 droplets this pair is within noise of exact at fixed step and costs
# about 6x less (docs/performance.md, "Fidelity and cost"), but about 3x the lagged config.  An overlay:
#   snakemake --cores all --configfile config/paper.yaml config/studies/paper_exact.yaml
# It writes to the same results/ as the paper config: keep them apart with results_dir.
results_dir: results_exact
figures_dir: figures_exact
engine:
  integrator: {viscous: exact}
