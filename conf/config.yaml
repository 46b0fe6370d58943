# python -m harness [group=option ...] [key=value ...] [-m]
defaults:
  - harness_schema
  - problem: bearing_only
  - optimizer: ncmogwo
  - override hydra/job_logging: harness
  - override hydra/sweeper: harness   # harness/running/sweeper.py: each job composed and checked once
  - override hydra/launcher: harness  # the jobs in this process, in turn (hydra/launcher=parallel: joblib)
  - _self_

seed: 0            # one integer; split into independent problem and optimizer streams
warm_start: false  # hand each optimizer call the previous call's front (docs/warm_start.md); false: every call cold
launch_dir: .      # where relative output dirs start; python -m harness sets it to the current directory
resume: true       # in a multirun, skip jobs whose ok record with the same config is already there
sweep_id: ""       # which sweep a job belongs to (its counts and failures); python -m harness sets it per command
progress: true     # progress bar for a single run on a terminal
plot: true         # draw a single run's figures when it has a trace
anytime: true      # score every optimizer call's anytime quality where its problem has a reference front
report:            # the end-of-sweep tables (python -m harness.report does the same on demand)
  by: [problem, optimizer]
  metrics: null    # null: the headline metrics the problem declares (every metric if none)
  control: null    # the arm the others are tested against; null: the first
  reference: null  # reported values to show beside ours: a name the problem declares, or a CSV file
  # negligible: a mark needs the runs' A12 outside 0.5 +- this besides the test (default 0.06; 0: the test alone)

hydra:
  run:
    dir: ${launch_dir}/results/runs/${hydra:runtime.choices.problem}/${hydra:runtime.choices.optimizer}/${now:%Y-%m-%d_%H-%M-%S.%f}
  sweep:
    dir: ${launch_dir}/results/multirun/${now:%Y-%m-%d_%H-%M-%S.%f}
    subdir: ${hydra.job.override_dirname}
  job:
    chdir: false
    config:
      override_dirname:
        exclude_keys: ${harness_exclude_keys:}   # the run-only keys of harness.config.schema
  callbacks:
    sweep_summary:
      _target_: harness.running.multirun.SweepSummary
