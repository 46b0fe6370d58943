_target_: fake_plugins.OutOfBounds
