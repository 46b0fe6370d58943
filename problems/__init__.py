"""Benchmark problems: the validation suite and the bearing-only localization closed loop."""
