# The original code's outlet (hopper.outlet_length 5 d between walls as wide as the exit; docs/model.md, "Geometry")
# over any config: the outlet side of the low-rate alpha check (docs/reproduction.md, "The low-rate alpha"), for
# example
#   snakemake --cores all --configfile config/paper.yaml config/studies/n150.yaml config/studies/outlet5.yaml \
#     -- results/paper+n150+outlet5/runs/compliance/w1.4_r0.0001_s0.0001_seed{1..8}.nc
# The outlet keys do not change a packing, so its runs start from the same packings as those without it.
engine:
  hopper: {outlet_length: 5.0, outlet_walls: true}
