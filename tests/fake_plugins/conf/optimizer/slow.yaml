_target_: fake_plugins.Slow
