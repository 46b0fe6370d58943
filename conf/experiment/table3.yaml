# @package _global_
# Table 3: a fixed CBF rate delta (0.06, 0.08, 0.10), TCM selection throughout, NCMOGWOA, 100 paired seeds.
#   python -m harness +experiment=table3 -m
defaults:
  - override /problem: bearing_only
  - override /optimizer: ncmogwo

problem:
  selection: tcm

report:
  by: [problem.delta]
  metrics: [pos_rmse, bias_rmse_deg, final_pos_err, min_range, cond_median]
  control: "0.06"
  reference: peng2024-table3   # the paper's values beside ours (declared by the problem)

hydra:
  sweep:
    dir: ${launch_dir}/results/experiments/table3
  sweeper:
    params:
      problem.delta: 0.06,0.08,0.10
      seed: range(100)
