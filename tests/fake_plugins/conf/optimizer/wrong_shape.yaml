_target_: fake_plugins.WrongShape
