_target_: fake_plugins.ReturnsNaN
