_target_: fake_plugins.Slow
seconds: 0.5
