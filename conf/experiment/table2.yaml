# @package _global_
# Table 2: open-loop vs closed-loop bias handling, NCMOGWOA, 100 paired seeds.
#   python -m harness +experiment=table2 -m
defaults:
  - override /problem: bearing_only
  - override /optimizer: ncmogwo

report:
  by: [problem.mode]
  metrics: [pos_rmse, bias_rmse_deg, final_pos_err, gd, igd]
  control: closed
  reference: peng2024-table2   # the paper's values beside ours (declared by the problem)

hydra:
  sweep:
    dir: ${launch_dir}/results/experiments/table2
  sweeper:
    params:
      problem.mode: open,closed
      seed: range(100)
