_target_: fake_plugins.FailsOnSeed
seed: ${seed}
bad_seed: 1
