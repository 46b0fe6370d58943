# joblib on this machine: python -m harness hydra/launcher=parallel -m 'seed=range(100)'
# Needs the parallel extra: pip install -e '.[parallel]'. n_jobs=-1 uses every core.
defaults:
  - joblib

n_jobs: -1
backend: loky
