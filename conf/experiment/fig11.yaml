# @package _global_
# Figure 11: the initial heading theta0 (deg); 45 points straight at the target (unobservable).
# TCM selection throughout, NCMOGWOA, 100 paired seeds.
#   python -m harness +experiment=fig11 -m
defaults:
  - override /problem: bearing_only
  - override /optimizer: ncmogwo

problem:
  selection: tcm

report:
  by: [problem.theta0]
  metrics: [pos_rmse, bias_rmse_deg, final_pos_err, unobservable_steps, cond_median, min_range]
  control: "35.0"

hydra:
  sweep:
    dir: ${launch_dir}/results/experiments/fig11
  sweeper:
    params:
      problem.theta0: 15,25,35,45,55,65,75
      seed: range(100)
