# Eight seeds at every sweep point of the paper config, with adaptive steps and stop rules sized by counts
# for the ensemble (docs/performance.md, "Eight seeds per point"). An overlay:
#   snakemake --cores all --configfile config/paper.yaml config/studies/ensemble8.yaml
# Per point the ensemble holds 8 x 500 steady exits under compliance (the one-seed paper config: 1000) and,
# at fixed g, 8 x 500 exits or 8 x 30 clogs (paper config: 2000 exits or 100 clogs), each run capped at
# 5e5 time units (paper config: one run to 2e6).  The single-run illustrations (simpic, intervala) keep one
# drawn run; gravtime draws the first seed of its eight.  Written to results_ensemble8/ and figures_ensemble8/.
results_dir: results_ensemble8
figures_dir: figures_ensemble8
seeds: [1, 2, 3, 4, 5, 6, 7, 8]
engine:
  integrator: {step: adaptive, error_tol: 1.0e-3}
compliance: {exits: 500, transient_exits: 100, max_time: 5.0e+7}
fixed: {exits: 500, transient_exits: 100, clogs: 30, max_time: 5.0e+5}
