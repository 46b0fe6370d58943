# Example SLURM launcher: python -m harness hydra/launcher=slurm hydra.launcher.partition=<yours> -m 'seed=range(100)'
# Needs the cluster extra: pip install -e '.[cluster]'. One episode is one job (about 1 CPU, under 1 GB).
defaults:
  - submitit_slurm

timeout_min: 60
cpus_per_task: 1
mem_gb: 2
tasks_per_node: 1
array_parallelism: 256
setup:
  - export OMP_NUM_THREADS=1
