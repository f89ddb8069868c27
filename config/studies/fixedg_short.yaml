# Shorter fixed-g runs for an eight-seed check (500 exits or 30 clogs, at most 5e5 time units each), written
# to results_fixedg/; add config/studies/adaptive8.yaml's engine section for the adaptive side, with
# results_dir: results_fixedg_adaptive (config/studies/fixedg_short_adaptive.yaml)
results_dir: results_fixedg
figures_dir: figures_fixedg
seeds: [1, 2, 3, 4, 5, 6, 7, 8]
fixed: {exits: 500, transient_exits: 100, clogs: 30, max_time: 5.0e+5}
