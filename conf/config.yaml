# python -m harness [group=option ...] [key=value ...] [-m]
defaults:
  - harness_schema
  - problem: bearing_only
  - optimizer: ncmogwo
  - _self_

seed: 0            # one integer; split into independent problem and optimizer streams
resume: true       # in a multirun, skip jobs whose ok record with the same config is already there
progress: true     # progress bar for a single run on a terminal
plot: true         # draw a single run's figures when it has a trace
report_by: [problem, optimizer]   # how the end-of-sweep table groups records

hydra:
  run:
    dir: results/runs/${hydra:runtime.choices.problem}/${hydra:runtime.choices.optimizer}/${now:%Y-%m-%d_%H-%M-%S.%f}
  sweep:
    dir: results/multirun/${now:%Y-%m-%d_%H-%M-%S.%f}
    subdir: ${hydra.job.override_dirname}
  job:
    chdir: false
    config:
      override_dirname:
        exclude_keys: [resume, progress, plot, report_by, hydra.launcher.n_jobs]
  callbacks:
    sweep_summary:
      _target_: harness.sweep.SweepSummary
