# @package _global_
# Tables 5 and 6: the optimizer comparison (NCMOGWOA, MOPSO, MOAOA, SQP, and pymoo's NSGA-II as our
# addition), 100 paired seeds. Table 6 is the same sweep (same directory), reported on GD and IGD.
#   python -m harness +experiment=table5 -m
defaults:
  - override /problem: bearing_only

report:
  by: [optimizer]
  metrics: [pos_rmse, bias_rmse_deg, final_pos_err, gd, igd, igd_plus, hv, optimizer_ms_median, evals_per_call]
  control: ncmogwo
  reference: peng2024-table5   # the paper's values beside ours (declared by the problem)

hydra:
  sweep:
    dir: ${launch_dir}/results/experiments/table5_6
  sweeper:
    params:
      optimizer: ncmogwo,mopso,moaoa,sqp,nsga2
      seed: range(100)
