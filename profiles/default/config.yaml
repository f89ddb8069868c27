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
