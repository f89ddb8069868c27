# The implicit steps' cheaper solver (docs/numerics.md, "A cheaper implicit step"): the incomplete block
# factorization as CG's preconditioner and the implicit list kept while it holds.  An overlay for any config,
# compared run for run with the same config without it, for example
#   snakemake --cores all --configfile config/paper.yaml config/studies/n150.yaml config/studies/ilu_reuse.yaml \
#     -- results/paper+n150+ilu_reuse/runs/compliance/w1.4_r0.0001_s0.0001_seed{1..8}.nc
#   python -m hopperflow.studies.compare results/paper+n150 results/paper+n150+ilu_reuse
engine:
  fastforward: {preconditioner: ilu, reuse_list: true}
