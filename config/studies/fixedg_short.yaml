# Shorter fixed-g runs for an eight-seed check (500 exits or 30 clogs, at most 5e5 time units each); over
# config/paper.yaml written to results/paper+fixedg_short/. The adaptive side is
# config/studies/fixedg_short_adaptive.yaml (results/paper+fixedg_short_adaptive/)
seeds: [1, 2, 3, 4, 5, 6, 7, 8]
fixed: {exits: 500, transient_exits: 100, clogs: 30, max_time: 5.0e+5}
