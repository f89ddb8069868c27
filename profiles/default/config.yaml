# Execution settings (science settings live in config/).  Snakemake uses this profile
# automatically: a workflow profile named default in profiles/ beside the Snakefile.
printshellcmds: true
rerun-incomplete: true
keep-going: false
show-failed-logs: true
latency-wait: 10
# rerun a job when its inputs, parameters or environment change, not when the text of its rule
# does: rule text moves with every restructuring of the workflow (a config writer's generated
# code changed when a rule was added elsewhere), and rerunning it would rerun every simulation
# behind it; what a job computes is fixed by its parameters (the engine config) and inputs
rerun-triggers: [mtime, params, input, software-env]
# how often the scheduler looks again while every core is busy: at the default (100/1s) it rescans the DAG's
# ready jobs every second, 25% of one core for the paper config's 1020 jobs on 2 cores (10 min 18 s of CPU in
# 41 min); at 1000/10s 2.4% (16 s in 11 min), with up to 100 job starts a second as before
max-jobs-per-timespan: 1000/10s
