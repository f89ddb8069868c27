# Eight seeds at every sweep point of the paper config, with adaptive steps, the cheaper implicit step and stop
# rules sized by counts for the ensemble (docs/performance.md, "Eight seeds per point"). An overlay:
#   snakemake --cores all --configfile config/paper.yaml config/studies/ensemble8.yaml
# Per point the ensemble holds 8 x 300 steady exits under compliance (the one-seed paper config: 1000) and,
# at fixed g, 8 x 300 exits or 8 x 20 clogs (paper config: 2000 exits or 100 clogs), each run capped at
# 5e5 time units (paper config: one run to 2e6).  The counts were sized on the claims ledger: the ledger of
# an ensemble with 500 exits / 30 clogs per run, cut to these counts, gives every one of its verdicts
# unchanged (docs/performance.md).  The single-run illustrations (simpic, intervala) keep one drawn run;
# simpic's runs to 600 steady exits so that its figure's window (553 expected exits) is whole; gravtime
# draws the first seed of its eight.  Written to results_ensemble8/ and figures_ensemble8/.
# The engine below is the top level's; the scenes' own engines of config/paper.yaml (the per-scene models of
# the scenes study) still apply over it.  The ensemble documented in docs/performance.md ran at 1f32598,
# before the paper config had them: every scene then ran this engine, without the outlet.
results_dir: results_ensemble8
figures_dir: figures_ensemble8
seeds: [1, 2, 3, 4, 5, 6, 7, 8]
engine:
  integrator: {step: adaptive, error_tol: 1.0e-3}
  fastforward: {preconditioner: ilu, reuse_list: true}
compliance: {exits: 300, transient_exits: 100, max_time: 5.0e+7}
fixed: {exits: 300, transient_exits: 100, clogs: 20, max_time: 5.0e+5}
scenes:
  simpic: {compliance: {exits: 600}}
