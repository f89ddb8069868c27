# SLURM execution (snakemake-executor-plugin-slurm), used with
#   snakemake --workflow-profile workflow/profiles/slurm
# Science settings stay in config/; per-job runtime and memory come from the
# config's `resources` section (rules read them), cpus from each rule's threads.
executor: slurm
jobs: 100
latency-wait: 30
printshellcmds: true
rerun-incomplete: true
# a cluster without job accounting (slurmdbd): ask squeue for job states
slurm-status-command: squeue
slurm-init-seconds-before-status-checks: 5
default-resources:
  slurm_partition: debug   # set yours; and slurm_account: <account> if the cluster needs one
  runtime: 30
  mem_mb: 1000
  cpus_per_task: 1
# a sweep is submitted as SLURM job arrays (one sbatch per batch of ready simulations),
# not as hundreds of separate submissions
slurm-array-jobs: simulate
slurm-array-limit: 200
# rerun a job when its inputs, parameters or environment change, not when the text of its rule
# does: rule text moves with every restructuring of the workflow (a config writer's generated
# code changed when a rule was added elsewhere), and rerunning it would rerun every simulation
# behind it; what a job computes is fixed by its parameters (the engine config) and inputs
rerun-triggers: [mtime, params, input, software-env]
