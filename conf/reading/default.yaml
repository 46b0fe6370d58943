# @package _global_
# The default reading: the best consistent reading of the screening (python -m harness.reproduce --readings,
# docs/readings.md), which is also what conf/problem/bearing_only.yaml defaults to; naming it here keeps it
# one override away whatever else a config changes. Use: python -m harness +reading=default ...
problem:
  prior: radians          # b0 = 0 with the bias entries of P0 and Q in radians (0.1 rad, 0.001 rad): the truth a 0.52 sigma draw
  ekf_input: raw          # the filter always sees h, its model carrying + b
  topsis: minmax          # columns to [0, 1] by their range (the paper names no normalisation)
  horizon: 50             # R and lambda predicted 50 steps (5 s) ahead, holding the control
  x0: fixed               # the printed X0 (470 m, 470 m) in every Monte Carlo run
  duration: 100.0         # 1000 steps
  integrator: exact       # the zero-order hold of eq. 1 integrated exactly
