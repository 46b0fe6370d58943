# submitit's local executor: each job in its own process on this machine (how the SLURM path is tested)
defaults:
  - submitit_local

timeout_min: 60
cpus_per_task: 1
mem_gb: 2
